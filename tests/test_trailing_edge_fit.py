"""`bladegen fit` keeps a rounded trailing edge (bladegen.fit.trailing_edge, bladegen.fit.engine): the
circle fitted to the rounding's points, its tip, and the surfaces that cannot end G2 on it."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from bladegen.app.case import load_case
from bladegen.blade import spline_nodes
from bladegen.fit.engine import rounding_refusal
from bladegen.fit.trailing_edge import RoundingFit, fit_rounding
from bladegen.trailing_edge import TrailingEdgeEllipse, arcs

CASES = Path(__file__).resolve().parents[1] / "cases"


def test_circle_through_exact_points():
    """Points of a circle (the rounding, split into its two sides sharing the trailing-edge point) give
    that circle back to round-off, with zero residual."""
    centre, radius = np.array([0.99, -0.995]), 0.01
    angles = np.linspace(-1.4, 1.5, 31)
    points = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])
    fit = fit_rounding(points[15:][::-1], points[:16])
    assert np.allclose(fit.centre, centre, atol=1e-14) and fit.radius == pytest.approx(radius, rel=1e-12)
    assert fit.max_deviation < 1e-14 and fit.points == 31 and fit.thickness == pytest.approx(0.02, rel=1e-12)


def test_circle_through_rounded_points_is_the_least_squares_one():
    """Coordinates rounded to 1e-5 b: the geometric fit's residual is the rounding's (RMS about
    1e-5 / sqrt(6) for two rounded coordinates), and the circle moves by no more than that."""
    centre, radius = np.array([0.99, -0.995]), 0.01
    angles = np.linspace(-1.4, 1.5, 41)
    points = np.round(centre + radius * np.column_stack([np.cos(angles), np.sin(angles)]), 5)
    fit = fit_rounding(points[20:][::-1], points[:21])
    assert np.linalg.norm(fit.centre - centre) < 5e-6 and abs(fit.radius - radius) < 5e-6
    assert fit.rms < 1e-5 / np.sqrt(6.0) * 1.5


def test_tip_lays_the_same_circle_again():
    """RoundingFit.tip is the P from which bladegen.trailing_edge lays the fitted circle: centre P - r e."""
    rounding = RoundingFit(np.array([0.99, -0.995]), 0.01, 0.0, 0.0, 10)
    tip = rounding.tip(-65.0, -56.5)
    ellipse = TrailingEdgeEllipse.build(tip, rounding.thickness, 1.0, -65.0, -56.5)
    assert np.allclose(ellipse.centre, rounding.centre, atol=1e-15)


def _surfaces(name: str) -> dict:
    spec = load_case(CASES / name).blade
    return {n: SimpleNamespace(nodes=spline_nodes(spec.surface(n)), start_angle=spec.surface(n).start_angle,
                               start_curvature=spec.surface(n).start_curvature, end_angle=spec.surface(n).end_angle)
            for n in ("suction", "pressure")}, spec


@pytest.mark.parametrize("name", ["A1", "B2"])
def test_a_rounding_both_surfaces_join_is_kept(name):
    """A 2 % circle at the paper's trailing edge: A1's surfaces both end G2 on it by the matched end scale;
    B2's pressure surface, concave to its end, through a curvature ramp (bladegen.blade.spline_to_arc):
    no refusal for want of a join (whether the written blade then still follows the points is
    bladegen.app.fitting.rounding_that_keeps_the_fit's check, test_fit_real_file)."""
    surfaces, spec = _surfaces(name)
    ellipse = TrailingEdgeEllipse.build(spec.suction.trailing_edge, 0.02, 1.0, spec.suction.end_angle,
                                        spec.pressure.end_angle)
    assert rounding_refusal(RoundingFit(ellipse.centre, 0.01, 0.0, 0.0, 10), surfaces) is None


def test_a_rounding_the_surface_cannot_reach_is_left_out():
    """B2's last pressure node moved 1e-3 b downstream of the circle's pressure join: no spline ends on the
    arc there, so the fit says why and keeps the surfaces ending where the rounding begins."""
    surfaces, spec = _surfaces("B2")
    ellipse = TrailingEdgeEllipse.build(spec.suction.trailing_edge, 0.02, 1.0, spec.suction.end_angle,
                                        spec.pressure.end_angle)
    join = arcs(ellipse, spec.suction.end_angle, spec.pressure.end_angle)["pressure"].join
    surfaces["pressure"].nodes[-2] = join + np.array([1e-3, 0.0])
    note = rounding_refusal(RoundingFit(ellipse.centre, 0.01, 0.0, 0.0, 10), surfaces)
    assert note is not None and note.startswith("the pressure spline cannot end G2")
    assert "not downstream of the last node" in note and "left out" in note
