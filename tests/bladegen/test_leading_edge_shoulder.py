"""The leading-edge shoulder mu w^(5/2) / (w0 + w)^2 (case keys shoulder_thickness, shoulder_width).

No key (or mu = 0) is the paper's leading edge, bit for bit. With a shoulder the leading edge still
touches the spline to third order at P1 and keeps the nose curvature 2 / (delta^2 cos beta_c) (the
term is O(u^5)), its root thickness beyond the shoulder is delta + mu, its closed-form u-derivatives
agree with central differences of the curve itself and with the batch built at once, and its CAD
B-spline stays within LEADING_EDGE_TOLERANCE = 1e-11 chords of it.
"""

from __future__ import annotations


import numpy as np
import pytest
from helpers import CASES
from helpers.leading_edge_checks import a1_blade, a1_case_data, assert_contact_at_p1_and_nose, assert_derivatives_agree

from bladegen.app.case import parse_case
from bladegen.bspline import LEADING_EDGE_TOLERANCE
from bladegen.errors import CaseError
from bladegen.leading_edge import LeadingEdgeSide

SHOULDER = {"suction": (-0.04, 0.002), "pressure": (0.03, 0.01)}  # (mu [b^(1/2)], w0 [b]): thinner / fuller after the nose


def a1_with(shoulder: dict | None, nu: float | None = None) -> dict:
    data = a1_case_data()
    for side, (mu, w0) in (shoulder or {}).items():
        data["leading_edge"][side].update(shoulder_thickness=mu, shoulder_width=w0)
        if nu is not None:
            data["leading_edge"][side]["three_halves_thickness"] = nu
    return data


@pytest.fixture(scope="module")
def shouldered():
    return a1_blade(a1_with(SHOULDER, nu=-3.5))


def test_no_shoulder_is_the_papers_leading_edge_exactly():
    data = a1_with(None)
    for side in ("suction", "pressure"):
        data["leading_edge"][side]["shoulder_thickness"] = 0.0
    paper, zero = a1_blade(a1_with(None)), a1_blade(data)
    u = np.linspace(0.0, 1.0, 257)
    for a, b in zip(paper.surfaces(), zero.surfaces()):
        assert a.leading_edge.mu == 0.0 and np.array_equal(a.leading_edge.c, b.leading_edge.c)
        for da, db in zip(a.leading_edge.derivatives(u, 3), b.leading_edge.derivatives(u, 3)):
            assert np.array_equal(da, db)


@pytest.mark.parametrize("key, value, expected", [
    ("shoulder_thickness", 0.7, "in [-0.5, 0.5]"),
    ("shoulder_thickness", -0.2, "root_thickness + shoulder_thickness must be positive"),  # A1's delta is 0.1
    ("shoulder_width", 0.0, "in (0, 0.1]"),
    ("shoulder_width", "wide", "expected a number"),
])
def test_the_keys_are_read_and_validated(key, value, expected):
    spec = parse_case(a1_with(SHOULDER), "cases/A1/case.toml", CASES / "A1").blade
    assert (spec.leading_edge.pressure.shoulder_thickness, spec.leading_edge.pressure.shoulder_width) == SHOULDER["pressure"]
    data = a1_with({"pressure": (-0.05, 0.004)})
    data["leading_edge"]["pressure"][key] = value
    with pytest.raises(CaseError) as error:
        parse_case(data, "cases/A1/case.toml", CASES / "A1")
    assert f"[leading_edge.pressure] {key}" in str(error.value) and expected in str(error.value)


def test_a_shoulder_needs_its_width():
    data = a1_with(None)
    data["leading_edge"]["suction"]["shoulder_thickness"] = -0.05
    with pytest.raises(CaseError) as error:
        parse_case(data, "cases/A1/case.toml", CASES / "A1")
    assert "[leading_edge.suction]" in str(error.value) and "shoulder_width" in str(error.value)


