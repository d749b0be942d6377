"""Parsers of the blade tables of a case file into :mod:`bladegen.spec` (strict validation).

A spline case holds ``[cascade]``, ``[leading_edge]``, ``[suction]``, ``[pressure]`` and
optionally ``[search]``; a coordinate case holds ``[blade]`` and ``[cascade]`` (inlet_angle,
pitch, optional exit_angle). Which one a case is follows from the presence of ``[blade]``, here
and nowhere else. Every problem raises one :class:`bladegen.errors.CaseError` naming the key
path, the value and what is allowed (see :mod:`bladegen.tables`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from bladegen.closure import DEFAULT_LENGTH
from bladegen.coordinates import MAX_BASE_FRACTION
from bladegen.errors import CaseError
from bladegen.trailing_edge import SHAPES
from bladegen.spec import (
    DEFAULT_KEEP,
    SURFACES,
    BladeSpec,
    Cascade,
    CoordinateBladeSpec,
    CoordinateCascade,
    LeadingEdge,
    LeadingEdgeSide,
    SearchSpec,
    SplineBladeSpec,
    SurfaceSpec,
    TrailingEdgeSpec,
)
from bladegen.tables import MISSING, POSITIVE, Interval, Table, field_names, readonly

SPLINE_TABLES = ("cascade", "leading_edge", "suction", "pressure", "search", "trailing_edge")
COORDINATE_TABLES = ("cascade", "blade")
_CASCADE_SPLINE = ("inlet_angle", "exit_angle", "lift_coefficient", "pitch", "throat_ratio",
                   "throat", "stagger")
_CASCADE_COORDINATES = ("inlet_angle", "exit_angle", "pitch")
_NOT_IN_COORDINATE_CASE = "not allowed in a coordinate case ([blade] gives the blade shape)"
_NOT_IN_COORDINATE_CASCADE = _NOT_IN_COORDINATE_CASE + "; [cascade] takes inlet_angle, exit_angle and pitch"
CLOSURE_LENGTHS = Interval(0.5, 10.0, lo_closed=True, hi_closed=True)
"""Allowed trailing-edge closure lengths [trailing-edge thicknesses]."""
SMOOTHING = Interval(0.0, 0.01, lo_closed=True, hi_closed=True)
"""Allowed smoothing distances of coordinate files [axial chords]."""
MAX_NODE_Y = 100.0
"""Largest |y| of a spline node [b]: a trailing edge at stagger 89 deg lies at y = 57."""
MAX_SEARCH_SETS = 1_000_000
"""Largest search grid (product of the candidate counts): the A1 grids of 15,625 sets take 1-15 s."""
TE_THICKNESS = Interval(0.0, 0.1, hi_closed=True)
"""Allowed thicknesses of a rounded trailing edge [b]."""
TE_RATIO = Interval(1.0, 5.0, lo_closed=True, hi_closed=True)
"""Allowed ratios q (semi-major over semi-minor axis) of an elliptical trailing edge [-]."""
START_CURVATURE = Interval(-1000.0, 1000.0)
"""Allowed curvature C(P1) [1/b]: a radius of curvature of at least 1e-3 axial chords (the paper's
blades have |C(P1)| of 1 to 4 and a nose radius of 5e-3)."""
THREE_HALVES_RANGE = Interval(-100.0, 100.0, lo_closed=True, hi_closed=True)
"""Allowed nu [b^(-1/2)] of a round nose (bladegen.leading_edge): a circle of radius R needs
-1 / (2 sqrt(2 R)), -11 at R = 0.001 b."""
SHOULDER_THICKNESS_RANGE = Interval(-0.5, 0.5, lo_closed=True, hi_closed=True)
"""Allowed mu [b^(1/2)] of a leading-edge shoulder (bladegen.leading_edge), as wide as root_thickness's
range was, (0, 0.5); delta + mu must stay positive too."""
SHOULDER_WIDTH_RANGE = Interval(0.0, 0.1, hi_closed=True)
"""Allowed w0 [b] of a leading-edge shoulder: a width along the construction line within the nose
region (the paper's w1 is 0.05-0.12 b)."""
ROOT_THICKNESS_RANGE = Interval(0.0, 1.0)
"""Allowed delta [b^(1/2)] of a leading-edge side (the root thickness of eq. 21): a nose radius
delta^2 cos(beta_c) / 2 up to 0.5 b. It was (0, 0.5), radii up to 0.125 b; the Mark II vane of
NASA CR-168015 (cases/MARKII) has a nose circle of 0.187 b, delta = 0.61 (2026-12-21)."""

CONSTRUCTION_Y_RANGE = Interval(-10.0, 10.0, lo_closed=True, hi_closed=True)
"""Allowed y [b] of a leading-edge construction point: ten axial chords either side, far beyond any nose's
construction parabola (Table 1's |Yc| are at most 0.41 b, B1's and B2's pressure side; the big-nose fit
bounds e2 to 30 1/b, so |Yc - e1 Xc| <= 1.2 b at Xc = 0.2: bladegen.fit.start.BIG_NOSE_E2_BOUND), but it
refuses the -3e38 b that fit wrote before that bound (issue 24)."""


def is_coordinate_case(data: Mapping[str, Any]) -> bool:
    """True when the case takes its blade from a coordinate file (it has a [blade] table)."""
    return "blade" in data


def blade_tables(data: Mapping[str, Any]) -> tuple[tuple[str, ...], dict[str, str]]:
    """The top-level tables the blade source of ``data`` reads, and the hint for each table that
    belongs to the other source (for the unknown-key message)."""
    if is_coordinate_case(data):
        return COORDINATE_TABLES, dict.fromkeys(SPLINE_TABLES[1:], _NOT_IN_COORDINATE_CASE)
    return SPLINE_TABLES, {}


def parse_blade(top: Table, directory: Path) -> BladeSpec:
    """The blade source of the case whose top-level table is ``top``; paths relative to ``directory``."""
    if is_coordinate_case(top.data):
        return _parse_coordinate_blade(top, directory)
    cascade = _parse_cascade(top.table("cascade"))
    suction = _parse_surface(top.table("suction"), cascade.trailing_edge, suction=True)
    pressure = _parse_surface(top.table("pressure"), cascade.trailing_edge, suction=False)
    _require_one_trailing_edge(suction, pressure, cascade, top.source)
    trailing_edge = _parse_trailing_edge(top.table("trailing_edge", required=False), suction, pressure)
    return SplineBladeSpec(cascade=cascade, leading_edge=_parse_leading_edge(top.table("leading_edge")),
                           suction=suction, pressure=pressure,
                           search=_parse_search(top.table("search", required=False),
                                                {"suction": suction, "pressure": pressure}),
                           trailing_edge=trailing_edge)


def _parse_trailing_edge(t: Table, suction: SurfaceSpec, pressure: SurfaceSpec) -> TrailingEdgeSpec:
    """[trailing_edge]: shape (wedge | circle | ellipse), thickness t [b] of a rounded edge, ratio q of an
    ellipse; a rounded edge is laid at the surfaces' one trailing-edge point (bladegen.trailing_edge)."""
    t.check_keys(field_names(TrailingEdgeSpec))
    shape = t.choice("shape", SHAPES, "wedge" if "thickness" not in t.data else "circle")
    if shape == "wedge":
        for key in ("thickness", "ratio", "closure"):
            if key in t.data:
                t.fail(key, t.data[key], "not allowed with shape = \"wedge\" (a sharp trailing edge); "
                                         "use shape = \"circle\" or \"ellipse\" for a rounded one")
        return TrailingEdgeSpec()
    thickness = t.number("thickness", TE_THICKNESS)
    if shape == "circle" and "ratio" in t.data:
        t.fail("ratio", t.data["ratio"], "allowed only with shape = \"ellipse\" (a circle's ratio is 1)")
    ratio = t.number("ratio", TE_RATIO, default=2.0) if shape == "ellipse" else 1.0
    if tuple(suction.trailing_edge) != tuple(pressure.trailing_edge):
        t.fail("shape", shape, f"a rounded trailing edge needs both surfaces to end at one point (its tip), but "
                               f"[suction] and [pressure] trailing_edge are {list(suction.trailing_edge)} and "
                               f"{list(pressure.trailing_edge)}")
    closure = t.data.get("closure", DEFAULT_LENGTH)
    closure = None if closure is False else t.as_number(
        "closure", closure, CLOSURE_LENGTHS, f"a number {CLOSURE_LENGTHS} (trailing-edge thicknesses: the wedge "
                                             f"that models the base region for the flow) or false (the arc itself)")
    return TrailingEdgeSpec(shape=shape, thickness=thickness, ratio=ratio, closure=closure)


def _require_one_trailing_edge(suction: SurfaceSpec, pressure: SurfaceSpec, cascade: Cascade, source: str) -> None:
    """The surfaces end at one point (a wedge) or at the two corners of a blunt base at most
    MAX_BASE_FRACTION b apart (a fitted blunt edge). A wider gap left the blade open: 0.5 b for
    [suction] trailing_edge = [1.0, -0.5] at stagger -45 passed `check` and solved (issue 23)."""
    gap = math.dist(suction.trailing_edge, pressure.trailing_edge)
    if gap <= MAX_BASE_FRACTION:
        return
    default = tuple(round(v, 6) for v in cascade.trailing_edge)
    ends = ", ".join(f"[{name}] trailing_edge = [{spec.trailing_edge[0]:g}, {spec.trailing_edge[1]:g}]"
                     for name, spec in (("suction", suction), ("pressure", pressure)))
    raise CaseError(f"{source}: {ends}: the surfaces end {gap:.4g} b apart, an open blade: they must end at one "
                    f"point (a wedge; neither key gives the default (1, tan(stagger)) = {default}) or at most "
                    f"{MAX_BASE_FRACTION:g} b apart (a blunt base)")


def _parse_cascade(t: Table) -> Cascade:
    t.check_keys(_CASCADE_SPLINE)
    inlet, exit_ = t.angle("inlet_angle"), t.angle("exit_angle")
    lift = pitch = None
    if t.exactly_one("lift_coefficient", "pitch", "CL [-] or S/b [-]") == "lift_coefficient":
        lift = t.number("lift_coefficient", Interval(0.0, 3.0, hi_closed=True))
        turning = math.tan(math.radians(inlet)) - math.tan(math.radians(exit_))
        if turning <= 0.0:
            t.fail("lift_coefficient", t.data["lift_coefficient"],
                   f"with inlet_angle = {inlet:g} and exit_angle = {exit_:g} deg, tan(alpha1) - "
                   f"tan(alpha2) = {turning:.6g} <= 0, so the pitch S = CL / (2 cos^2(alpha2) "
                   f"(tan(alpha1) - tan(alpha2))) would be <= 0; a turbine cascade with CL > 0 "
                   f"needs tan(exit_angle) < tan(inlet_angle), or give pitch instead")
    else:
        pitch = t.number("pitch", POSITIVE)
    ratio = throat = None
    if t.exactly_one("throat_ratio", "throat", "o/S [-] or o/b [-]") == "throat_ratio":
        ratio = t.number("throat_ratio", Interval(0.0, 1.0))
    else:
        throat = t.number("throat", POSITIVE)
    cascade = Cascade(inlet_angle=inlet, exit_angle=exit_, lift_coefficient=lift, pitch=pitch,
                      throat_ratio=ratio, throat=throat, stagger=t.angle("stagger"))
    if throat is not None and not throat < cascade.resolved_pitch:
        t.fail("throat", t.data["throat"],
               f"out of range; expected a number in (0, {cascade.resolved_pitch:.6g}), "
               f"below the pitch S/b")
    return cascade


def _parse_leading_edge_side(t: Table) -> LeadingEdgeSide:
    t.check_keys(field_names(LeadingEdgeSide))
    root_thickness = t.number("root_thickness", ROOT_THICKNESS_RANGE)
    shoulder = t.number("shoulder_thickness", SHOULDER_THICKNESS_RANGE, default=0.0)
    if not root_thickness + shoulder > 0.0:
        t.fail("shoulder_thickness", shoulder, f"out of range; root_thickness + shoulder_thickness must be positive "
               f"(the thickness root beyond the shoulder), expected a number above {-root_thickness:g}")
    width = None
    if shoulder != 0.0 or "shoulder_width" in t.data:
        width = t.number("shoulder_width", SHOULDER_WIDTH_RANGE)  # required with a shoulder
    return LeadingEdgeSide(construction_point=t.point("construction_point", Interval(0.0, 1.0),
                                                      y_interval=CONSTRUCTION_Y_RANGE),
                           root_thickness=root_thickness,
                           three_halves_thickness=t.number("three_halves_thickness", THREE_HALVES_RANGE, default=0.0),
                           shoulder_thickness=shoulder, shoulder_width=width,
                           circle_width=t.number("circle_width", SHOULDER_WIDTH_RANGE, default=None))


def _parse_leading_edge(t: Table) -> LeadingEdge:
    t.check_keys(field_names(LeadingEdge))
    return LeadingEdge(construction_angle=t.angle("construction_angle"),
                       suction=_parse_leading_edge_side(t.table("suction")),
                       pressure=_parse_leading_edge_side(t.table("pressure")))


def _parse_nodes(t: Table, trailing_edge_x: float) -> np.ndarray:
    raw = t.data.get("nodes", MISSING)
    if not isinstance(raw, list) or not raw:
        t.fail("nodes", raw, "expected a non-empty list of nodes [[x, y], ...] from P1 to the node "
                             "before the trailing edge (the trailing edge is the last node)")
    points = [t.as_point(f"nodes[{i}]", p) for i, p in enumerate(raw)]
    previous = 0.0
    for i, (x, y) in enumerate(points):
        if not abs(y) <= MAX_NODE_Y:  # y = 1e300 failed later as a throat that cannot be reached
            t.fail(f"nodes[{i}]", raw[i], f"node y must lie within {MAX_NODE_Y:g} axial chords of the leading edge "
                                          f"(nodes are [x, y] in axial chords b)")
        if not x > previous:
            where = "the leading edge x = 0" if i == 0 else f"previous x = {previous:g}"
            t.fail(f"nodes[{i}]", raw[i],
                   f"node x must increase strictly from P1 to the trailing edge ({where})")
        if not x < trailing_edge_x:
            t.fail(f"nodes[{i}]", raw[i],
                   f"node x must lie below the trailing-edge x = {trailing_edge_x:g}")
        previous = x
    return readonly(points)


def _throat_node(t: Table, listed: int) -> int:
    """The suction node placed on the throat circle: 0 (none) or an interior node 2..listed (P1
    starts the leading edge, the trailing edge is fixed); default the last listed node."""
    interior = f"2..{listed}" if listed >= 2 else "none with one listed node"
    default = listed if listed >= 2 else 0
    value = t.integer("throat_node", 0, listed, default)
    if value == 1:
        t.fail("throat_node", value, f"expected 0 (no throat node) or an interior node {interior} "
                                     f"(P1 starts the leading edge)")
    return value


def _parse_surface(t: Table, default_trailing_edge: tuple[float, float],
                   suction: bool) -> SurfaceSpec:
    keys = field_names(SurfaceSpec)
    if suction:
        t.check_keys(keys)
    else:
        t.check_keys((k for k in keys if k != "throat_node"),
                     {"throat_node": "allowed only in [suction]: the throat lies on the suction surface"})
    trailing_edge = t.point("trailing_edge", POSITIVE, default_trailing_edge)
    nodes = _parse_nodes(t, trailing_edge[0])
    throat_node = _throat_node(t, len(nodes)) if suction else None
    return SurfaceSpec(nodes=nodes, start_angle=t.angle("start_angle"), end_angle=t.angle("end_angle"),
                       start_curvature=t.number("start_curvature", START_CURVATURE), trailing_edge=trailing_edge,
                       throat_node=throat_node)


_NODE_PARAMETER = re.compile(r"([xy])([0-9]+)")
_SCALAR_PARAMETERS = ("start_angle", "end_angle", "start_curvature")


def _candidate(t: Table, label: str, value: Any, name: str, surface: SurfaceSpec) -> float:
    """One candidate value of search parameter ``name``."""
    if name.endswith("_angle"):
        return t.as_angle(label, value)
    if name.startswith("x"):
        return t.as_number(label, value, Interval(0.0, surface.trailing_edge[0]))
    return t.as_number(label, value)


def _parse_range(t: Table, name: str, surface: SurfaceSpec) -> np.ndarray:
    """Candidates of ``name``: a list of values or a table {min, max, count} (linearly spaced)."""
    value = t.data[name]
    if isinstance(value, list) and value:
        return readonly([_candidate(t, f"{name}[{i}]", v, name, surface)
                          for i, v in enumerate(value)])
    if not isinstance(value, dict):
        t.fail(name, value, "expected a non-empty list of candidate values or a table {min, max, count}")
    spec = t.table(name)
    spec.check_keys(("min", "max", "count"))
    for bound in ("min", "max"):
        if bound not in spec.data:
            spec.absent(bound, MISSING, "a number")
    lo, hi = (_candidate(spec, bound, spec.data[bound], name, surface) for bound in ("min", "max"))
    count = spec.integer("count", 1, MAX_SEARCH_SETS)
    if lo > hi:
        spec.fail("max", value["max"], f"expected max >= min = {lo:g}")
    if count == 1 and lo != hi:
        spec.fail("count", count, "count = 1 needs min == max; use count >= 2 or a list of values")
    return readonly(np.linspace(lo, hi, count))


def _parse_ranges(t: Table, surface: SurfaceSpec) -> Mapping[str, np.ndarray]:
    listed = len(surface.nodes)
    names = _SCALAR_PARAMETERS + tuple(f"{c}{k}" for k in range(1, listed + 1) for c in "xy")
    ranges = {}
    for name in t.data:
        node = _NODE_PARAMETER.fullmatch(name)
        if name not in names:
            t.reject(name, names, f"node {node[2]} is not a listed node of this surface (nodes "
                                  f"1..{listed}; the trailing edge is not searched)" if node else "")
        if node and int(node[2]) == surface.throat_node:
            t.fail(name, t.data[name], f"node {node[2]} is placed on the throat circle (throat_node = "
                                       f"{surface.throat_node}); set throat_node = 0 to search it")
        ranges[name] = _parse_range(t, name, surface)
    lo, hi = surface.nodes[:, 0].copy(), surface.nodes[:, 0].copy()
    for k in range(1, listed + 1):
        if f"x{k}" in ranges:
            lo[k - 1], hi[k - 1] = ranges[f"x{k}"].min(), ranges[f"x{k}"].max()
    for k in range(2, listed + 1):
        if not lo[k - 1] > hi[k - 2]:
            name = f"x{k}" if f"x{k}" in ranges else f"x{k - 1}"
            t.fail(name, t.data[name], f"node x must increase strictly in every combination, but x{k - 1} "
                                       f"reaches {hi[k - 2]:g} and x{k} goes down to {lo[k - 1]:g}")
    return MappingProxyType(ranges)


def _parse_search_spec(t: Table, surface: SurfaceSpec) -> SearchSpec:
    t.check_keys(field_names(SearchSpec))
    segments = len(surface.nodes)
    what = f"one per spline segment: {segments} segments"
    spec = SearchSpec(ranges=_parse_ranges(t.table("ranges", required=False), surface),
                      keep=t.integer("keep", 1, default=DEFAULT_KEEP),
                      exponents=t.positive_list("exponents", segments, what),
                      weights=t.positive_list("weights", segments, what))
    if spec.combinations > MAX_SEARCH_SETS:
        t.fail("ranges", t.data["ranges"], f"{spec.combinations:,} parameter sets; at most {MAX_SEARCH_SETS:,} "
                                           f"are searched (about a minute on 2 cores); use fewer candidates",
               table=True)
    return spec


def _parse_search(t: Table, surfaces: Mapping[str, SurfaceSpec]) -> Mapping[str, SearchSpec]:
    t.check_keys(SURFACES)
    return MappingProxyType({name: _parse_search_spec(t.table(name), surfaces[name])
                             for name in SURFACES if name in t.data})


def _parse_coordinate_blade(top: Table, directory: Path) -> CoordinateBladeSpec:
    c = top.table("cascade")
    c.check_keys(_CASCADE_COORDINATES, dict.fromkeys(_CASCADE_SPLINE, _NOT_IN_COORDINATE_CASCADE))
    cascade = CoordinateCascade(inlet_angle=c.angle("inlet_angle"), exit_angle=c.angle("exit_angle", None),
                                pitch=c.number("pitch", POSITIVE))
    t = top.table("blade")
    t.check_keys(("coordinates", "smoothing", "trailing_edge_closure"))
    name = t.string("coordinates")
    path = (directory / name).resolve()
    if path.is_dir():
        t.fail("coordinates", name, f"{path} is a directory; expected a coordinate file")
    if not path.is_file():
        t.fail("coordinates", name,
               f"file not found: {path} (paths are relative to the case directory)")
    closure = t.data.get("trailing_edge_closure", "auto")
    if closure is False:
        closure = None
    elif closure != "auto":
        closure = t.as_number("trailing_edge_closure", closure, CLOSURE_LENGTHS,
                              f"a number {CLOSURE_LENGTHS} (trailing-edge thicknesses) or false (no closure)")
    return CoordinateBladeSpec(cascade=cascade, coordinates=path,
                               smoothing=t.number("smoothing", SMOOTHING, default=0.0),
                               trailing_edge_closure=closure)
