"""A designed blade section: both quartic-spline surfaces, the leading edge and the throat.

Frame: axial chord b = 1, leading edge at the origin, pressure-side trailing edge
P4p = (1, tan(stagger)), pitch S from the lift coefficient (eq. 2),
    S = CL / (2 cos^2(alpha2) (tan(alpha1) - tan(alpha2))),
throat o = (o/S) S. The blade above is this one translated by (0, S).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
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
from .throat import ThroatError, place_throat_node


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
    closure: None = None  # a designed trailing edge is a wedge: nothing to close
    kind: str = "spline"
    curvature_checked: ClassVar[bool] = True  # quartic splines: the curvature is smooth by construction
    flow_width_samples: ClassVar[int] = 2000  # per part; a designed surface has 4 parts

    def surface_details(self, surface: Surface) -> dict:
        """Nodes, end segments, knot continuity and leading edge (bladegen.spline_figures)."""
        return spline_figures.surface_details(surface)

    def report_details(self, surfaces: Mapping) -> DesignFigures:
        """The leading-edge radii (bladegen.spline_figures)."""
        return spline_figures.report_details(surfaces)


def throat_centre(spec: SplineBladeSpec) -> np.ndarray:
    """Centre of the throat circle: the pressure-side trailing edge of the blade above, P4p + (0, S)."""
    return np.asarray(spec.pressure.trailing_edge, dtype=float) + np.array([0.0, spec.cascade.resolved_pitch])


def spline_nodes(spec: SurfaceSpec) -> np.ndarray:
    """P1..Pn: the listed nodes followed by the surface's trailing-edge point."""
    return np.vstack([np.asarray(spec.nodes, dtype=float), np.asarray(spec.trailing_edge, dtype=float)])


def build_surface(name: str, nodes, coefficients, a_start, a_end, le_angle, le_side) -> Surface:
    """A surface from its solved spline coefficients and its leading-edge inputs."""
    side = 1.0 if name == "suction" else -1.0
    leading_edge = LeadingEdgeSide.build(
        le_angle, le_side.construction_point, le_side.root_thickness, side, coefficients[0], name,
        le_side.three_halves_thickness,
    )
    return Surface(name, nodes, PiecewiseCurve(coefficients), leading_edge, float(a_start), float(a_end))


def _fit(name: str, spec: SurfaceSpec, nodes: np.ndarray, source: str):
    """The quartic spline of surface ``name``; a CaseError naming its keys when none exists."""
    try:
        return fit_quartic(nodes, spec.start_angle, spec.start_curvature, spec.end_angle)
    except SplineError as error:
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

    s_spec = spec.suction
    s_nodes = spline_nodes(s_spec)
    k = s_spec.throat_index
    if k is not None:
        with np.errstate(all="ignore"):
            placed = place_throat_node(
                s_nodes, k, centre, radius, s_spec.start_angle, s_spec.start_curvature, s_spec.end_angle
            )
        _check_placed_node(placed.nodes, k)
        throat = Throat(centre, radius, k, placed.nodes[k].copy(), s_nodes[k].copy())
        s_nodes, s_coeff, s_a = placed.nodes, placed.coefficients, (placed.a_start, placed.a_end)
    else:
        fit = _fit("suction", s_spec, s_nodes, source)
        throat = Throat(centre, radius)
        s_coeff, s_a = fit.coefficients, (fit.a_start, fit.a_end)
    suction = build_surface("suction", s_nodes, s_coeff, *s_a, le.construction_angle, le.suction)

    p_spec = spec.pressure
    p_nodes = spline_nodes(p_spec)
    p_fit = _fit("pressure", p_spec, p_nodes, source)
    pressure = build_surface(
        "pressure", p_nodes, p_fit.coefficients, p_fit.a_start, p_fit.a_end, le.construction_angle, le.pressure
    )
    return SplineBlade(name, suction, pressure, cascade.resolved_pitch, throat, cascade.inlet_angle,
                       cascade.exit_angle, cascade.stagger)
