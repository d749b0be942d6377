"""The transition point's fraction w of its interval (solver.interaction.equations._real_root: a
secant iteration in Python floats, then df/dw by complex step) against an independent answer:
bisection of the same gap function to 1e-15, and its slope by central differences."""

from __future__ import annotations

import numpy as np
import pytest

from solver.boundary_layer import ViscousConditions
from solver.boundary_layer.edge import EdgeGas
from solver.boundary_layer.transition.en import envelope_rate
from solver.interaction.equations import _real_root, transition_gap
from solver.interaction.stations import LAMINAR, evaluate

N_CRIT = 9.0


def interval(fraction_to_go: float):
    """(a, b, N_a, gas): a laminar interval in an adverse gradient (x 0.40 -> 0.46, Re 1e6) with N_a
    set so that N reaches N_CRIT about ``fraction_to_go`` of the way along the linear-in-N guess."""
    gas = EdgeGas(ViscousConditions(reynolds=1e6, turbulence_intensity=0.07, exit_mach=0.01, pitch=20.0,
                                    exit_angle=0.0))
    xi = np.array([0.40, 0.46])
    theta = np.array([3.1e-4, 3.4e-4])
    st = evaluate(xi, theta, np.array([2.7, 2.9]) * theta, np.array([1.01, 0.99]), np.zeros(2),
                  np.array([LAMINAR, LAMINAR]), gas)
    a, b = st.take(np.array([0])), st.take(np.array([1]))
    rate = float(np.sqrt(0.5 * (envelope_rate(a.hk, a.theta, a.rt) ** 2 + envelope_rate(b.hk, b.theta, b.rt) ** 2))[0])
    assert rate > 1.0                                   # amplifying: the root is in the interval
    return a, b, np.array([N_CRIT - fraction_to_go * rate * 0.06]), gas


def gap(a, b, n_a, gas, w: float) -> float:
    return float(transition_gap(a, b, n_a, N_CRIT, gas, np.array([w]))[0])


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_secant_root_equals_bisection_and_its_slope_the_central_difference(fraction):
    """Root within 1e-11 of the bisection's (W_TOLERANCE is 1e-12 on the step), |gap| below 1e-9
    (N is O(10)); df/dw within 1e-6 relative of a central difference with step 1e-5 (its
    truncation error, f'' h^2, is below 1e-8 here)."""
    a, b, n_a, gas = interval(fraction)
    w, slope = _real_root(a, b, n_a, N_CRIT, gas)
    lo, hi = 0.0, 1.0
    assert gap(a, b, n_a, gas, lo) < 0.0 < gap(a, b, n_a, gas, hi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gap(a, b, n_a, gas, mid) < 0.0 else (lo, mid)
    assert abs(float(w[0]) - 0.5 * (lo + hi)) < 1e-11
    assert abs(gap(a, b, n_a, gas, float(w[0]))) < 1e-9
    h = 1e-5
    central = (gap(a, b, n_a, gas, float(w[0]) + h) - gap(a, b, n_a, gas, float(w[0]) - h)) / (2 * h)
    assert abs(float(slope[0]) - central) < 1e-6 * abs(central)


def test_root_clipped_to_the_interval():
    """N_crit beyond the interval: w = 1; N_a past N_crit already: w = 0."""
    a, b, n_a, gas = interval(3.0)
    assert float(_real_root(a, b, n_a, N_CRIT, gas)[0][0]) == 1.0
    a, b, n_a, gas = interval(-0.5)
    assert float(_real_root(a, b, n_a, N_CRIT, gas)[0][0]) == 0.0
