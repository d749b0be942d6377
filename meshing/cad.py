"""Blade geometry into CAD files through gmsh's OpenCASCADE kernel: STEP, IGES and BREP.

Each curve goes in as the B-spline it is (``gmsh.model.occ.addBSpline`` with its control points,
knots and multiplicities, every weight 1), so the file holds bladegen's own splines
(bladegen.bspline), not a fit to points. Curves that meet share their end vertex, so a profile
is one closed wire (no face: OCC's plane face would double the time of a coordinate blade's
export, 400-knot curves, and a CAD user makes it in one click).

Units: OCC writes STEP and IGES files in millimetres. STEP converts from the model's unit
(``xstep.cascade.unit``, gmsh's Geometry.OCCTargetUnit); gmsh's IGES writer does not (it writes
the model's numbers and declares millimetres), so a profile is built in millimetres for both. STEP stores 12 significant digits, so a coordinate of
order L carries a rounding of at most 5e-13 L.

This is the meshing package's because the kernel, its sessions (meshing.session) and the
tessellation of a solid into a surface mesh (STL) are gmsh's; the geometry library stays free of
gmsh and hands over plain B-spline data.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bladegen.bspline import BSplineCurve

from .errors import MeshingError

UNITS = {"mm": "MM", "cm": "CM", "m": "M", "in": "INCH"}
"""Length units of a CAD model: case-file name -> OpenCASCADE name."""
MILLIMETRES = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
CAD_FORMATS = (".step", ".iges", ".brep")
VERTEX_TOLERANCE = 1e-9
"""Curve ends closer than this (relative to the model's size) are one vertex."""


@contextmanager
def quiet_stdout():
    """Silence the C++ side's standard output (OCC's STEP writer prints transfer statistics)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


class Vertices:
    """End points of curves in an OCC model, one tag per distinct point."""

    def __init__(self, occ, size: float):
        self.occ, self.tolerance, self.points, self.tags = occ, VERTEX_TOLERANCE * size, [], []

    def tag(self, point: np.ndarray) -> int:
        for known, tag in zip(self.points, self.tags):
            if np.linalg.norm(known - point) <= self.tolerance:
                return tag
        tag = self.occ.addPoint(*point)
        self.points.append(point)
        self.tags.append(tag)
        return tag


def in_space(points: np.ndarray, z: float = 0.0) -> np.ndarray:
    """Control points as (n, 3): planar ones at height z."""
    points = np.asarray(points, dtype=float)
    return points if points.shape[1] == 3 else np.column_stack([points, np.full(points.shape[0], z)])


def add_bspline(occ, curve: BSplineCurve, vertices: Vertices) -> int:
    """One B-spline curve in the OCC model, its ends shared through ``vertices``; its tag."""
    points = in_space(curve.control_points)
    inner = [occ.addPoint(*p) for p in points[1:-1]]
    tags = [vertices.tag(points[0])] + inner + [vertices.tag(points[-1])]
    tag = occ.addBSpline(tags, degree=curve.degree, weights=[1.0] * len(tags), knots=list(map(float, curve.knots)),
                         multiplicities=[int(m) for m in curve.multiplicities])
    occ.remove([(0, t) for t in inner])  # the control points are the curve's data, not model vertices
    return tag


def add_closed_wire(occ, curves: Sequence[BSplineCurve], vertices: Vertices, wire: bool = False) -> tuple[list[int], int]:
    """The curves as one closed curve loop (or a wire, for lofts), chained by their shared ends in
    any order and direction: (curve tags in the given order, loop or wire tag). Raises
    MeshingError when they do not close."""
    tags = [add_bspline(occ, c, vertices) for c in curves]
    ends = {tag: (vertices.tag(in_space(c.control_points)[0]), vertices.tag(in_space(c.control_points)[-1]))
            for tag, c in zip(tags, curves)}
    first = tags[0]
    signed, at, remaining = [first], ends[first][1], set(tags[1:])
    while remaining:
        following = next((t for t in sorted(remaining) if at in ends[t]), None)
        if following is None:
            raise MeshingError(f"the profile's curves do not close: no curve continues from vertex {at}")
        forward = ends[following][0] == at
        signed.append(following if forward else -following)
        at = ends[following][1] if forward else ends[following][0]
        remaining.discard(following)
    if at != ends[first][0]:
        raise MeshingError("the profile's curves do not close: the last one does not end where the first starts")
    return tags, (occ.addWire(signed, checkClosed=True) if wire else occ.addCurveLoop(signed))


def write_model(gmsh, paths: Iterable[Path]) -> None:
    """Write the synchronised OCC model to each path (its suffix picks the format)."""
    for path in paths:
        if Path(path).suffix not in CAD_FORMATS + (".stl",):
            raise MeshingError(f"{path}: unknown CAD format; expected one of {', '.join(CAD_FORMATS + ('.stl',))}")
        with quiet_stdout():
            gmsh.write(str(path))


def write_profile(curves: Sequence[BSplineCurve], paths: Iterable[Path], unit: str = "mm", scale: float = 1.0) -> None:
    """A closed planar profile (the curves in any order around it, z = 0) as one wire, scaled by
    ``scale`` [unit per curve unit], written to each of ``paths`` (in millimetres, see above)."""
    scaled = [c.transformed(c.control_points * (scale * MILLIMETRES[unit])) for c in curves]
    size = max(float(np.ptp(np.vstack([c.control_points for c in scaled]), axis=0).max()), 1e-300)
    from .session import gmsh_session  # gmsh on first use: a case's [cad] unit is read without it

    with gmsh_session("cad") as gmsh:
        gmsh.option.setString("Geometry.OCCTargetUnit", "MM")
        occ = gmsh.model.occ
        add_closed_wire(occ, scaled, Vertices(occ, size))
        occ.synchronize()
        write_model(gmsh, paths)


@dataclass(frozen=True)
class LoftResult:
    """The lofted solid as measured in the OCC model, and its surface mesh."""

    volume: float
    """Volume of the solid [unit^3]: the divergence theorem on its lateral faces (see
    lateral_volume) when its caps are planes z = const, else OCC's mass properties."""
    volume_method: str
    """"divergence theorem" or "OCC mass properties" (OCC's integration is approximate: 6e-4 off
    on a prism of A2 where the divergence theorem is exact to 1e-13)."""
    closed: bool
    """True when every edge of the solid's boundary bounds exactly two of its faces."""
    faces: int
    triangles: int
    """Triangles of the STL surface mesh."""
    mesh_size: float
    """Largest edge of the STL mesh [unit]."""


QUADRATURE = (128, 4, 6)
"""Sub-intervals in u (along the profile) and v (spanwise) and Gauss-Legendre points in each."""


LC_INTEGRATION = 1e-3
"""gmsh's precision of the size integral along curves (default 1e-9): the curvature-sized 1D mesh
of the sections' B-splines in 0.07 s instead of 2.6 s, the same number of triangles within 0.4 %."""


def _gauss_grid(lo: float, hi: float, intervals: int, points: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(points)
    edges = np.linspace(lo, hi, intervals + 1)
    h = np.diff(edges)
    return (edges[:-1, None] + h[:, None] * 0.5 * (x + 1.0)).ravel(), (h[:, None] * 0.5 * w).ravel()


def face_flux_x(gmsh, volume: int, face: int) -> float:
    """Integral of x n_x dA over an untrimmed face with the outward normal of ``volume``: Gauss-
    Legendre over its parameter rectangle, with the position and tangents from OCC (getValue,
    getDerivative); outward is decided by gmsh.model.isInside at a point off the face's middle."""
    (u0, v0), (u1, v1) = (np.ravel(b) for b in gmsh.model.getParametrizationBounds(2, face))
    u, wu = _gauss_grid(u0, u1, *QUADRATURE[::2])
    v, wv = _gauss_grid(v0, v1, *QUADRATURE[1:])
    uv = np.column_stack([np.repeat(u, v.size), np.tile(v, u.size)]).ravel()
    points = np.reshape(gmsh.model.getValue(2, face, uv), (-1, 3))
    tangents = np.reshape(gmsh.model.getDerivative(2, face, uv), (-1, 6))
    normal = np.cross(tangents[:, :3], tangents[:, 3:])
    flux = float(np.sum(points[:, 0] * normal[:, 0] * np.outer(wu, wv).ravel()))
    middle = points.shape[0] // 2
    probe = points[middle] + 1e-4 * np.ptp(points, axis=0).max() * normal[middle] / np.linalg.norm(normal[middle])
    return -flux if gmsh.model.isInside(3, volume, list(probe)) else flux


def lateral_volume(gmsh, volume: int) -> float | None:
    """V = closed-integral of x n_x dA (divergence theorem with the field (x, 0, 0)). Plane caps
    z = const have n_x = 0 and are left out, so only the lateral faces, whose parameter
    rectangles are the whole faces, are integrated; None when a cap is not such a plane."""
    total = 0.0
    for _, face in gmsh.model.getBoundary([(3, volume)], oriented=False):
        if gmsh.model.getType(2, face) == "Plane":
            normal = np.ravel(gmsh.model.getNormal(face, [0.5, 0.5]))
            if abs(normal[0]) > 1e-12:
                return None
            continue
        total += face_flux_x(gmsh, volume, face)
    return total


CUT_POINTS = 200
"""Points per lateral face of the cuts that check a loft for self-intersection."""


def spanwise_cut(gmsh, face: int, level: float, annular: bool, count: int = CUT_POINTS) -> np.ndarray:
    """Points of a lateral face where its spanwise coordinate (z, or the radius sqrt(y^2 + z^2) in
    an annulus) equals ``level``: at ``count`` parameters u, v by Newton's method on OCC's exact
    position and tangents (a boolean section would approximate the curve, to about 1e-4 chords)."""
    (u0, v0), (u1, v1) = (np.ravel(b) for b in gmsh.model.getParametrizationBounds(2, face))
    u = np.linspace(u0, u1, count)
    v = np.full(count, 0.5 * (v0 + v1))
    for _ in range(50):
        uv = np.column_stack([u, v]).ravel()
        p = np.reshape(gmsh.model.getValue(2, face, uv), (-1, 3))
        dv = np.reshape(gmsh.model.getDerivative(2, face, uv), (-1, 6))[:, 3:]
        if annular:
            height = np.hypot(p[:, 1], p[:, 2])
            slope = (p[:, 1] * dv[:, 1] + p[:, 2] * dv[:, 2]) / height
        else:
            height, slope = p[:, 2], dv[:, 2]
        if np.max(np.abs(height - level)) <= 1e-12 * max(1.0, abs(level)):
            return p
        v = np.clip(v - (height - level) / slope, v0, v1)
    raise MeshingError(f"the loft's face {face} does not reach the span position {level:g} everywhere: it folds "
                       f"back along the span")


def crossing_segments(polylines: Sequence[np.ndarray]) -> np.ndarray | None:
    """A point where two segments of the polylines (2D) cross in their interiors, or None. Segments
    that share an end (neighbours in a polyline, or polylines meeting at a face edge) do not count."""
    segments = np.vstack([np.stack([line[:-1], line[1:]], axis=1) for line in polylines])  # (n, 2, 2)
    a, b = segments[:, None, 0], segments[:, None, 1]
    c, d = segments[None, :, 0], segments[None, :, 1]

    def cross(o, p, q):
        return (p[..., 0] - o[..., 0]) * (q[..., 1] - o[..., 1]) - (p[..., 1] - o[..., 1]) * (q[..., 0] - o[..., 0])

    scale = np.ptp(segments.reshape(-1, 2), axis=0).max()
    eps = 1e-9 * scale**2
    d1, d2, d3, d4 = cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d)
    hit = (d1 * d2 < -eps * eps) & (d3 * d4 < -eps * eps)
    hit &= (np.abs(d1) > eps) & (np.abs(d2) > eps) & (np.abs(d3) > eps) & (np.abs(d4) > eps)
    i, _ = np.nonzero(np.triu(hit, 1))
    return None if i.size == 0 else segments[i[0], 0]


def _straddles(gmsh, face: int, level: float, annular: bool) -> bool:
    """True for a lateral face: its spanwise coordinate runs across ``level`` (the caps' do not)."""
    (u0, v0), (u1, v1) = (np.ravel(b) for b in gmsh.model.getParametrizationBounds(2, face))
    uv = np.array([[u, v] for u in np.linspace(u0, u1, 5) for v in np.linspace(v0, v1, 5)]).ravel()
    p = np.reshape(gmsh.model.getValue(2, face, uv), (-1, 3))
    height = np.hypot(p[:, 1], p[:, 2]) if annular else p[:, 2]
    return bool(height.min() < level < height.max())


def chained(polylines: Sequence[np.ndarray]) -> np.ndarray:
    """The polylines (2D) joined end to end, each turned round where needed, into one closed polygon."""
    remaining = [np.asarray(p) for p in polylines[1:]]
    loop = [np.asarray(polylines[0])]
    while remaining:
        end = loop[-1][-1]
        gaps = [min(np.linalg.norm(p[0] - end), np.linalg.norm(p[-1] - end)) for p in remaining]
        following = remaining.pop(int(np.argmin(gaps)))
        loop.append(following if np.linalg.norm(following[0] - end) <= np.linalg.norm(following[-1] - end)
                    else following[::-1])
    return np.vstack(loop)


def polygon_area(points: np.ndarray) -> float:
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))


