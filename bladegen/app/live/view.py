"""What the page shows of one design, computed without a page: typed results of plain arrays.

:func:`design_view` turns a validated case and its blade section into a :class:`LiveView`: the
cascade (three blades, nodes, throat circle and line), curvature and dC/dx against x for each
surface, the geometric checks (:func:`bladegen.analysis.geometric_checks`) with where they fail,
and the panel-method surface Mach number with the Karman-Tsien range flags of every point.
:func:`design_figures` adds the key numbers of the full geometry report (throat, area,
thickness), which take some 40 % more time, so the page asks for them after the rest.

The panel solves on the run pipeline's own surface points at PREVIEW_LEVEL (same clustering,
same count), so the preview is what ``bladegen solve --solver panel --level coarse`` gives: at
the speed of a slider (a quarter of the medium level's panel work; the panel speeds differ from
the medium level's by about 1e-3 of V1, bench_panel), with the Euler solve one click away for
the accurate answer. The points of a surface are reused while the surface is unchanged
(:class:`PointsCache`), so a change on one surface re-clusters only that one.
"""

from __future__ import annotations

import hashlib
import time
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from bladegen.analysis import analyse, geometric_checks, per_part
from bladegen.geometry_report import Check
from bladegen.blade_pictures import outline
from bladegen.points import SurfacePoints, cluster
from bladegen.section import BladeSection
from bladegen.surface import BladeSurface
from meshing.sizing import blade_points
from solver.panel.compressible import surface_mach

from ..case import Case
from bladegen.app.run.pipeline import solve

PREVIEW_SOLVER = "panel"
CURVATURE_SAMPLES = 1600
"""Curvature samples per surface, spread over its parts (at least 8 a part: a coordinate surface
has one part per input interval)."""
CIRCLE_POINTS = 361
FINGERPRINT_PER_PART = 8
"""Parameters per surface part at which a surface's position and derivatives identify it."""

PREVIEW_LEVEL = "coarse"
"""The level of the live panel preview's surface points (meshing.sizing.LEVELS)."""


@dataclass(frozen=True, eq=False)
class SurfaceCurvature:
    """Curvature C [1/b] and its slope dC/dx [1/b^2] along one surface, against x [b]."""

    x: np.ndarray
    curvature: np.ndarray
    dcurvature_dx: np.ndarray
    nose: np.ndarray
    """True at the samples on the nose (the leading edge of a designed blade, before P1)."""
    node_x: np.ndarray
    """x of the spline nodes P1..Pn (empty for a coordinate blade), and the values there."""
    node_curvature: np.ndarray
    node_dcurvature_dx: np.ndarray


@dataclass(frozen=True, eq=False)
class CascadeView:
    """Three blades of the cascade with the spline nodes and the throat."""

    blades: tuple[np.ndarray, ...]
    """Closed outlines (N, 2) of the blades at y offsets -S, 0, +S [b]."""
    nodes: Mapping[str, np.ndarray]
    """Spline nodes P1..Pn by surface (none for a coordinate blade) [b]."""
    throat_node: int | None
    """0-based suction node placed on the throat circle, if any."""
    throat_circle: np.ndarray
    """(CIRCLE_POINTS, 2) points of the throat circle about the neighbour's trailing edge [b]."""
    throat_line: np.ndarray | None
    """(2, 2): the circle centre and the suction point on the circle (the placed node, or the
    measured nearest point of a coordinate blade) [b]; None when no node is placed."""


@dataclass(frozen=True)
class CheckView:
    """One geometric check: its verdict and the points its figures name."""

    name: str
    passed: bool
    where: tuple[tuple[float, float], ...]


@dataclass(frozen=True, eq=False)
class SurfaceMach:
    """Isentropic surface Mach number against x; ``valid`` False where the estimate is out of range."""

    x: np.ndarray
    mach: np.ndarray
    valid: np.ndarray


@dataclass(frozen=True, eq=False)
class FlowView:
    """A surface-Mach solution as the page shows it."""

    solver: str
    surfaces: Mapping[str, SurfaceMach]
    exit_flow_angle_deg: float
    within_range: bool
    warnings: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class LiveView:
    """Everything the page shows of one design."""

    cascade: CascadeView
    curvature: Mapping[str, SurfaceCurvature]
    checks: tuple[CheckView, ...]
    flow: FlowView | None
    """The panel-method preview, or None when it failed (``flow_error`` says why)."""
    flow_error: str | None
    seconds: float
    """Wall time of the evaluation [s]."""


