"""Analysis of a built blade: the paper's checks and the derived numbers, as plain data.

Every check gives its verdict with the location and value behind it, so a designer sees where
a surface fails. Curvature checks of the paper run from P1 to the trailing edge (the spline
part); the leading edge is reported separately.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .area import blade_area
from .blade import Blade
from .checks import nearest_distance, polylines_cross, sign_change_indices
from .polycurve import curvature_terms
from .surface import Surface

SAMPLES_PER_PART = 400


def _located(surface: Surface, tau: float) -> dict:
    g = surface.geometry(np.array([tau]))
    x, y = g["point"][0]
    return {"x": float(x), "y": float(y), "s": float(surface.arc_length(np.array([tau]))[0])}


def _sign_changes(surface: Surface, quantity: str, tau: np.ndarray) -> list[dict]:
    """Locations where `quantity` changes sign along tau, refined by Brent's method."""
    values = surface.geometry(tau)[quantity]
    found = []
    for i in np.nonzero(sign_change_indices(values))[0]:
        root = brentq(lambda t: surface.geometry(np.array([t]))[quantity][0], tau[i], tau[i + 1], xtol=1e-13)
        found.append(_located(surface, root))
    return found


def _extreme(surface: Surface, tau: np.ndarray, values: np.ndarray, largest: bool) -> dict:
    i = int(np.argmax(values) if largest else np.argmin(values))
    return {"value": float(values[i]), **_located(surface, tau[i])}


def knot_continuity(surface: Surface) -> dict:
    """Jumps at the interior spline knots (parameter derivatives) and at P1 (geometric)."""
    jumps = surface.spline.knot_jumps()
    scale = {k: np.maximum(1.0, np.abs(surface.spline.derivative(np.arange(1, surface.spline.segments), o)).max())
             for o, k in enumerate(("position", "d1", "d2", "d3"))}
    interior = []
    for i in range(surface.spline.segments - 1):
        row = {"node": i + 2}
        for key in ("position", "d1", "d2", "d3"):
            row[key] = float(np.max(np.abs(jumps[key][i])) / scale[key])
        row["curvature"] = float(abs(jumps["curvature"][i]))
        row["dcurvature_ds"] = float(abs(jumps["dcurvature_ds"][i]))
        interior.append(row)
    le = surface.leading_edge.derivatives(np.array(1.0), 3)
    sp = [surface.spline.derivative(np.array(0.0), k) for k in range(4)]
    c_le, dc_le, v_le = curvature_terms(le[1], le[2], le[3])
    c_sp, dc_sp, v_sp = curvature_terms(sp[1], sp[2], sp[3])
    angle = lambda d: np.degrees(np.arctan2(d[1], d[0]))
    at_p1 = {
        "position": float(np.linalg.norm(le[0] - sp[0])),
        "tangent_angle_deg": float(abs(angle(le[1]) - angle(sp[1]))),
        "curvature": float(abs(c_le - c_sp)),
        "dcurvature_ds": float(abs(dc_le / v_le - dc_sp / v_sp)),
        "curvature_value": float(c_sp),
        "dcurvature_ds_value": float(dc_sp / v_sp),
    }
    return {"interior_knots": interior, "p1": at_p1}


def surface_report(surface: Surface) -> dict:
    tau = surface.sample_parameters(SAMPLES_PER_PART)
    spline_tau = tau[tau >= 1.0]
    g = surface.geometry(spline_tau)
    curvature = g["curvature"]
    le_tau = tau[tau <= 1.0][1:]
    w = surface.leading_edge.w1 * le_tau**2
    thickness = surface.leading_edge.thickness(w)
    report = {
        "length": surface.length,
        "nodes": surface.nodes.tolist(),
        "end_segment_arc_lengths": [surface.a_start, surface.a_end],
        "curvature_sign_changes": _sign_changes(surface, "curvature", spline_tau),
        "slope_of_curvature_sign_changes": _sign_changes(surface, "dcurvature_ds", spline_tau),
        "max_curvature": _extreme(surface, spline_tau, curvature, largest=True),
        "min_curvature": _extreme(surface, spline_tau, curvature, largest=False),
        "continuity": knot_continuity(surface),
        "leading_edge": {
            "nose_radius": surface.leading_edge.nose_radius,
            "foot_parameter_w1": surface.leading_edge.w1,
            "thickness_coefficients": surface.leading_edge.c.tolist(),
            "min_thickness": _extreme(surface, le_tau, thickness, largest=False),
        },
    }
    return report


def flow_width(blade: Blade, samples: int = 2000) -> dict:
    """Shortest distance from the upper blade's pressure surface to this blade's suction surface.

    Taken at each point of the upper pressure surface from its leading edge to its trailing edge;
    a turbine passage should narrow monotonically down to the throat at the trailing edge.
    """
    suction = blade.suction.point(np.linspace(0.0, blade.suction.parts, samples * blade.suction.parts))
    tau = np.linspace(0.0, blade.pressure.parts, samples)
    upper = blade.pressure.point(tau) + np.array([0.0, blade.pitch])
    width = nearest_distance(upper, suction)
    increasing = np.nonzero(np.diff(width) > 1e-9)[0]
    first = None
    if increasing.size:
        first = {**_located(blade.pressure, tau[increasing[0]]), "width": float(width[increasing[0]])}
    return {
        "monotonic_decreasing": bool(increasing.size == 0),
        "first_increase": first,
        "increasing_fraction": float(increasing.size / (width.size - 1)),
        "inlet_width": float(width[0]),
        "exit_width": float(width[-1]),
    }


