"""Analysis of a blade section: the paper's checks and the derived numbers, as one typed report.

Every check gives its verdict with the location and value behind it, so a designer sees where
a surface fails. Designed and coordinate blades go through the same functions and read only the
section interface (bladegen.section): which checks apply (``curvature_checked``: a designed
surface is checked from P1, where its splines start, against all of the paper's rules; a
coordinate blade, whose curvature is only as smooth as its points, against the two that need no
smoothness) and the figures only one kind has (``surface_details``, ``report_details``) are the
section's to say. Geometric tests run on coordinates relative to the leading edge, so a verdict
does not depend on where the blade sits.
"""

from __future__ import annotations

import numpy as np
from .roots import bracketed_root

from .area import blade_area
from .checks import nearest_distance, polylines_cross, sign_change_indices
from .coordinates import signed_area
from .geometry_report import (
    Check,
    Extreme,
    GeometryReport,
    Location,
    SurfaceReport,
    ThroatReport,
)
from .section import BladeSection
from .surface import BladeSurface

SAMPLES_PER_SURFACE = 1600
"""Parameter samples per surface for the curvature figures (at least MIN_SAMPLES_PER_PART per part)."""
MIN_SAMPLES_PER_PART = 8
CROSSING_SAMPLES = 1600
"""Polyline points per surface for the crossing test (all pairs of segments: O(N M))."""
ROUND_OFF_ZERO = 1e-9
"""A sign-changing quantity whose |value| at the sampled range's first or last point is below this
fraction of its largest |value| over the range counts as zero there (no sign, so no change into it): the
slope of curvature at a surface's G2 join to its trailing-edge arc through a curvature ramp is zero by
construction (bladegen.trailing_edge.CurvatureRamp; 3.9e-10 1/b^2 against at most 3.9e5 on the real B2
file's fitted pressure surface, 1e-15 relative), its sign there round-off, and the range ends at the join.
The fit's whole-surface count (bladegen.fit.model.slope_sign_changes) gives any such value no sign: on a
trailing-edge arc dC/ds is zero throughout."""


