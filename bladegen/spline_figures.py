"""The figures only a designed (quartic-spline) blade has, for its geometry report.

Knot continuity (jumps of position and parameter derivatives at the interior nodes, geometric
jumps at P1 where the leading edge meets the spline), the nodes, the end-segment arc lengths
and the leading edge (nose radius, foot parameter w1, thickness coefficients and the thinnest
point). :class:`bladegen.blade.SplineBlade` contributes them through the section interface.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .analysis import SAMPLES_PER_SURFACE, extreme
from .geometry_report import DesignFigures, SurfaceReport
from .polycurve import curvature_terms


def knot_continuity(surface) -> dict:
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
    found = {"interior_knots": interior, "p1": geometric_jumps(le, sp)}
    if surface.trailing_edge is not None:  # the join Pn of the spline and the trailing-edge arc (G2)
        end = [surface.spline.derivative(np.array(float(surface.spline.segments)), k) for k in range(4)]
        found["trailing_edge_join"] = geometric_jumps(end, surface.trailing_edge.derivatives(np.array(0.0), 3))
    return found


def geometric_jumps(before: list, after: list) -> dict:
    """Jumps of position, tangent angle [deg], curvature [1/b] and slope of curvature [1/b^2] where the
    curve ``before`` (position and three derivatives at its end) meets ``after`` (at its start); the
    values are ``after``'s."""
    c_a, dc_a, v_a = curvature_terms(before[1], before[2], before[3])
    c_b, dc_b, v_b = curvature_terms(after[1], after[2], after[3])
    angle = lambda d: np.degrees(np.arctan2(d[1], d[0]))
    return {
        "position": float(np.linalg.norm(before[0] - after[0])),
        "tangent_angle_deg": float(abs(angle(before[1]) - angle(after[1]))),
        "curvature": float(abs(c_a - c_b)),
        "dcurvature_ds": float(abs(dc_a / v_a - dc_b / v_b)),
        "curvature_value": float(c_b),
        "dcurvature_ds_value": float(dc_b / v_b),
    }


def surface_details(surface) -> dict:
    """Nodes, end-segment lengths, knot continuity and the leading edge of a designed surface."""
    le_tau = surface.sample_parameters(SAMPLES_PER_SURFACE // surface.parts)
    le_tau = le_tau[(le_tau > 0.0) & (le_tau <= 1.0)]
    thickness = surface.leading_edge.thickness(surface.leading_edge.w1 * le_tau**2)
    return {
        "nodes": surface.nodes.tolist(),
        "end_segment_arc_lengths": [surface.a_start, surface.a_end],
        "continuity": knot_continuity(surface),
        "leading_edge": {
            "nose_radius": surface.leading_edge.nose_radius,
            "foot_parameter_w1": surface.leading_edge.w1,
            "thickness_coefficients": surface.leading_edge.c.tolist(),
            "min_thickness": extreme(surface, le_tau, thickness, largest=False),
        },
    }


def report_details(surfaces: Mapping[str, SurfaceReport]) -> DesignFigures:
    """The nose radius of each side's leading edge."""
    return DesignFigures({name: s.details["leading_edge"]["nose_radius"] for name, s in surfaces.items()})