def throat_report(blade: Blade, samples: int = 20000) -> dict:
    """The throat as built: the shortest distance from the circle centre to the suction surface."""
    throat = blade.throat
    tau = np.linspace(0.0, blade.suction.parts, samples)
    distance = np.linalg.norm(blade.suction.point(tau) - throat.centre, axis=-1)
    i = int(np.argmin(distance))
    lo, hi = tau[max(i - 1, 0)], tau[min(i + 1, tau.size - 1)]

    def slope(t):
        g = blade.suction.geometry(np.array([t]))
        return float(np.dot(g["point"][0] - throat.centre, g["tangent"][0]))

    t_min = brentq(slope, lo, hi, xtol=1e-14) if slope(lo) * slope(hi) < 0 else tau[i]
    g = blade.suction.geometry(np.array([t_min]))
    radial = g["point"][0] - throat.centre
    nearest = float(np.linalg.norm(radial))
    perpendicular_error = float(np.degrees(np.arcsin(abs(np.dot(g["tangent"][0], radial)) / nearest)))
    return {
        "throat_input": throat.radius,
        "nearest_distance": nearest,
        "nearest_point": _located(blade.suction, t_min),
        "perpendicularity_error_deg": perpendicular_error,
        "throat_node": None if throat.node_index is None else throat.node_index + 1,
        "throat_node_point": None if throat.point is None else throat.point.tolist(),
        "throat_node_guess": None if throat.guess is None else throat.guess.tolist(),
        "throat_node_moved_by": throat.moved_by,
        "circle_centre": throat.centre.tolist(),
    }


def max_thickness(blade: Blade, samples: int = 4000) -> dict:
    """Largest distance from a suction-surface point to the pressure surface (inscribed diameter)."""
    tau = np.linspace(0.0, blade.suction.parts, samples)
    pressure = blade.pressure.point(np.linspace(0.0, blade.pressure.parts, samples))
    suction = blade.suction.point(tau)
    distance = nearest_distance(suction, pressure)
    i = int(np.argmax(distance))
    return {"value": float(distance[i]), **_located(blade.suction, tau[i])}


def trailing_edge_wedge(blade: Blade) -> float:
    """Angle between the two surfaces at the trailing edge, beta_pr - beta_sr [deg]."""
    angle = lambda surface: np.degrees(
        np.arctan2(*surface.geometry(np.array([float(surface.parts)]))["tangent"][0][::-1])
    )
    return float(angle(blade.pressure) - angle(blade.suction))


def analyse(blade: Blade) -> dict:
    """All checks and derived numbers of a blade (JSON-serialisable)."""
    suction, pressure = surface_report(blade.suction), surface_report(blade.pressure)
    dense = lambda s: s.point(s.sample_parameters(SAMPLES_PER_PART))
    crossings = polylines_cross(dense(blade.suction), dense(blade.pressure))
    width = flow_width(blade)
    throat = throat_report(blade)
    a1, a2 = np.radians(blade.inlet_angle), np.radians(blade.exit_angle)
    checks = {
        "suction_convex": {
            "passed": bool(suction["max_curvature"]["value"] < 0),
            "max_curvature": suction["max_curvature"],
        },
        "pressure_at_most_one_inflection": {
            "passed": len(pressure["curvature_sign_changes"]) <= 1,
            "inflections": pressure["curvature_sign_changes"],
        },
        "suction_slope_of_curvature_at_most_one_sign_change": {
            "passed": len(suction["slope_of_curvature_sign_changes"]) <= 1,
            "sign_changes": suction["slope_of_curvature_sign_changes"],
        },
        "pressure_slope_of_curvature_at_most_one_sign_change": {
            "passed": len(pressure["slope_of_curvature_sign_changes"]) <= 1,
            "sign_changes": pressure["slope_of_curvature_sign_changes"],
        },
        "flow_width_monotonic_decreasing": {"passed": width["monotonic_decreasing"], **width},
        "surfaces_do_not_cross": {"passed": bool(crossings.shape[0] == 0), "crossings": crossings.tolist()},
        "positive_thickness": {
            "passed": bool(
                suction["leading_edge"]["min_thickness"]["value"] > 0
                and pressure["leading_edge"]["min_thickness"]["value"] > 0
                and crossings.shape[0] == 0
            ),
            "suction_leading_edge_min": suction["leading_edge"]["min_thickness"],
            "pressure_leading_edge_min": pressure["leading_edge"]["min_thickness"],
        },
    }
    return {
        "name": blade.name,
        "checks": checks,
        "all_checks_passed": all(c["passed"] for c in checks.values()),
        "pitch": blade.pitch,
        "throat": throat,
        "blade_area": blade_area(blade.suction, blade.pressure),
        "max_thickness": max_thickness(blade),
        "leading_edge_radius": {
            "suction": suction["leading_edge"]["nose_radius"],
            "pressure": pressure["leading_edge"]["nose_radius"],
        },
        "trailing_edge_wedge_deg": trailing_edge_wedge(blade),
        "deflection_deg": blade.inlet_angle - blade.exit_angle,
        "lift_coefficient": blade.lift_coefficient,
        "zweifel": float(2.0 * blade.pitch * np.cos(a2) ** 2 * (np.tan(a1) - np.tan(a2))),
        "surfaces": {"suction": suction, "pressure": pressure},
    }