def test_third_order_contact_at_p1_and_the_nose_curvature(shouldered, paper_cases):
    le_spec = paper_cases["A1"].blade.leading_edge
    for surface, side in zip(shouldered.surfaces(), (le_spec.suction, le_spec.pressure)):
        assert (surface.leading_edge.mu, surface.leading_edge.w0) == SHOULDER[surface.name]
        assert_contact_at_p1_and_nose(surface, side.root_thickness, le_spec.construction_angle)


def test_the_thickness_and_its_root_beyond_the_shoulder(shouldered):
    """T(w) is delta sqrt(w) + nu w^(3/2) + mu w^(5/2) / (w0 + w)^2 + c1 w + ... + c4 w^4, and the
    shoulder tends to mu sqrt(w) - 2 mu w0 / sqrt(w) beyond w0: at w = 400 w0 within 3 (w0 / w)^2 of it."""
    for surface in shouldered.surfaces():
        le = surface.leading_edge
        w = np.linspace(0.0, le.w1, 50)
        expected = (le.delta * np.sqrt(w) + le.nu * w**1.5 + le.mu * w**2.5 / (le.w0 + w) ** 2
                    + sum(ck * w ** (k + 1) for k, ck in enumerate(le.c)))
        assert np.allclose(le.thickness(w), expected, rtol=0.0, atol=1e-15)
        far = 400.0 * le.w0
        term = le.mu * far**2.5 / (le.w0 + far) ** 2
        assert abs(term - (le.mu * np.sqrt(far) - 2.0 * le.mu * le.w0 / np.sqrt(far))) <= 3.0 * abs(le.mu) * np.sqrt(far) / 400.0**2


def test_closed_form_derivatives_agree_with_the_curve(shouldered):
    """Fourth-order central differences (step h = 1e-4 in u, below the shoulder's scale sqrt(w0 / w1),
    0.14 on the suction side: truncation O(h^4), round-off about 1e-16 / h^k for the k-th, 1e-4 for the third)."""
    u = np.linspace(0.02, 0.98, 49)
    h = 1e-4
    assert_derivatives_agree(shouldered.surfaces(), u, h, (1e-10, 1e-6, 1e-3))


def test_batch_builds_the_sides_one_by_one_builds(shouldered, paper_cases):
    """build_batch with shoulders (the fit's Jacobian path) against build, side by side: the same
    curve to round-off (1e-13 b: a batched 4x4 solve and the jets broadcast, not the same sums)."""
    le_spec = paper_cases["A1"].blade.leading_edge
    u = np.linspace(0.0, 1.0, 33)
    for surface, side in zip(shouldered.surfaces(), (le_spec.suction, le_spec.pressure)):
        one = surface.leading_edge
        segment = surface.spline.a[0]
        mus = np.array([one.mu, 0.5 * one.mu, 0.0])
        batch, ok = LeadingEdgeSide.build_batch(np.full(3, le_spec.construction_angle), np.tile(side.construction_point, (3, 1)),
                                                np.full(3, side.root_thickness), one.side, np.stack([segment] * 3),
                                                np.full(3, one.nu), mus, np.full(3, one.w0))
        assert np.all(ok)
        rows = batch.derivatives(u, 3)
        for j, mu in enumerate(mus):
            single = LeadingEdgeSide.build(le_spec.construction_angle, side.construction_point, side.root_thickness,
                                           one.side, segment, surface.name, one.nu, mu, one.w0)
            for k, d in enumerate(single.derivatives(u, 3)):
                assert np.max(np.abs(rows[k][j] - d)) <= 1e-13 * max(1.0, np.max(np.abs(d))), (surface.name, j, k)


def test_cad_leading_edge_within_the_tolerance(shouldered):
    """The exported degree-7 B-spline against the curve at 4000 parameters (not the fit's own samples)."""
    u = np.linspace(0.0, 1.0, 4000)
    for surface in shouldered.surfaces():
        leading_edge = surface.cad_curves()[0]
        exported = leading_edge.curve.derivatives(u, 0)[0]
        assert np.max(np.linalg.norm(exported - surface.leading_edge.derivatives(u, 0)[0], axis=-1)) < LEADING_EDGE_TOLERANCE
