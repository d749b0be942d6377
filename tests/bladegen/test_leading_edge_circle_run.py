"""The nose circle's run along a side (case key circle_width wc, bladegen.leading_edge).

Its thickness series S(w) lays the circle of the nose curvature along the construction parabola's
normals (checked against the circle itself, an independent construction: the quadratic
|B + T N - c| = R solved for T); with a run the side is that circle up to about wc / 2 and still
touches the spline to third order at P1, its closed-form u-derivatives agree with central differences
of the curve built from T(w), the batch builds what one by one builds, and the CAD B-spline stays
within LEADING_EDGE_TOLERANCE.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import CASES
from helpers.leading_edge_checks import a1_blade, a1_case_data, assert_contact_at_p1_and_nose, assert_derivatives_agree

from bladegen.app.case import parse_case
from bladegen.bspline import LEADING_EDGE_TOLERANCE
from bladegen.errors import CaseError
from bladegen.leading_edge import LeadingEdgeSide, circle_series

RUN = {"suction": (0.002, 0.0, None), "pressure": (0.003, -0.03, 0.004)}  # (wc, mu, w0) [b]: a run alone, one with a shoulder


def a1_with_runs(nu: float = -3.5) -> dict:
    data = a1_case_data()
    for side, (wc, mu, w0) in RUN.items():
        data["leading_edge"][side].update(circle_width=wc, three_halves_thickness=nu)
        if w0 is not None:
            data["leading_edge"][side].update(shoulder_thickness=mu, shoulder_width=w0)
    return data


@pytest.fixture(scope="module")
def running():
    return a1_blade(a1_with_runs())


def circle_thickness(le, w: np.ndarray) -> np.ndarray:
    """The thickness along the construction parabola's normals N(w) that puts B(w) + T N(w) on the nose
    circle (radius R = delta^2 / (2 k), centre R (1, e1) / k): T = -D.N + sqrt((D.N)^2 - |D|^2 + R^2)."""
    e1, e2 = le.parabola.e1, le.parabola.e2
    k = np.sqrt(1.0 + e1**2)
    radius = le.delta**2 / (2.0 * k)
    slope = e1 + 2.0 * e2 * w
    normal = le.side * np.stack([-slope, np.ones_like(w)], axis=-1) / np.sqrt(1.0 + slope**2)[:, None]
    d = np.stack([w, e1 * w + e2 * w**2], axis=-1) - radius * np.array([1.0, e1]) / k
    dn = np.sum(d * normal, axis=-1)
    return -dn + np.sqrt(dn**2 - np.sum(d * d, axis=-1) + radius**2)


def test_the_series_is_the_circle(running):
    """S(w) against the circle's thickness, O(w^4) apart (the series ends at w^(7/2)): within 1e-15 b at
    w = 0.002 R, within 1e-7 b (a thousandth of the fit's tolerance) at w = 0.2 R, and falling by more than
    12 (2^4 = 16 less the next order's share) per halving of w from 0.8 R (measured on A1's nose of radius
    R = 0.005 b: 1.9e-17, 1.3e-8, 3.3e-7, 9.0e-6 b at w = 0.002, 0.2, 0.4, 0.8 R)."""
    for surface in running.surfaces():
        le = surface.leading_edge
        b = circle_series(le.parabola.e1, le.parabola.e2, le.delta, le.side)
        assert b[0] == 0.0 and b[1] == pytest.approx(le.delta, rel=1e-14)
        w = le.nose_radius * np.array([0.002, 0.2, 0.4, 0.8])
        error = np.abs(sum(b[m] * w ** (m / 2) for m in range(b.size)) - circle_thickness(le, w))
        assert error[0] < 1e-15 and error[1] < 1e-7, (surface.name, error)
        assert error[1] < error[2] / 12.0 and error[2] < error[3] / 12.0, (surface.name, error)


def test_the_side_is_the_circle_before_the_run_ends(running):
    """Up to wc / 8 the side lies on the nose circle within 1e-6 b (the gate is below (1/8)^4 = 2.4e-4 there,
    times T_paper - S; measured 1.2e-7 / 2.2e-8 b on the suction / pressure side)
    and leaves it by more than 1e-5 b at w = R (the nose radius, 0.005 b), past wc."""
    for surface in running.surfaces():
        le = surface.leading_edge
        wc = le.circle_width
        w = np.linspace(0.0, 0.125 * wc, 21)
        assert np.max(np.abs(le.thickness(w) - circle_thickness(le, w))) < 1e-6, surface.name
        far = np.array([le.nose_radius])  # w = R, past wc: the gate 0.89 / 0.98 open
        assert abs(le.thickness(far)[0] - circle_thickness(le, far)[0]) > 1e-5, surface.name


def test_third_order_contact_at_p1_and_the_nose_curvature(running, paper_cases):
    le_spec = paper_cases["A1"].blade.leading_edge
    for surface, side in zip(running.surfaces(), (le_spec.suction, le_spec.pressure)):
        assert surface.leading_edge.circle_width == RUN[surface.name][0]
        assert_contact_at_p1_and_nose(surface, side.root_thickness, le_spec.construction_angle)


def test_closed_form_derivatives_agree_with_the_curve(running):
    """As tests/bladegen/test_leading_edge_shoulder.py: fourth-order central differences, step 1e-4 in u
    (below the run's scale sqrt(wc / w1) = 0.13 on the suction side)."""
    assert_derivatives_agree(running.surfaces(), np.linspace(0.02, 0.98, 49), 1e-4, (1e-10, 1e-6, 1e-3))


def test_batch_builds_the_sides_one_by_one_builds(running, paper_cases):
    """build_batch with runs (the fit's Jacobian path) against build: the same curve to 1e-11 relative to
    each derivative's size (a batched 4x4 solve and the jets broadcast, not the same sums; the gate's
    u-derivatives, up to (w1 / wc)^(3/2) times the thickness's, amplify their round-off: measured 3.6e-13
    relative on the third derivative with wc = 0.003 b, where the shoulder's test has 1e-13)."""
    le_spec = paper_cases["A1"].blade.leading_edge
    u = np.linspace(0.0, 1.0, 33)
    for surface, side in zip(running.surfaces(), (le_spec.suction, le_spec.pressure)):
        one = surface.leading_edge
        widths = np.array([one.circle_width, 0.5 * one.circle_width])
        batch, ok = LeadingEdgeSide.build_batch(np.full(2, le_spec.construction_angle), np.tile(side.construction_point, (2, 1)),
                                                np.full(2, side.root_thickness), one.side, np.stack([surface.spline.a[0]] * 2),
                                                np.full(2, one.nu), np.full(2, one.mu), np.full(2, one.w0), widths)
        assert np.all(ok)
        rows = batch.derivatives(u, 3)
        for j, width in enumerate(widths):
            single = LeadingEdgeSide.build(le_spec.construction_angle, side.construction_point, side.root_thickness, one.side,
                                           surface.spline.a[0], surface.name, one.nu, one.mu, one.w0, float(width))
            for k, d in enumerate(single.derivatives(u, 3)):
                assert np.max(np.abs(rows[k][j] - d)) <= 1e-11 * max(1.0, np.max(np.abs(d))), (surface.name, j, k)
    with pytest.raises(ValueError, match="circle run"):
        LeadingEdgeSide.build_batch(np.full(2, le_spec.construction_angle), np.tile(side.construction_point, (2, 1)),
                                    np.full(2, side.root_thickness), one.side, np.stack([surface.spline.a[0]] * 2),
                                    circle_widths=np.array([0.004, np.nan]))


def test_cad_leading_edge_within_the_tolerance(running):
    u = np.linspace(0.0, 1.0, 4000)
    for surface in running.surfaces():
        exported = surface.cad_curves()[0].curve.derivatives(u, 0)[0]
        assert np.max(np.linalg.norm(exported - surface.leading_edge.derivatives(u, 0)[0], axis=-1)) < LEADING_EDGE_TOLERANCE


@pytest.mark.parametrize("value, expected", [(0.0, "in (0, 0.1]"), (0.2, "in (0, 0.1]"), ("wide", "expected a number")])
def test_the_key_is_read_and_validated(value, expected):
    spec = parse_case(a1_with_runs(), "cases/A1/case.toml", CASES / "A1").blade
    assert spec.leading_edge.pressure.circle_width == RUN["pressure"][0]
    data = a1_with_runs()
    data["leading_edge"]["pressure"]["circle_width"] = value
    with pytest.raises(CaseError) as error:
        parse_case(data, "cases/A1/case.toml", CASES / "A1")
    assert "[leading_edge.pressure] circle_width" in str(error.value) and expected in str(error.value)
