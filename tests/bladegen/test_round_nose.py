"""The round-nose leading edge: the thickness term nu w^(3/2) (case key three_halves_thickness).

nu = 0 (the key absent) is the paper's leading edge, bit for bit. With nu the leading edge still
touches the spline to third order at P1, keeps the nose curvature 2 / (delta^2 cos beta_c) (nu
enters r_uuu(0) only), its closed-form u-derivatives agree with central differences of the curve
itself, and its CAD B-spline stays within LEADING_EDGE_TOLERANCE = 1e-11 chords of it.
"""

from __future__ import annotations


import numpy as np
import pytest
from helpers import CASES
from helpers.leading_edge_checks import a1_blade, a1_case_data, assert_contact_at_p1_and_nose, assert_derivatives_agree

from bladegen.app.case import parse_case
from bladegen.bspline import LEADING_EDGE_TOLERANCE
from bladegen.errors import CaseError

NU = (-2.5, 1.5)  # [b^(-1/2)] suction, pressure: a blunter suction shoulder, a fuller pressure one


def a1_with(nu: tuple[float, float] | None) -> dict:
    data = a1_case_data()
    if nu is not None:
        for side, value in zip(("suction", "pressure"), nu):
            data["leading_edge"][side]["three_halves_thickness"] = value
    return data


@pytest.fixture(scope="module")
def round_nose():
    return a1_blade(a1_with(NU))


def test_zero_nu_is_the_papers_leading_edge_exactly():
    paper, zero = a1_blade(a1_with(None)), a1_blade(a1_with((0.0, 0.0)))
    u = np.linspace(0.0, 1.0, 257)
    for a, b in zip(paper.surfaces(), zero.surfaces()):
        assert a.leading_edge.nu == 0.0
        for da, db in zip(a.leading_edge.derivatives(u, 3), b.leading_edge.derivatives(u, 3)):
            assert np.array_equal(da, db)


def test_the_key_is_read_and_validated():
    spec = parse_case(a1_with(NU), "cases/A1/case.toml", CASES / "A1").blade
    assert (spec.leading_edge.suction.three_halves_thickness, spec.leading_edge.pressure.three_halves_thickness) == NU
    for bad, expected in ((150.0, "in [-100, 100]"), ("round", "expected a number")):
        data = a1_with(None)
        data["leading_edge"]["pressure"]["three_halves_thickness"] = bad
        with pytest.raises(CaseError) as error:
            parse_case(data, "cases/A1/case.toml", CASES / "A1")
        assert "[leading_edge.pressure] three_halves_thickness" in str(error.value)
        assert expected in str(error.value)


def test_third_order_contact_at_p1_and_the_nose_curvature(round_nose, paper_cases):
    le_spec = paper_cases["A1"].blade.leading_edge
    for surface, nu, side in zip(round_nose.surfaces(), NU, (le_spec.suction, le_spec.pressure)):
        assert surface.leading_edge.nu == nu
        assert_contact_at_p1_and_nose(surface, side.root_thickness, le_spec.construction_angle)


def test_nu_changes_the_thickness_by_nu_w_to_the_three_halves_plus_the_matching_terms(round_nose):
    """T(w) - T_paper(w) = nu w^(3/2) + a cubic in w that vanishes at w = 0, fixed by P1: its
    four coefficients are the paper's c1..c4 minus nu times those matching w^(3/2) at w1."""
    paper = a1_blade(a1_with(None))
    for a, b, nu in zip(paper.surfaces(), round_nose.surfaces(), NU):
        le, le0 = b.leading_edge, a.leading_edge
        w1 = le.w1
        powers = np.array([[w1**k for k in range(1, 5)], [k * w1 ** (k - 1) for k in range(1, 5)],
                           [k * (k - 1) * w1 ** (k - 2) for k in range(1, 5)],
                           [k * (k - 1) * (k - 2) * w1 ** (k - 3) for k in range(1, 5)]])
        three_halves = np.array([w1**1.5, 1.5 * w1**0.5, 0.75 * w1**-0.5, -0.375 * w1**-1.5])
        assert np.allclose(le.c, le0.c - nu * np.linalg.solve(powers, three_halves), rtol=1e-10, atol=1e-12)
        w = np.linspace(0.0, w1, 50)
        assert np.allclose(le.thickness(w), le0.thickness(w) + nu * w**1.5
                           + sum((ck - c0) * w ** (k + 1) for k, (ck, c0) in enumerate(zip(le.c, le0.c))),
                           rtol=0.0, atol=1e-14)


def test_closed_form_derivatives_agree_with_the_curve(round_nose):
    """P(u) = (w, p(w)) + T(w) N(w), w = w1 u^2, evaluated from T(w) directly; its derivatives
    by fourth-order central differences (step h = 1e-3: truncation O(h^4), round-off about
    1e-16 / h^k for the k-th, 1e-7 for the third) against the closed form."""
    u = np.linspace(0.05, 0.95, 19)
    h = 1e-3
    assert_derivatives_agree(round_nose.surfaces(), u, h, (1e-10, 1e-7, 1e-5))


def test_cad_leading_edge_within_the_tolerance(round_nose):
    """The exported degree-7 B-spline against the curve at 2000 parameters (not the fit's own
    samples)."""
    u = np.linspace(0.0, 1.0, 2000)
    for surface in round_nose.surfaces():
        leading_edge = surface.cad_curves()[0]
        assert leading_edge.name == f"{surface.name}_leading_edge" and not leading_edge.exact
        exported = leading_edge.curve.derivatives(u, 0)[0]
        assert np.max(np.linalg.norm(exported - surface.leading_edge.derivatives(u, 0)[0], axis=-1)) < LEADING_EDGE_TOLERANCE