class PointsCache:
    """Surface points of the preview, reused per surface while the surface is unchanged.

    A surface is identified by its position and first three derivatives at FINGERPRINT_PER_PART
    parameters of each part: a quartic spline segment is fixed by five points, and the leading
    edge and a coordinate surface's parts by far fewer parameters than they are sampled at.
    """

    def __init__(self, size: int = 16):
        self._size = size
        self._points: OrderedDict[str, SurfacePoints] = OrderedDict()

    def points(self, case: Case, section: BladeSection) -> dict[str, SurfacePoints]:
        """The points of both surfaces at PREVIEW_LEVEL, as :func:`bladegen.app.run.pipeline.surface_points`
        makes them."""
        count = blade_points(PREVIEW_LEVEL, case.mesh.surface_points)
        return {s.name: self._surface_points(s, count) for s in section.surfaces()}

    def _surface_points(self, surface: BladeSurface, count: int) -> SurfacePoints:
        key = _fingerprint(surface, count)
        if key not in self._points:
            self._points[key] = cluster(surface, count)
            while len(self._points) > self._size:
                self._points.popitem(last=False)
        self._points.move_to_end(key)
        return self._points[key]


def _fingerprint(surface: BladeSurface, count: int) -> str:
    tau = surface.sample_parameters(FINGERPRINT_PER_PART)
    digest = hashlib.sha256(f"{surface.name} {surface.parts} {count}".encode())
    for values in surface.derivatives(tau, 3):
        digest.update(np.ascontiguousarray(values).tobytes())
    return digest.hexdigest()


def cascade_view(section: BladeSection) -> CascadeView:
    contour = outline(section)
    blades = tuple(contour + np.array([0.0, k * section.pitch]) for k in (-1, 0, 1))
    nodes = {s.name: s.spline_nodes for s in section.surfaces() if s.spline_nodes is not None}
    throat = section.throat
    angle = np.linspace(0.0, 2.0 * np.pi, CIRCLE_POINTS)
    circle = throat.centre + throat.radius * np.column_stack([np.cos(angle), np.sin(angle)])
    line = None if throat.point is None else np.array([throat.centre, throat.point])
    return CascadeView(blades, nodes, throat.node_index, circle, line)


def surface_curvature(surface: BladeSurface) -> SurfaceCurvature:
    tau = surface.sample_parameters(per_part(surface, CURVATURE_SAMPLES))
    g = surface.geometry(tau)
    nodes = surface.spline_nodes
    at_nodes = surface.geometry(np.arange(1.0, surface.parts + 1.0)) if nodes is not None else None
    empty = np.empty(0)
    return SurfaceCurvature(
        x=g["point"][:, 0], curvature=g["curvature"], dcurvature_dx=g["dcurvature_dx"], nose=tau < surface.nose_end,
        node_x=empty if nodes is None else nodes[:, 0],
        node_curvature=empty if at_nodes is None else at_nodes["curvature"],
        node_dcurvature_dx=empty if at_nodes is None else at_nodes["dcurvature_dx"])


def check_view(name: str, check: Check) -> CheckView:
    return CheckView(name, check.passed, tuple(check.points()))


def design_figures(section: BladeSection) -> tuple[tuple[str, str], ...]:
    """(label, value) pairs of the key numbers of the section's geometry report."""
    report = analyse(section)
    throat = report.throat
    design = "" if throat.design is None else f" (design {throat.design:.5f})"
    thickest = report.max_thickness
    return (
        ("throat o", f"{throat.value:.5f}{design}"),
        ("throat perpendicularity error", f"{throat.perpendicularity_error_deg:.1e} deg"),
        ("pitch S/b", f"{report.pitch:.5f}"),
        ("CL (Zweifel)", f"{report.lift_coefficient:.4f}"),
        ("blade area", f"{report.blade_area:.5f}"),
        ("max thickness", f"{thickest.value:.4f} at x = {thickest.at.x:.3f}"),
        ("trailing-edge wedge", f"{report.trailing_edge_wedge_deg:.2f} deg"),
    )


def panel_view(case: Case, section: BladeSection, points: dict[str, SurfacePoints]) -> FlowView:
    """The panel solution on ``points`` with the Karman-Tsien range flag of every point."""
    solution = solve(case, section, points, PREVIEW_SOLVER)
    flow = case.flow
    surfaces = {}
    for name, surface in solution.surfaces.items():
        _, valid = surface_mach(surface.extra["v_over_v2"], flow.exit_mach, flow.gamma)
        surfaces[name] = SurfaceMach(surface.x, surface.mach_is, valid)
    summary = solution.summary
    return FlowView(PREVIEW_SOLVER, surfaces, summary.exit_flow_angle_deg, summary.within_range, summary.warnings)


def design_view(case: Case, section: BladeSection, cache: PointsCache) -> LiveView:
    """The view of one design (raises nothing for a buildable section: a panel failure is reported)."""
    start = time.perf_counter()
    checks = geometric_checks(section)
    flow, flow_error = None, None
    try:
        flow = panel_view(case, section, cache.points(case, section))
    except ValueError as error:  # the panel method's input errors (e.g. a choked inlet)
        flow_error = str(error)
    return LiveView(
        cascade=cascade_view(section),
        curvature={s.name: surface_curvature(s) for s in section.surfaces()},
        checks=tuple(check_view(name, check) for name, check in checks.items()),
        flow=flow, flow_error=flow_error, seconds=time.perf_counter() - start)
