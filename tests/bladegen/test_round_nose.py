"""The round-nose leading edge: the thickness term nu w^(3/2) (case key three_halves_thickness).

nu = 0 (the key absent) is the paper's leading edge, bit for bit. With nu the leading edge still
touches the spline to third order at P1, keeps the nose curvature 2 / (delta^2 cos beta_c) (nu
enters r_uuu(0) only), its closed-form u-derivatives agree with central differences of the curve
itself, and its CAD B-spline stays within LEADING_EDGE_TOLERANCE = 1e-11 chords of it.
"""

from __future__ import annotations

import copy
import tomllib

import numpy as np
import pytest
from helpers import CASES

from bladegen.app.case import parse_case
from bladegen.blade import build_spline_blade
from bladegen.bspline import LEADING_EDGE_TOLERANCE
from bladegen.errors import CaseError
from bladegen.polycurve import curvature_terms

NU = (-2.5, 1.5)  # [b^(-1/2)] suction, pressure: a blunter suction shoulder, a fuller pressure one
P1_TOLERANCE = 1e-9  # as tests/bladegen/test_leading_edge.py: the 4x4 solve's round-off, with margin


def a1_data() -> dict:
    with (CASES / "A1" / "case.toml").open("rb") as file:
        return tomllib.load(file)


def a1_with(nu: tuple[float, float] | None) -> dict:
    data = copy.deepcopy(a1_data())
    if nu is not None:
        for side, value in zip(("suction", "pressure"), nu):
            data["leading_edge"][side]["three_halves_thickness"] = value
    return data


def blade(data: dict):
    return build_spline_blade(parse_case(data, "cases/A1/case.toml", CASES / "A1").blade, "A1")


@pytest.fixture(scope="module")
def round_nose():
    return blade(a1_with(NU))


def test_zero_nu_is_the_papers_leading_edge_exactly():
    paper, zero = blade(a1_with(None)), blade(a1_with((0.0, 0.0)))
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
    beta = np.radians(le_spec.construction_angle)
    for surface, nu, side in zip(round_nose.surfaces(), NU, (le_spec.suction, le_spec.pressure)):
        assert surface.leading_edge.nu == nu
        le = surface.leading_edge.derivatives(np.array(1.0), 3)
        sp = [surface.spline.derivative(np.array(0.0), k) for k in range(4)]
        c_le, dc_le, v_le = curvature_terms(le[1], le[2], le[3])
        c_sp, dc_sp, v_sp = curvature_terms(sp[1], sp[2], sp[3])
        assert np.linalg.norm(le[0] - sp[0]) < 1e-14
        assert abs(le[1][0] * sp[1][1] - le[1][1] * sp[1][0]) / (np.linalg.norm(le[1]) * np.linalg.norm(sp[1])) < 1e-13
        assert abs(c_le - c_sp) <= P1_TOLERANCE * abs(c_sp)
        assert abs(dc_le / v_le - dc_sp / v_sp) <= P1_TOLERANCE * max(1.0, abs(dc_sp / v_sp))
        nose = abs(surface.geometry(np.array([0.0]))["curvature"][0])
        assert nose == pytest.approx(2.0 / (side.root_thickness**2 * np.cos(beta)), rel=1e-12)


def test_nu_changes_the_thickness_by_nu_w_to_the_three_halves_plus_the_matching_terms(round_nose):
    """T(w) - T_paper(w) = nu w^(3/2) + a cubic in w that vanishes at w = 0, fixed by P1: its
    four coefficients are the paper's c1..c4 minus nu times those matching w^(3/2) at w1."""
    paper = blade(a1_with(None))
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


def _curve_from_thickness(le):
    """u -> P(u) = (w, p(w)) + T(w) N(w), w = w1 u^2, from le.thickness directly."""
    e1, e2 = le.parabola.e1, le.parabola.e2

    def curve(u):
        w = le.w1 * u**2
        slope = e1 + 2.0 * e2 * w
        normal = le.side * np.stack([-slope, np.ones_like(w)], axis=-1) / np.sqrt(1.0 + slope**2)[..., None]
        return np.stack([w, e1 * w + e2 * w**2], axis=-1) + le.thickness(w)[..., None] * normal

    return curve


def test_closed_form_derivatives_agree_with_the_curve(round_nose):
    """P(u) = (w, p(w)) + T(w) N(w), w = w1 u^2, evaluated from T(w) directly; its derivatives
    by fourth-order central differences (step h = 1e-3: truncation O(h^4), round-off about
    1e-16 / h^k for the k-th, 1e-7 for the third) against the closed form."""
    u = np.linspace(0.05, 0.95, 19)
    h = 1e-3
    for surface in round_nose.surfaces():
        le = surface.leading_edge
        curve = _curve_from_thickness(le)
        closed = le.derivatives(u, 3)
        assert np.allclose(closed[0], curve(u), rtol=0.0, atol=1e-15)
        f = {k: curve(u + k * h) for k in range(-3, 4)}
        first = (f[-2] - 8 * f[-1] + 8 * f[1] - f[2]) / (12 * h)
        second = (-f[-2] + 16 * f[-1] - 30 * f[0] + 16 * f[1] - f[2]) / (12 * h**2)
        third = (f[-3] - 8 * f[-2] + 13 * f[-1] - 13 * f[1] + 8 * f[2] - f[3]) / (8 * h**3)
        for k, estimate, tolerance in ((1, first, 1e-10), (2, second, 1e-7), (3, third, 1e-5)):
            scale = np.max(np.abs(closed[k]))
            assert np.max(np.abs(closed[k] - estimate)) < tolerance * scale


def test_cad_leading_edge_within_the_tolerance(round_nose):
    """The exported degree-7 B-spline against the curve at 2000 parameters (not the fit's own
    samples)."""
    u = np.linspace(0.0, 1.0, 2000)
    for surface in round_nose.surfaces():
        leading_edge = surface.cad_curves()[0]
        assert leading_edge.name == f"{surface.name}_leading_edge" and not leading_edge.exact
        exported = leading_edge.curve.derivatives(u, 0)[0]
        assert np.max(np.linalg.norm(exported - surface.leading_edge.derivatives(u, 0)[0], axis=-1)) < LEADING_EDGE_TOLERANCE

