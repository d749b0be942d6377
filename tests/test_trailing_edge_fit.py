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


@pytest.mark.parametrize("sigma", [1e-5, 6e-5, 2e-4])
def test_a_circle_sampled_with_scatter_is_a_circle(sigma):
    """12 points on a quarter of a circle of r = 0.01 b with Gaussian scatter sigma normal to it: the chi-square
    test of their circle's residuals against sigma keeps it (measured: the statistic 1.3, 7.9 and 8.5 for these
    seeds against its 99 % point 21.7; 99 of 100 other seeds kept at sigma = 6e-5, as the 1 % level says)."""
    angle = np.linspace(-0.8, 0.8, 12)
    normal = np.column_stack([np.cos(angle), np.sin(angle)])
    offset = sigma * np.random.default_rng(int(sigma * 1e6)).standard_normal(12)
    points = np.array([0.99, -0.6]) + (0.01 + offset)[:, None] * normal
    rounding = fit_rounding(points[:7], points[6:][::-1])
    assert rounding.radius == pytest.approx(0.01, rel=0.05)  # measured 0.4-3.2 % off: a short arc
    assert rounding.not_a_circle(sigma) is None


def test_a_rounding_that_is_no_circle_is_left_out():
    """A cut of 7 points that a circle follows only to 5 times their scatter (the Kiock blade's trailing edge,
    tests/bladegen/fit/test_fit_kiock.py, 3.6 times): its residuals are not the points' scatter, the rounding
    is refused and the note gives the numbers; with 3 points every circle fits them, so no test."""
    angle = np.linspace(-1.2, 1.2, 7)
    wobble = 5e-4 * np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
    points = np.array([0.97, -0.6]) + (0.03 + wobble)[:, None] * np.column_stack([np.cos(angle), np.sin(angle)])
    rounding = fit_rounding(points[:4], points[3:][::-1])
    sigma = rounding.rms / 5.0
    note = rounding.not_a_circle(sigma)
    assert note is not None and "no circle" in note and "left out" in note and "7 points" in note
    assert rounding.not_a_circle(rounding.rms) is None  # at the scatter's own size it is a circle
    assert fit_rounding(points[:2], points[1:3][::-1]).not_a_circle(1e-9) is None
