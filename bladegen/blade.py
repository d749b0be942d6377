"""A designed blade section: both quartic-spline surfaces, the leading edge and the throat.

Frame: axial chord b = 1, leading edge at the origin, pressure-side trailing edge
P4p = (1, tan(stagger)), pitch S from the lift coefficient (eq. 2),
    S = CL / (2 cos^2(alpha2) (tan(alpha1) - tan(alpha2))),
throat o = (o/S) S. The blade above is this one translated by (0, S).

A rounded trailing edge ([trailing_edge], bladegen.trailing_edge) ends each spline at its join
J on the arc, Pn = J, with the arc's curvature there as the spline's end curvature (G2), and adds
the half arc to each surface. The throat is then the shortest distance o from the trailing-edge
arc of the blade above: the suction throat node lies at Q + o n(Q), Q on that arc with outward
normal n(Q), and the spline is perpendicular to n(Q) there (bladegen.throat.place_throat_node_on_arc).
Inviscid flow has no Kutta point on an arc, so by default ([trailing_edge] closure = 2.5) the
section's surfaces, which the mesh and the solvers see, leave the arc out and end in the wedge of
bladegen.closure from the joins (where the flow separates from the rounding): the base region is
part of the blade, its thickness d = |J_s - J_p| enters the loss. The arc stays the design: the
CAD curves, the throat and the joins' continuity are the arc's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from . import spline_figures
from .errors import CaseError
from .geometry_report import DesignFigures
from .leading_edge import LeadingEdgeSide
from .polycurve import PiecewiseCurve
from .quartic import SplineError, fit_quartic
from .section import BladeSection, Throat
from .spec import SplineBladeSpec, SurfaceSpec
from .surface import Surface
from .throat import ThroatError, place_throat_node, place_throat_node_on_arc
from .roots import bracketed_root

from .closure import SEPARATION_FRACTION, Closure, closure_wedge
from .trailing_edge import RAMP_LENGTH, TrailingEdgeArc, TrailingEdgeEllipse, arcs, curvature_ramp


@dataclass(frozen=True)
class SplineBlade(BladeSection):
    """A blade designed from quartic-spline parameters (see bladegen.section for the interface)."""

    name: str
    suction: Surface
    pressure: Surface
    pitch: float  # S/b [-]
    throat: Throat
    inlet_angle: float  # alpha1 [deg]
    exit_angle: float  # alpha2 [deg]
    stagger: float  # lambda [deg]
    trailing_edge_ellipse: TrailingEdgeEllipse | None = None  # a rounded trailing edge; None: the wedge
    closure: Closure | None = None  # the wedge modelling a rounded trailing edge's base region for the flow
    designed: tuple[Surface, Surface] | None = None  # (suction, pressure) with their arcs, when closed
    kind: str = "spline"
    curvature_checked: ClassVar[bool] = True  # quartic splines: the curvature is smooth by construction
    flow_width_samples: ClassVar[int] = 2000  # per part; a designed surface has 4 parts

    def surface_details(self, surface: Surface) -> dict:
        """Nodes, end segments, knot continuity and leading edge (bladegen.spline_figures), the joins
        with a rounded trailing edge those of the designed arc."""
        return spline_figures.surface_details(self.designed_surface(surface.name))

    def designed_surface(self, name: str) -> Surface:
        """Surface ``name`` as designed: with its trailing-edge arc even where the flow sees a closure."""
        if self.designed is None:
            return self.suction if name == "suction" else self.pressure
        return self.designed[0] if name == "suction" else self.designed[1]

    def checked_surfaces(self) -> tuple[Surface, Surface]:
        """The designed surfaces, with their arcs (the flow's closure is not the design)."""
        return self.surfaces() if self.designed is None else self.designed

    def cad_curves(self):
        """The designed profile (bladegen.section.BladeSection.cad_curves), a rounded trailing edge's arcs
        included, never the flow's closure."""
        if self.designed is None:
            return super().cad_curves()
        return self.designed[0].cad_curves() + self.designed[1].cad_curves()

    @property
    def rounded_trailing_edge(self) -> bool:
        """True when the flow sees the arc of a rounded trailing edge (no closure): it has no Kutta point."""
        return self.trailing_edge_ellipse is not None and self.closure is None

    def report_details(self, surfaces: Mapping) -> DesignFigures:
        """The leading-edge radii (bladegen.spline_figures)."""
        return spline_figures.report_details(surfaces)


def throat_centre(spec: SplineBladeSpec) -> np.ndarray:
    """Centre of the throat circle: the pressure-side trailing edge of the blade above, P4p + (0, S)."""
    return np.asarray(spec.pressure.trailing_edge, dtype=float) + np.array([0.0, spec.cascade.resolved_pitch])


def spline_nodes(spec: SurfaceSpec) -> np.ndarray:
    """P1..Pn: the listed nodes followed by the surface's trailing-edge point."""
    return np.vstack([np.asarray(spec.nodes, dtype=float), np.asarray(spec.trailing_edge, dtype=float)])


def build_surface(name: str, nodes, coefficients, a_start, a_end, le_angle, le_side,
                  trailing_edge: TrailingEdgeArc | None = None) -> Surface:
    """A surface from its solved spline coefficients, its leading-edge inputs and its trailing-edge arc."""
    side = 1.0 if name == "suction" else -1.0
    leading_edge = LeadingEdgeSide.build(
        le_angle, le_side.construction_point, le_side.root_thickness, side, coefficients[0], name,
        le_side.three_halves_thickness, le_side.shoulder_thickness,
        1.0 if le_side.shoulder_width is None else le_side.shoulder_width, le_side.circle_width,
    )
    return Surface(name, nodes, PiecewiseCurve(coefficients), leading_edge, float(a_start), float(a_end),
                   trailing_edge=trailing_edge)


def trailing_edge_arcs(spec: SplineBladeSpec, source: str = "case.toml") -> dict[str, TrailingEdgeArc] | None:
    """Both surfaces' halves of a rounded trailing edge, or None for the wedge."""
    te = spec.trailing_edge
    if not te.rounded:
        return None
    ellipse = TrailingEdgeEllipse.build(spec.suction.trailing_edge, te.thickness, te.ratio, spec.suction.end_angle,
                                        spec.pressure.end_angle, source)
    return arcs(ellipse, spec.suction.end_angle, spec.pressure.end_angle)


RAMP_PASSES = 6
"""Fixed-point passes for the curvature at B of a CurvatureRamp (the spline's own end curvature there)."""


def ramped_spline(spec: SurfaceSpec, nodes: np.ndarray, arc: TrailingEdgeArc):
    """(nodes P1..Pn-1, B, J; coefficients; A1; An) of a surface that bends away from its arc before the join
    J = nodes[-1] (bladegen.trailing_edge.CurvatureRamp): the quartic spline through the nodes ends at B
    with the ramp's angle and curvature there, then the ramp runs to J. The ramp's y''(B) is the
    spline's own end curvature (a fixed point of RAMP_PASSES passes from the spline ending at J), so its
    end scale An is its arc length to a few digits. Raises SplineError when no spline exists."""
    length = RAMP_LENGTH / abs(arc.join_curvature)
    head = nodes.copy()
    fit = fit_quartic(nodes, spec.start_angle, spec.start_curvature, spec.end_angle)
    slope = 0.0  # y'(-L) of the last pass's ramp
    for _ in range(RAMP_PASSES):
        end = PiecewiseCurve(fit.coefficients[-1:]).geometry(np.array([1.0]))["curvature"][0]
        ramp = curvature_ramp(arc, spec.end_angle, end * (1.0 + slope**2) ** 1.5, length)
        slope = math.tan(math.radians(ramp.start_angle - spec.end_angle))
        head[-1] = ramp.start
        fit = fit_quartic(head, spec.start_angle, spec.start_curvature, ramp.start_angle)
    if not head[-1, 0] > head[-2, 0]:
        raise SplineError(f"the curvature ramp to the trailing-edge arc starts at x = {head[-1, 0]:.6g}, not "
                          f"downstream of the last node x = {head[-2, 0]:.6g}")
    fit = fit_quartic(head, spec.start_angle, spec.start_curvature, ramp.start_angle,
                      end_curvature=ramp.start_curvature)
    padded = np.concatenate([fit.coefficients, np.zeros(fit.coefficients.shape[:-2] + (1, 2))], axis=-2)
    return (np.vstack([head, nodes[-1:]]), np.concatenate([padded, ramp.coefficients[None]]),
            fit.a_start, fit.a_end)


def spline_to_arc(spec: SurfaceSpec, nodes: np.ndarray, arc: TrailingEdgeArc):
    """(nodes, coefficients, A1, An) of a surface ending G2 on ``arc`` at J = nodes[-1]: the matched end
    scale, or where none exists (the surface bends away from the arc there) a curvature ramp
    (ramped_spline). ``spec`` needs start_angle, start_curvature and end_angle. SplineError when neither
    exists."""
    try:
        fit = fit_quartic(nodes, spec.start_angle, spec.start_curvature, spec.end_angle,
                          end_curvature=arc.join_curvature)
    except SplineError:
        return ramped_spline(spec, nodes, arc)
    return nodes, fit.coefficients, fit.a_start, fit.a_end


def _fit(name: str, spec: SurfaceSpec, nodes: np.ndarray, source: str, arc: TrailingEdgeArc | None = None):
    """(nodes, coefficients, A1, An) of surface ``name``'s spline, ending G2 on ``arc`` when given
    (spline_to_arc); a CaseError naming its keys when none exists."""
    try:
        if arc is not None:
            return spline_to_arc(spec, nodes, arc)
        fit = fit_quartic(nodes, spec.start_angle, spec.start_curvature, spec.end_angle)
        return nodes, fit.coefficients, fit.a_start, fit.a_end
    except SplineError as error:
        if arc is not None:
            raise CaseError(f"{source}: [{name}] with [trailing_edge] {arc.ellipse.semi_minor * 2:g} b: the spline "
                            f"cannot end with the arc's curvature {arc.join_curvature:.4g} 1/b at the join "
                            f"({arc.join[0]:.6g}, {arc.join[1]:.6g}), and no curvature ramp to it exists ({error}); "
                            f"change the last nodes or end_angle of [{name}] or the trailing-edge thickness") from None
        raise CaseError(f"{source}: [{name}] start_angle = {spec.start_angle:g}, start_curvature = "
                        f"{spec.start_curvature:g}, end_angle = {spec.end_angle:g} with these nodes: {error}; "
                        f"change start_curvature (C(P1)), the end angles or the nodes") from None


def _check_placed_node(nodes: np.ndarray, k: int) -> None:
    """A solved throat node obeys the rules of the given nodes: x strictly increasing along the surface."""
    x = nodes[:, 0]
    if not x[k - 1] < x[k] < x[k + 1]:
        raise ThroatError(f"the throat node P{k + 1} lands at ({x[k]:.6g}, {nodes[k, 1]:.6g}) on the throat circle, "
                          f"outside x = {x[k - 1]:.6g} .. {x[k + 1]:.6g} between its neighbours P{k} and P{k + 2} "
                          f"(node x must increase from P1 to the trailing edge); change the throat, the stagger or "
                          f"the suction nodes")


def build_spline_blade(spec: SplineBladeSpec, name: str, source: str = "case.toml") -> SplineBlade:
    """Construct the designed blade of ``spec`` (raises CaseError, ThroatError or LeadingEdgeError)."""
    cascade = spec.cascade
    centre = throat_centre(spec)
    radius = cascade.resolved_throat
    le = spec.leading_edge
    te_arcs = trailing_edge_arcs(spec, source) or {}
    s_arc, p_arc = te_arcs.get("suction"), te_arcs.get("pressure")

    s_spec = spec.suction
    s_nodes = spline_nodes(s_spec)
    if s_arc is not None:
        s_nodes[-1] = s_arc.join
        _check_join(s_nodes, "suction", source)
    k = s_spec.throat_index
    if k is not None and s_arc is not None:
        shift = np.array([0.0, cascade.resolved_pitch])
        with np.errstate(all="ignore"):
            placed, foot = place_throat_node_on_arc(
                s_nodes, k, s_arc.ellipse, shift, radius, s_spec.start_angle, s_spec.start_curvature,
                s_spec.end_angle, s_arc.join_curvature)
        _check_placed_node(placed.nodes, k)
        throat = Throat(foot, radius, k, placed.nodes[k].copy(), s_nodes[k].copy())
        s_nodes, s_coeff, s_a = placed.nodes, placed.coefficients, (placed.a_start, placed.a_end)
    elif k is not None:
        with np.errstate(all="ignore"):
            placed = place_throat_node(
                s_nodes, k, centre, radius, s_spec.start_angle, s_spec.start_curvature, s_spec.end_angle
            )
        _check_placed_node(placed.nodes, k)
        throat = Throat(centre, radius, k, placed.nodes[k].copy(), s_nodes[k].copy())
        s_nodes, s_coeff, s_a = placed.nodes, placed.coefficients, (placed.a_start, placed.a_end)
    else:
        s_nodes, s_coeff, *s_a = _fit("suction", s_spec, s_nodes, source, s_arc)
        throat = Throat(centre, radius)
    suction = build_surface("suction", s_nodes, s_coeff, *s_a, le.construction_angle, le.suction, s_arc)

    p_spec = spec.pressure
    p_nodes = spline_nodes(p_spec)
    if p_arc is not None:
        p_nodes[-1] = p_arc.join
        _check_join(p_nodes, "pressure", source)
    p_nodes, p_coeff, p_a_start, p_a_end = _fit("pressure", p_spec, p_nodes, source, p_arc)
    pressure = build_surface(
        "pressure", p_nodes, p_coeff, p_a_start, p_a_end, le.construction_angle, le.pressure, p_arc
    )
    if s_arc is None or spec.trailing_edge.closure is None:
        return SplineBlade(name, suction, pressure, cascade.resolved_pitch, throat, cascade.inlet_angle,
                           cascade.exit_angle, cascade.stagger, None if s_arc is None else s_arc.ellipse)
    closure, closed = close_designed(suction, pressure, spec.trailing_edge.closure)
    return SplineBlade(name, *closed, cascade.resolved_pitch, throat, cascade.inlet_angle, cascade.exit_angle,
                       cascade.stagger, s_arc.ellipse, closure, (suction, pressure))


def separation_parameter(surface: Surface) -> float:
    """u in the last spline segment where the flow leaves the rounding, as bladegen.closure defines it
    for coordinate blades: the last point before the join where |C| = SEPARATION_FRACTION |C_j| (the
    spline's curvature climbs to the arc's C_j just before the join, G2)."""
    level = SEPARATION_FRACTION * abs(surface.trailing_edge.join_curvature)
    m = surface.spline.segments
    u = np.linspace(0.0, 1.0, 2001)
    excess = np.abs(surface.geometry(m + u)["curvature"]) - level
    below = np.nonzero(excess < 0.0)[0]
    if below.size == 0:
        raise CaseError(f"[trailing_edge]: the {surface.name} surface's last spline segment is curved more than "
                        f"{SEPARATION_FRACTION:.0%} of the trailing-edge arc's curvature everywhere; move its last "
                        f"node or make the trailing edge thinner")
    i = below[-1]
    return float(bracketed_root(lambda x: abs(surface.geometry(np.array([m + x]))["curvature"][0]) - level, u[i], u[i + 1],
                        xtol=1e-15))


def _cut(surface: Surface, side) -> Surface:
    """``surface`` ending at u_sep of its last segment (that segment re-expressed exactly on [0, 1]:
    a_k -> a_k u_sep^k) and then the closure ``side``."""
    u_sep = separation_parameter(surface)
    a = surface.spline.a.copy()
    a[-1] *= (u_sep ** np.arange(a.shape[1]))[:, None]
    nodes = surface.nodes.copy()
    nodes[-1] = a[-1].sum(axis=0)
    return replace(surface, nodes=nodes, spline=PiecewiseCurve(a), trailing_edge=side)


def close_designed(suction: Surface, pressure: Surface, length_ratio: float) -> tuple[Closure, tuple[Surface, Surface]]:
    """The closure of a rounded trailing edge (bladegen.closure: from the separation points, where
    |C| has climbed to SEPARATION_FRACTION of the arc's join curvature, to the tip on the bisector
    of the tangents there, lambda d downstream of their midpoint) and both surfaces with it in place
    of the rest. Designed blades turn clockwise: the suction surface is the upper one."""
    cut = [_cut(s, None) for s in (suction, pressure)]
    ends = [s.derivatives(np.array([float(s.parts)]), 1) for s in cut]
    (j_s, d_s), (j_p, d_p) = [(e[0][0], e[1][0] / np.linalg.norm(e[1][0])) for e in ends]
    wedge = closure_wedge(j_s, d_s, j_p, d_p, length_ratio)
    closed = tuple(replace(s, trailing_edge=side) for s, side in zip(cut, (wedge.upper, wedge.lower)))
    u = np.linspace(0.0, 1.0, 61)
    rounding = np.vstack([pressure.trailing_edge.derivatives(u, 0)[0], suction.trailing_edge.derivatives(u, 0)[0][::-1]])
    tau = [s.sample_parameters(40) for s in closed]
    points = np.vstack([closed[0].point(tau[0])[::-1], closed[1].point(tau[1])[1:]])
    ellipse = suction.trailing_edge.ellipse
    tip_curvature = ellipse.semi_major / ellipse.semi_minor**2
    return wedge.closure(points, tip_curvature, ellipse.tip, rounding, "rounded"), closed


def _check_join(nodes: np.ndarray, name: str, source: str) -> None:
    """The spline's end on a rounded trailing edge, the join Pn, must lie downstream of its last listed node."""
    if not nodes[-1, 0] > nodes[-2, 0]:
        raise CaseError(f"{source}: [trailing_edge]: the {name} surface joins the trailing-edge arc at x = "
                        f"{nodes[-1, 0]:.6g}, not downstream of its last node x = {nodes[-2, 0]:.6g}; make the "
                        f"trailing edge thinner or move the node upstream")
