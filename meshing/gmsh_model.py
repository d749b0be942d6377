"""The passage as a gmsh model (built-in kernel): geometry, periodicity, size field, groups.

Curves: the blade as one straight line per pair of consecutive blade points (each meshed with
exactly one element, so the mesh boundary is the given polygon), the lower periodic line as a
spline through the domain's samples, the upper one as its copy translated by (0, S) and made
periodic to it, and straight inlet and outlet lines. Works inside a `gmsh_session`.
"""

from dataclasses import dataclass

import numpy as np

from meshing.sizing import TRAILING_EDGE_BLEND, TRAILING_EDGE_DOWNSTREAM, TRAILING_EDGE_UPSTREAM

BOUNDARY_NAMES = ("inlet", "outlet", "periodic_lower", "periodic_upper", "blade")


@dataclass(frozen=True)
class ModelTags:
    """gmsh tags of the passage entities."""

    surface: int
    curves: dict  # boundary name -> list of curve tags
    upper: int
    lower: int
    blade_points: list  # point tags of the blade polygon, in its order


def translation(dy):
    """Row-major 4x4 affine matrix of the translation (0, dy, 0), as gmsh wants it."""
    return [1, 0, 0, 0, 0, 1, 0, dy, 0, 0, 1, 0, 0, 0, 0, 1]


def add_passage(gmsh, domain, sizing, quads=False, trailing_edge=None):
    """Build the geometry, mesh constraints and physical groups of `domain`; return ModelTags.
    trailing_edge: a `meshing.sizing.TrailingEdgeRegion` refined behind the blade, or None."""
    geo = gmsh.model.geo
    blade_points = [geo.addPoint(x, y, 0.0) for x, y in domain.blade]
    n = len(blade_points)
    blade = [geo.addLine(blade_points[i], blade_points[(i + 1) % n]) for i in range(n)]
    lower_points = [geo.addPoint(x, y, 0.0) for x, y in domain.lower]
    upper_points = [geo.addPoint(x, y, 0.0) for x, y in domain.upper]
    lower = geo.addSpline(lower_points)
    upper = geo.addSpline(upper_points)
    outlet = geo.addLine(lower_points[-1], upper_points[-1])
    inlet = geo.addLine(upper_points[0], lower_points[0])
    outer = geo.addCurveLoop([lower, outlet, -upper, inlet])
    surface = geo.addPlaneSurface([outer, geo.addCurveLoop(blade)])
    for line in blade:
        geo.mesh.setTransfiniteCurve(line, 2)
    geo.synchronize()
    gmsh.model.mesh.setPeriodic(1, [upper], [lower], translation(domain.pitch))

    curves = {"inlet": [inlet], "outlet": [outlet], "periodic_lower": [lower],
              "periodic_upper": [upper], "blade": blade}
    for name, tags in curves.items():
        gmsh.model.setPhysicalName(1, gmsh.model.addPhysicalGroup(1, tags), name)
    gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, [surface]), "fluid")

    h_max = sizing.cap(domain.pitch)
    field = gmsh.model.mesh.field
    extend = field.add("Extend")
    field.setNumbers(extend, "CurvesList", blade)
    field.setNumber(extend, "DistMax", sizing.blend_distance(domain.pitch))
    field.setNumber(extend, "SizeMax", h_max)
    field.setNumber(extend, "Power", 1.0)
    field.setAsBackgroundMesh(extend if trailing_edge is None else
                              _with_trailing_edge_region(field, extend, domain, h_max, trailing_edge))
    options = {
        "Mesh.MeshSizeExtendFromBoundary": 0,
        "Mesh.MeshSizeFromPoints": 0,
        "Mesh.MeshSizeFromCurvature": 0,
        "Mesh.MeshSizeMax": h_max,
        "Mesh.Algorithm": 8 if quads else 6,  # Frontal-Delaunay (for quads)
        "Mesh.RecombineAll": 1 if quads else 0,
        "Mesh.RecombinationAlgorithm": 1,  # blossom
    }
    for option, value in options.items():
        gmsh.option.setNumber(option, value)
    return ModelTags(surface=surface, curves=curves, upper=upper, lower=lower, blade_points=blade_points)


def _with_trailing_edge_region(field, extend, domain, h_max, region):
    """The field min(extend, box): ``region.factor`` h_max inside the trailing-edge band."""
    x_te = float(np.max(domain.blade[:, 0]))
    box = field.add("Box")
    for name, value in {"VIn": region.factor * h_max, "VOut": h_max, "XMin": x_te - TRAILING_EDGE_UPSTREAM,
                        "XMax": x_te + TRAILING_EDGE_DOWNSTREAM, "YMin": -1e6, "YMax": 1e6,
                        "Thickness": TRAILING_EDGE_BLEND}.items():
        field.setNumber(box, name, value)
    smaller = field.add("Min")
    field.setNumbers(smaller, "FieldsList", [extend, box])
    return smaller


def read_mesh(gmsh, tags):
    """Raw mesh of the model in gmsh node tags.

    Returns (node_tags (N,), points (N, 2), triangles (T, 3), quads (Q, 4),
    edges {name: (E, 2)}, periodic (P, 2) rows (lower tag, upper tag), blade (B,) the node tag of
    each blade polygon point).
    """
    mesh = gmsh.model.mesh
    node_tags, coords, _ = mesh.getNodes()
    points = coords.reshape(-1, 3)[:, :2]
    cells = {3: np.zeros((0, 3), np.uint64), 4: np.zeros((0, 4), np.uint64)}
    for kind, _, nodes in zip(*mesh.getElements(2, tags.surface)):
        corners = gmsh.model.mesh.getElementProperties(kind)[3]
        cells[corners] = nodes.reshape(-1, corners)
    edges = {}
    for name, curve_tags in tags.curves.items():
        pieces = [mesh.getElements(1, curve)[2][0].reshape(-1, 2) for curve in curve_tags]
        edges[name] = np.concatenate(pieces)
    master, upper_nodes, lower_nodes, _ = mesh.getPeriodicNodes(1, tags.upper, includeHighOrderNodes=False)
    if master != tags.lower:
        raise RuntimeError(f"gmsh reports curve {master} as the periodic master, expected {tags.lower}")
    periodic = np.stack([lower_nodes, upper_nodes], axis=1)
    blade = np.array([mesh.getNodes(0, tag)[0][0] for tag in tags.blade_points], dtype=np.uint64)
    return node_tags, points, cells[3], cells[4], edges, periodic, blade