def per_part(surface: BladeSurface, total: int, least: int = MIN_SAMPLES_PER_PART) -> int:
    return max(least, total // surface.parts)


def located(surface: BladeSurface, tau: float) -> Location:
    x, y = surface.point(np.array([tau]))[0]
    return Location(float(x), float(y), float(surface.arc_length(np.array([tau]))[0]))


def sign_changes(surface: BladeSurface, quantity: str, tau: np.ndarray) -> tuple[Location, ...]:
    """Locations where `quantity` changes sign along tau, refined by Brent's method; an end value within
    round-off of zero (ROUND_OFF_ZERO) counts as zero."""
    values = np.array(surface.geometry(tau)[quantity], dtype=float)
    ends = [0, -1]
    if values.size:
        values[ends] = np.where(np.abs(values[ends]) < ROUND_OFF_ZERO * np.max(np.abs(values)), 0.0, values[ends])
    found = []
    for i in np.nonzero(sign_change_indices(values))[0]:
        root = bracketed_root(lambda t: surface.geometry(np.array([t]))[quantity][0], tau[i], tau[i + 1], xtol=1e-13)
        found.append(located(surface, root))
    return tuple(found)


def extreme(surface: BladeSurface, tau: np.ndarray, values: np.ndarray, largest: bool) -> Extreme:
    i = int(np.argmax(values) if largest else np.argmin(values))
    return Extreme(float(values[i]), located(surface, tau[i]))


def surface_report(surface: BladeSurface, details: dict) -> SurfaceReport:
    """Curvature figures over the checked range [checked_from, checked_to] of ``surface``."""
    tau = surface.sample_parameters(per_part(surface, SAMPLES_PER_SURFACE))
    tau = tau[(tau >= surface.checked_from) & (tau <= surface.checked_to)]
    curvature = surface.geometry(tau)["curvature"]
    return SurfaceReport(
        length=surface.length, trailing_edge_angle_deg=surface.end_angle_deg(),
        curvature_sign_changes=sign_changes(surface, "curvature", tau),
        slope_of_curvature_sign_changes=sign_changes(surface, "dcurvature_ds", tau),
        max_curvature=extreme(surface, tau, curvature, largest=True),
        min_curvature=extreme(surface, tau, curvature, largest=False), details=details)


def flow_width(section: BladeSection, samples: int) -> dict:
    """Shortest distance from the facing neighbour's pressure surface to this suction surface.

    Taken at each of ``samples`` points of that pressure surface from its leading edge to its
    trailing edge (against ``samples`` suction points per part); a turbine passage narrows
    monotonically down to the throat at the trailing edge.
    """
    origin = section.leading_edge
    suction = section.suction.point(np.linspace(0.0, section.suction.parts, samples * section.suction.parts))
    tau = np.linspace(0.0, section.pressure.checked_to, samples)  # to the trailing edge, or a rounding's start
    facing = section.pressure.point(tau) + np.array([0.0, section.neighbour_shift])
    width = nearest_distance(facing - origin, suction - origin)
    increasing = np.nonzero(np.diff(width) > 1e-9)[0]
    first = None
    if increasing.size:
        first = {**located(section.pressure, tau[increasing[0]]).to_json(), "width": float(width[increasing[0]])}
    return {
        "monotonic_decreasing": bool(increasing.size == 0),
        "first_increase": first,
        "increasing_fraction": float(increasing.size / (width.size - 1)),
        "inlet_width": float(width[0]),
        "exit_width": float(width[-1]),
    }


def throat_report(section: BladeSection) -> ThroatReport:
    """The throat as built: the shortest distance from the circle centre to the suction surface."""
    throat = section.throat
    t_min = section.suction.nearest_parameter(throat.centre)
    g = section.suction.geometry(np.array([t_min]))
    radial = g["point"][0] - throat.centre
    nearest = float(np.linalg.norm(radial))
    node = throat.node_index
    return ThroatReport(
        value=nearest, design=None if throat.measured else throat.radius,
        nearest_point=located(section.suction, t_min), centre=tuple(map(float, throat.centre)),
        perpendicularity_error_deg=float(np.degrees(np.arcsin(min(1.0, abs(np.dot(g["tangent"][0], radial)) / nearest)))),
        node=None if node is None else node + 1,
        node_point=None if node is None else tuple(map(float, throat.point)),
        node_guess=None if throat.guess is None else tuple(map(float, throat.guess)),
        node_moved_by=throat.moved_by)


def max_thickness(section: BladeSection, samples: int = 4000) -> Extreme:
    """Largest distance from a suction-surface point to the pressure surface (inscribed diameter)."""
    tau = np.linspace(0.0, section.suction.parts, samples)
    pressure = section.pressure.point(np.linspace(0.0, section.pressure.parts, samples))
    distance = nearest_distance(section.suction.point(tau), pressure)
    i = int(np.argmax(distance))
    return Extreme(float(distance[i]), located(section.suction, tau[i]))


def _dense_surfaces(section: BladeSection) -> list[np.ndarray]:
    """Both surfaces (suction, pressure) as dense polylines, relative to the leading edge."""
    origin = section.leading_edge
    return [s.point(s.sample_parameters(per_part(s, CROSSING_SAMPLES, least=2))) - origin for s in section.surfaces()]


def crossings(section: BladeSection) -> np.ndarray:
    """Midpoints of suction-polyline segments that properly cross the pressure polyline."""
    return polylines_cross(*_dense_surfaces(section)) + section.leading_edge


def enclosed_area(section: BladeSection) -> float:
    """Area between the surfaces (unsigned) [blade units^2], from the dense polylines."""
    suction, pressure = _dense_surfaces(section)
    return abs(float(signed_area(np.vstack([pressure[::-1], suction[1:]]))))


def neighbour_crossings(section: BladeSection) -> np.ndarray:
    """Midpoints of the blade's outline segments that cross the outline of the blade one pitch
    above: the blades overlap (a pitch too small, or in another unit than the coordinates)."""
    suction, pressure = _dense_surfaces(section)
    outline = np.vstack([pressure[::-1], suction[1:]])
    return polylines_cross(outline, outline + np.array([0.0, section.pitch])) + section.leading_edge


# --------------------------------------------------------------------------- checks


def _curvature_checks(section, surfaces, found) -> dict[str, Check]:
    suction, pressure = surfaces["suction"], surfaces["pressure"]
    return {
        "suction_convex": Check(suction.max_curvature.value < 0, {"max_curvature": suction.max_curvature}),
        "pressure_at_most_one_inflection": Check(len(pressure.curvature_sign_changes) <= 1,
                                                 {"inflections": pressure.curvature_sign_changes}),
        "suction_slope_of_curvature_at_most_one_sign_change": Check(
            len(suction.slope_of_curvature_sign_changes) <= 1,
            {"sign_changes": suction.slope_of_curvature_sign_changes}),
        "pressure_slope_of_curvature_at_most_one_sign_change": Check(
            len(pressure.slope_of_curvature_sign_changes) <= 1,
            {"sign_changes": pressure.slope_of_curvature_sign_changes}),
    }


def _geometric_checks(section, surfaces, found) -> dict[str, Check]:
    width = flow_width(section, section.flow_width_samples)
    crossed = crossings(section)
    return {
        "flow_width_monotonic_decreasing": Check(width["monotonic_decreasing"], width),
        "surfaces_do_not_cross": Check(bool(crossed.shape[0] == 0), {"crossings": crossed.tolist()}),
    }


def _thickness_check(section, surfaces, found) -> dict[str, Check]:
    """Positive leading-edge thickness on both sides, and no crossing (the checks ``found`` so far)."""
    minima = {name: s.details["leading_edge"]["min_thickness"] for name, s in surfaces.items()}
    positive = all(m.value > 0 for m in minima.values()) and found["surfaces_do_not_cross"].passed
    return {"positive_thickness": Check(bool(positive), {f"{name}_leading_edge_min": m for name, m in minima.items()})}


CURVATURE_CHECKS = (_curvature_checks, _geometric_checks, _thickness_check)
"""The checks of a section whose curvature is smooth by construction (``curvature_checked``)."""
POINT_CHECKS = (_geometric_checks,)
"""The checks that need no smooth curvature (a section only as smooth as its points)."""


def _surface_reports(section: BladeSection) -> dict[str, SurfaceReport]:
    return {s.name: surface_report(s, section.surface_details(s)) for s in section.checked_surfaces()}


def _checks(section: BladeSection, surfaces: dict[str, SurfaceReport]) -> dict[str, Check]:
    checks = {}
    for group in CURVATURE_CHECKS if section.curvature_checked else POINT_CHECKS:
        checks.update(group(section, surfaces, checks))
    return checks


def geometric_checks(section: BladeSection) -> dict[str, Check]:
    """The checks of ``analyse(section).checks`` alone, without the derived numbers (the throat,
    area and thickness figures): some 60 % of the time of ``analyse`` for a designed blade."""
    return _checks(section, _surface_reports(section))


def analyse(section: BladeSection) -> GeometryReport:
    """All checks and derived numbers of a blade section."""
    surfaces = _surface_reports(section)
    details = section.report_details(surfaces)
    checks = _checks(section, surfaces)
    suction, pressure = section.checked_surfaces()
    wedge = pressure.end_angle_deg() - suction.end_angle_deg()
    return GeometryReport(
        name=section.name, kind=section.kind, turning=section.turning, checks=checks, pitch=section.pitch,
        inlet_angle=section.inlet_angle, exit_angle=section.exit_angle,
        deflection_deg=section.inlet_angle - section.exit_angle, lift_coefficient=section.lift_coefficient,
        stagger=section.stagger, throat=throat_report(section),
        blade_area=blade_area(*section.upper_and_lower()), max_thickness=max_thickness(section),
        trailing_edge_wedge_deg=wedge, surfaces=surfaces, details=details)