PINCH_RATIO = 0.2
"""A cut between two sections with less than this fraction of the smaller section's area is a pinch."""


def check_self_intersection(gmsh, volume: int, levels: Sequence[float], annular: bool,
                            areas: Sequence[tuple[float, float]] = ()) -> None:
    """Cut the loft's lateral faces at each spanwise level (halfway between its sections) and
    raise MeshingError where a cut crosses itself (the loft would self-intersect there) or, with
    ``areas`` (the two neighbouring sections' areas per level), where its area falls below
    PINCH_RATIO of the smaller (the loft pinches: sections turned too far apart). The sections
    themselves are checked by the design checks (surfaces do not cross)."""
    faces = gmsh.model.getBoundary([(3, volume)], oriented=False)
    for i, level in enumerate(levels):
        cuts = [spanwise_cut(gmsh, face, level, annular) for _, face in faces
                if _straddles(gmsh, face, level, annular)]
        if annular:  # unroll the cylinder: (x, r theta)
            cuts = [np.column_stack([c[:, 0], level * np.arctan2(c[:, 1], c[:, 2])]) for c in cuts]
        else:
            cuts = [c[:, :2] for c in cuts]
        where = crossing_segments(cuts)
        if where is not None:
            raise MeshingError(f"the loft crosses itself between its sections: its cut at span position {level:g} "
                               f"intersects itself near ({where[0]:.4g}, {where[1]:.4g}); the sections change too "
                               f"much between neighbours (twist, stagger or shape): add sections between them")
        if i < len(areas) and polygon_area(chained(cuts)) < PINCH_RATIO * min(areas[i]):
            raise MeshingError(f"the loft pinches between its sections: its cut at span position {level:g} has "
                               f"{polygon_area(chained(cuts)):.4g} of the neighbouring sections' areas "
                               f"{areas[i][0]:.4g} and {areas[i][1]:.4g}; the sections turn or change too much "
                               f"between neighbours: add sections between them")


