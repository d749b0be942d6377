"""Checks the round-nose and shoulder tests share: A1's case data with leading-edge keys set and its
blade, the leading edge's closed-form u-derivatives (bladegen.leading_edge) against the curve built
from its thickness T(w) directly, and its contact with the spline at P1."""

from __future__ import annotations

import copy
import tomllib

import numpy as np
import pytest

from bladegen.app.case import parse_case
from bladegen.blade import build_spline_blade
from bladegen.polycurve import curvature_terms

from . import CASES


def a1_case_data() -> dict:
    """cases/A1/case.toml as a fresh dict (for the tests to set keys in)."""
    with (CASES / "A1" / "case.toml").open("rb") as file:
        return copy.deepcopy(tomllib.load(file))


def a1_blade(data: dict):
    """The blade of A1's case ``data`` (bladegen.blade.build_spline_blade)."""
    return build_spline_blade(parse_case(data, "cases/A1/case.toml", CASES / "A1").blade, "A1")


def curve_from_thickness(le):
    """u -> P(u) = (w, p(w)) + T(w) N(w), w = w1 u^2, from le.thickness directly."""
    e1, e2 = le.parabola.e1, le.parabola.e2

    def curve(u):
        w = le.w1 * u**2
        slope = e1 + 2.0 * e2 * w
        normal = le.side * np.stack([-slope, np.ones_like(w)], axis=-1) / np.sqrt(1.0 + slope**2)[..., None]
        return np.stack([w, e1 * w + e2 * w**2], axis=-1) + le.thickness(w)[..., None] * normal

    return curve


def assert_derivatives_agree(surfaces, u: np.ndarray, h: float, tolerances: tuple[float, float, float]) -> None:
    """Each surface's leading edge: the closed-form position equal to the thickness-built curve to
    1e-15 b, and its first three u-derivatives within ``tolerances`` (relative to each one's largest
    magnitude) of fourth-order central differences of that curve with step ``h`` in u (truncation
    O(h^4), round-off about 1e-16 / h^k for the k-th)."""
    for surface in surfaces:
        le = surface.leading_edge
        curve = curve_from_thickness(le)
        closed = le.derivatives(u, 3)
        assert np.allclose(closed[0], curve(u), rtol=0.0, atol=1e-15)
        f = {k: curve(u + k * h) for k in range(-3, 4)}
        first = (f[-2] - 8 * f[-1] + 8 * f[1] - f[2]) / (12 * h)
        second = (-f[-2] + 16 * f[-1] - 30 * f[0] + 16 * f[1] - f[2]) / (12 * h**2)
        third = (f[-3] - 8 * f[-2] + 13 * f[-1] - 13 * f[1] + 8 * f[2] - f[3]) / (8 * h**3)
        for k, estimate, tolerance in zip((1, 2, 3), (first, second, third), tolerances):
            scale = np.max(np.abs(closed[k]))
            assert np.max(np.abs(closed[k] - estimate)) < tolerance * scale, (surface.name, k)


P1_TOLERANCE = 1e-9  # as tests/bladegen/test_leading_edge.py: the 4x4 solve's round-off, with margin


def assert_contact_at_p1_and_nose(surface, root_thickness: float, construction_angle: float) -> None:
    """The leading edge meets the spline at P1 to third order (position 1e-14 b, tangent 1e-13,
    curvature and its slope dC/ds within P1_TOLERANCE) and the nose curvature is the paper's
    2 / (delta^2 cos beta_c) to 1e-12, whatever the added thickness terms."""
    le = surface.leading_edge.derivatives(np.array(1.0), 3)
    sp = [surface.spline.derivative(np.array(0.0), k) for k in range(4)]
    c_le, dc_le, v_le = curvature_terms(le[1], le[2], le[3])
    c_sp, dc_sp, v_sp = curvature_terms(sp[1], sp[2], sp[3])
    assert np.linalg.norm(le[0] - sp[0]) < 1e-14
    assert abs(le[1][0] * sp[1][1] - le[1][1] * sp[1][0]) / (np.linalg.norm(le[1]) * np.linalg.norm(sp[1])) < 1e-13
    assert abs(c_le - c_sp) <= P1_TOLERANCE * abs(c_sp)
    assert abs(dc_le / v_le - dc_sp / v_sp) <= P1_TOLERANCE * max(1.0, abs(dc_sp / v_sp))
    nose = abs(surface.geometry(np.array([0.0]))["curvature"][0])
    assert nose == pytest.approx(2.0 / (root_thickness**2 * np.cos(np.radians(construction_angle))), rel=1e-12)
