"""The passage mesh as plain arrays (the interface to the flow solver) and its build.

`build_passage_mesh(spec, level)` validates the passage, meshes it in a gmsh session and
returns a `PassageMesh` whose cells are counter-clockwise, whose boundary edges have the fluid
on their left (outer loop counter-clockwise, blade loop clockwise) and whose every node belongs
to a cell. Periodic pairs come from gmsh's periodic node map. gmsh places each upper node by
projecting the translated lower node onto the upper spline, which leaves it up to ~1e-7 off the
exact translate; the upper nodes are snapped to points[lower] + (0, S) (a move checked to be
below SNAP_TOLERANCE, far below any cell size), so the pairs match to round-off.
"""

from dataclasses import dataclass, field

import numpy as np

from bladegen.polygons import signed_area
from meshing.errors import MeshingError
from meshing.gmsh_model import add_passage, read_mesh
from meshing.ordering import z_order
from meshing.passage import build_domain
from meshing.session import gmsh_session
from meshing.sizing import sizing as level_sizing_of

PERIODIC_TOLERANCE = 1e-12
SNAP_TOLERANCE = 1e-6  # [b], largest allowed gmsh projection error on the upper boundary


@dataclass(frozen=True)
class PassageMesh:
    """One blade passage, mesh as numpy arrays (lengths in axial chords)."""

    points: np.ndarray
    """(N, 2) float64 node coordinates."""
    triangles: np.ndarray
    """(T, 3) int64 node indices, counter-clockwise; (0, 3) if none."""
    quads: np.ndarray
    """(Q, 4) int64 node indices, counter-clockwise; (0, 4) if none."""
    boundary_edges: dict
    """name -> (E, 2) int64 node pairs, fluid on the left; names as in BOUNDARY_NAMES."""
    periodic_pairs: np.ndarray
    """(P, 2) int64 rows (lower node, upper node), points[upper] = points[lower] + (0, pitch)."""
    pitch: float
    """Blade spacing S [b]."""
    surface_nodes: dict = field(default_factory=dict)
    """"suction", "pressure" -> (n,) int64 node of each given surface point, leading edge to
    trailing edge (the blade boundary is exactly the given points); empty for a mesh that was
    not built from surface points."""


def signed_areas(points, cells):
    """Signed area of each polygonal cell (bladegen.polygons), > 0 if counter-clockwise."""
    return signed_area(points[cells])


def _counter_clockwise(points, cells):
    if len(cells) == 0:
        return cells
    area = signed_areas(points, cells)
    if np.all(area < 0.0):
        return cells[:, ::-1].copy()
    if not np.all(area > 0.0):
        raise MeshingError(f"gmsh returned {np.sum(area <= 0.0)} inverted or degenerate cells "
                           f"of {len(cells)}; try another level or fewer blade points")
    return cells


def _fluid_on_left(edges, cell_lists, n_nodes):
    """Reorder each boundary edge (a, b) so that it runs as in its counter-clockwise cell."""
    directed = np.concatenate([(c * n_nodes + np.roll(c, -1, axis=1)).ravel() for c in cell_lists])
    keep = np.isin(edges[:, 0] * n_nodes + edges[:, 1], directed)
    flip = np.isin(edges[:, 1] * n_nodes + edges[:, 0], directed)
    if not np.all(keep ^ flip):
        raise MeshingError(f"{np.sum(~(keep ^ flip))} boundary edges do not border exactly one cell")
    return np.where(keep[:, None], edges, edges[:, ::-1])


def _snap_periodic(points, pairs, edges, pitch):
    """Move the upper nodes onto the exact translate of their lower partners (in place)."""
    for side, column in (("periodic_lower", 0), ("periodic_upper", 1)):
        if not np.array_equal(np.unique(edges[side]), np.unique(pairs[:, column])):
            raise MeshingError(f"periodic node pairs do not cover the {side} boundary nodes")
    target = points[pairs[:, 0]] + np.array([0.0, pitch])
    worst = float(np.max(np.abs(points[pairs[:, 1]] - target)))
    if worst > SNAP_TOLERANCE:
        raise MeshingError(f"periodic node pairs are off the translation (0, {pitch}) by {worst:.3g}")
    points[pairs[:, 1]] = target
    gap = points[pairs[:, 1]] - points[pairs[:, 0]] - np.array([0.0, pitch])
    if np.max(np.abs(gap)) > PERIODIC_TOLERANCE:
        raise MeshingError(f"periodic pairs differ from (0, {pitch}) by {np.max(np.abs(gap)):.3g}")


def _surface_nodes(blade_nodes, n_suction, point_trailing_edge):
    """The blade polygon's nodes split into the two surfaces, each LE -> TE (see blade_polygon)."""
    suction = blade_nodes[:n_suction]
    back = blade_nodes[n_suction:][::-1]
    pressure = np.concatenate([suction[:1], back, suction[-1:] if point_trailing_edge else []]).astype(np.int64)
    return {"suction": suction, "pressure": pressure}


def _assemble(node_tags, points, triangles, quads, edges, periodic, blade_tags, pitch, n_suction,
              point_trailing_edge):
    """Renumber gmsh tags to 0-based indices of the used nodes only; orient; cells in Z-order; verify."""
    used = np.unique(np.concatenate([triangles.ravel(), quads.ravel()]))
    index = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    index[node_tags] = np.arange(len(node_tags))
    keep = index[used]
    renumber = np.full(len(index), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    pts = np.ascontiguousarray(points[keep], dtype=np.float64)

    def local(tags):
        out = renumber[tags.astype(np.int64)]
        if np.any(out < 0):
            raise MeshingError("gmsh boundary or periodic nodes that belong to no cell")
        return out

    tri = _counter_clockwise(pts, local(triangles).reshape(-1, 3))
    quad = _counter_clockwise(pts, local(quads).reshape(-1, 4))
    tri, quad = tri[z_order(pts, tri)], quad[z_order(pts, quad)]  # neighbours near in memory
    boundary = {name: _fluid_on_left(local(e), [tri, quad], len(pts)) for name, e in edges.items()}
    pairs = local(periodic)
    pairs = pairs[np.argsort(pts[pairs[:, 0], 0], kind="stable")]  # inlet to outlet
    _snap_periodic(pts, pairs, boundary, pitch)
    surfaces = _surface_nodes(local(blade_tags), n_suction, point_trailing_edge)
    return PassageMesh(points=pts, triangles=tri, quads=quad, boundary_edges=boundary,
                       periodic_pairs=pairs, pitch=float(pitch), surface_nodes=surfaces)


def build_passage_mesh(spec, level="medium", *, quads=False, verbose=False, min_clearance=0.1):
    """Mesh the passage of `spec` (a PassageSpec) at `level` (a key of meshing.sizing.LEVELS:
    coarse ... finest).

    quads: quad-dominant mesh by blossom recombination instead of triangles.
    verbose: show gmsh's log. min_clearance: see passage.build_domain.
    Raises MeshingError for bad geometry or an unknown level.
    """
    level_sizing = level_sizing_of(level)
    domain = build_domain(spec, min_clearance=min_clearance)
    with gmsh_session(verbose=verbose) as gmsh:
        tags = add_passage(gmsh, domain, level_sizing, quads=quads, trailing_edge=spec.trailing_edge)
        gmsh.model.mesh.generate(2)
        raw = read_mesh(gmsh, tags)
    return _assemble(*raw, pitch=domain.pitch, n_suction=domain.n_suction,
                     point_trailing_edge=spec.point_trailing_edge)