def _closed_shell(gmsh, volume: int) -> tuple[bool, int]:
    """(every boundary edge of the volume shared by exactly two of its faces, number of faces)."""
    faces = gmsh.model.getBoundary([(3, volume)], oriented=False)
    count: dict[int, int] = {}
    for _, face in faces:
        for _, edge in gmsh.model.getBoundary([(2, face)], oriented=False):
            count[abs(edge)] = count.get(abs(edge), 0) + 1
    return bool(count) and all(n == 2 for n in count.values()), len(faces)


def _loft(occ, wires: list[int], planar: bool) -> int:
    """The solid through ``wires``: OCC's ThruSections with its plane caps, or, where the end
    profiles are not planar (an annulus), the lateral faces, a filling surface through each end
    profile, sewn into a shell and a volume."""
    if planar:
        lofted = occ.addThruSections(wires, makeSolid=True, makeRuled=False)
        solids = [tag for dim, tag in lofted if dim == 3]
        if len(solids) != 1:
            raise MeshingError(f"the loft gave {len(solids)} solids instead of one")
        return solids[0]
    lateral = [tag for dim, tag in occ.addThruSections(wires, makeSolid=False, makeRuled=False) if dim == 2]
    caps = [occ.addSurfaceFilling(wires[0]), occ.addSurfaceFilling(wires[-1])]
    return occ.addVolume([occ.addSurfaceLoop(lateral + caps, sewing=True)])


