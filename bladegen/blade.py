"""A blade section of the cascade: both surfaces, leading edge, throat, from a validated case.

Frame: axial chord b = 1, leading edge at the origin, pressure-side trailing edge
P4p = (1, tan(stagger)), pitch S from the lift coefficient (eq. 2),
    S = CL / (2 cos^2(alpha2) (tan(alpha1) - tan(alpha2))),
throat o = (o/S) S. The blade above is this one translated by (0, S).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .case import Case, SurfaceSpec
from .leading_edge import LeadingEdgeSide
from .polycurve import PiecewiseCurve
from .quartic import fit_quartic
from .surface import Surface
from .throat import place_throat_node


@dataclass(frozen=True)
class Throat:
    centre: np.ndarray  # pressure-side trailing edge of the blade above, P4p + (0, S) [b]
    radius: float  # throat diameter o [b]
    node_index: int | None  # 0-based suction node placed on the circle, None if not placed
    point: np.ndarray | None  # the placed node [b]
    guess: np.ndarray | None  # the node as given in the case (the starting guess) [b]

    @property
    def moved_by(self) -> float | None:
        """Distance of the solved throat node from the case's starting guess [b]."""
        if self.point is None:
            return None
        return float(np.linalg.norm(self.point - self.guess))


@dataclass(frozen=True)
class Blade:
    name: str
    suction: Surface
    pressure: Surface
    pitch: float  # S/b [-]
    throat: Throat
    inlet_angle: float  # alpha1 [deg]
    exit_angle: float  # alpha2 [deg]
    stagger: float  # lambda [deg]
    lift_coefficient: float  # CL from eq. 2 with this pitch [-]

    def surfaces(self) -> tuple[Surface, Surface]:
        return self.suction, self.pressure


def throat_centre(case: Case) -> np.ndarray:
    """Centre of the throat circle: the pressure-side trailing edge of the blade above, P4p + (0, S)."""
    return np.asarray(case.pressure.trailing_edge, dtype=float) + np.array([0.0, case.cascade.resolved_pitch])


def spline_nodes(spec: SurfaceSpec) -> np.ndarray:
    """P1..Pn: the listed nodes followed by the surface's trailing-edge point."""
    return np.vstack([np.asarray(spec.nodes, dtype=float), np.asarray(spec.trailing_edge, dtype=float)])


def build_surface(name: str, nodes, coefficients, a_start, a_end, le_angle, le_side) -> Surface:
    """A surface from its solved spline coefficients and its leading-edge inputs."""
    side = 1.0 if name == "suction" else -1.0
    leading_edge = LeadingEdgeSide.build(
        le_angle, le_side.construction_point, le_side.root_thickness, side, coefficients[0], name
    )
    return Surface(name, nodes, PiecewiseCurve(coefficients), leading_edge, float(a_start), float(a_end))


def build_blade(case: Case) -> Blade:
    """Construct the blade of a parametric case (raises ThroatError / LeadingEdgeError)."""
    cascade = case.cascade
    pitch = cascade.resolved_pitch
    centre = throat_centre(case)
    radius = cascade.resolved_throat
    le = case.leading_edge

    s_spec = case.suction
    s_nodes = spline_nodes(s_spec)
    if s_spec.throat_node:
        k = s_spec.throat_node - 1
        placed = place_throat_node(
            s_nodes, k, centre, radius, s_spec.start_angle, s_spec.start_curvature, s_spec.end_angle
        )
        throat = Throat(centre, radius, k, placed.nodes[k].copy(), s_nodes[k].copy())
        s_nodes, s_coeff, s_a = placed.nodes, placed.coefficients, (placed.a_start, placed.a_end)
    else:
        fit = fit_quartic(s_nodes, s_spec.start_angle, s_spec.start_curvature, s_spec.end_angle)
        throat = Throat(centre, radius, None, None, None)
        s_coeff, s_a = fit.coefficients, (fit.a_start, fit.a_end)
    suction = build_surface("suction", s_nodes, s_coeff, *s_a, le.construction_angle, le.suction)

    p_spec = case.pressure
    p_nodes = spline_nodes(p_spec)
    p_fit = fit_quartic(p_nodes, p_spec.start_angle, p_spec.start_curvature, p_spec.end_angle)
    pressure = build_surface(
        "pressure", p_nodes, p_fit.coefficients, p_fit.a_start, p_fit.a_end, le.construction_angle, le.pressure
    )
    a1, a2 = np.radians(cascade.inlet_angle), np.radians(cascade.exit_angle)
    lift = 2.0 * pitch * np.cos(a2) ** 2 * (np.tan(a1) - np.tan(a2))
    return Blade(
        case.name, suction, pressure, pitch, throat, cascade.inlet_angle, cascade.exit_angle, cascade.stagger, float(lift)
    )