def write_loft(sections: Sequence[Sequence[BSplineCurve]], step: Path, stl: Path, unit: str = "mm",
               mesh_size: float | None = None, curvature_points: int = 12,
               levels: Sequence[float] = (), areas: Sequence[tuple[float, float]] = ()) -> LoftResult:
    """A closed solid lofted through the closed profiles ``sections`` (hub to tip, each a closed
    chain of curves in space; OCC BRepOffsetAPI_ThruSections, smooth, not ruled), written to
    ``step``, and its surface mesh (edges at most ``mesh_size``, default 1/20 of the model's size,
    and ``curvature_points`` per 2 pi of turning) to ``stl``. ``levels``: spanwise positions (z, or
    radii where the profiles are not planar) where the loft is cut and checked for self-
    intersection and, with the neighbouring sections' ``areas``, pinching (check_self_intersection). Raises MeshingError naming the cause
    when OCC cannot loft them or the result is not one closed solid."""
    points = np.vstack([c.control_points for s in sections for c in s])
    size = max(float(np.ptp(points, axis=0).max()), 1e-300)
    planar = all(np.ptp(np.vstack([c.control_points for c in s])[:, 2]) <= 1e-12 * size for s in sections)
    from .session import gmsh_session  # gmsh on first use: a case's [cad] unit is read without it

    with gmsh_session("loft") as gmsh:
        gmsh.option.setString("Geometry.OCCTargetUnit", UNITS[unit])
        occ = gmsh.model.occ
        vertices = Vertices(occ, size)
        wires = [add_closed_wire(occ, list(s), vertices, wire=True)[1] for s in sections]
        try:
            volume = _loft(occ, wires, planar)
            occ.synchronize()
        except Exception as error:  # noqa: BLE001 - gmsh's API raises bare Exception for every OCC failure
            raise MeshingError(f"OCC cannot loft the {len(wires)} sections into a solid: {error}") from None
        closed, faces = _closed_shell(gmsh, volume)
        if not closed:
            raise MeshingError(f"the loft through {len(wires)} sections is not a closed solid (an edge of its "
                               f"{faces} faces does not bound exactly two of them)")
        check_self_intersection(gmsh, volume, levels, not planar, areas)
        exact = lateral_volume(gmsh, volume) if planar else None
        measured = exact if exact is not None else occ.getMass(3, volume)
        write_model(gmsh, [step])
        h = mesh_size or 0.05 * size
        for option, value in {"Mesh.MeshSizeMax": h, "Mesh.MeshSizeFromCurvature": curvature_points,
                              "Mesh.Algorithm": 6, "Mesh.LcIntegrationPrecision": LC_INTEGRATION}.items():
            gmsh.option.setNumber(option, value)
        gmsh.model.mesh.generate(2)
        triangles = sum(len(t) // 3 for t in gmsh.model.mesh.getElements(2)[2])
        write_model(gmsh, [stl])
    return LoftResult(float(measured), "divergence theorem" if exact is not None else "OCC mass properties",
                      closed, faces, int(triangles), h)
