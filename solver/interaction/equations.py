"""The discrete boundary-layer equations of every station, three per station, as one residual.

Unknowns per station (XFOIL's): c3 (the amplification exponent N in laminar flow, S = Ctau^(1/2)
in turbulent flow and the wake), theta and the mass defect m = ue delta*; ue = ue_inv + D m
(solver.interaction.layout) and delta* = m / ue. The residual is written in (c3, theta, delta*,
ue) and differentiated by complex step; the chain rule to m is in solver.interaction.newton.

Rows of station i, upstream station p = previous[i] (solver.boundary_layer.interval gives the
interval equations, logarithmic differences, source terms integrated in ln(xi)):
- first station of a side (similarity, XFOIL SIMI): the momentum equation of the interval
  a = b with ln(ue_b/ue_a) = ln(xi_b/xi_a) = 1 (ue ~ xi behind the stagnation point), Hk of the
  closures' similarity solution for ue ~ xi (the energy equation has a second, separated root
  there that Newton can fall into), and N = 0;
- laminar: momentum, energy, and the amplification equation N_i - N_p = A (xi_i - xi_p), A the
  interval rate of XFOIL's AXSET (the RMS of the envelope rates at the two ends, XFOIL's default
  DAMPL, plus a small term that keeps dN/dxi > 0 near N_crit; solver.boundary_layer.transition.en);
- turbulent, and wake: momentum, energy, shear lag (the wake: Cf = 0, DLCON = 0.9, no wall term
  in the G-beta locus, solver.interaction.stations);
- transition interval (p laminar, i turbulent, XFOIL TRCHEK2 and TRDIF): transition at
  xi_t = xi_p + w (xi_i - xi_p), w the root in [0, 1] of N_p + A(p, t) w (xi_i - xi_p) = N_crit,
  the interval's own amplification equation with the laminar closures at t, where theta, delta*
  and ue are interpolated linearly; w is a continuous, differentiable function of the unknowns of
  p and i (the implicit derivative, transition_fraction). The turbulent layer starts at t with
  S_t = 1.8 exp(-3.3/(Hk_t - 1)) S_eq,t (XFOIL); the rows are the laminar equations p -> t plus
  the turbulent ones t -> i, and the shear lag t -> i;
- wake station 0 joins the trailing edges: theta = theta_l + theta_u, delta* = delta*_l +
  delta*_u + h_te (the trailing-edge gap), S theta = S_l theta_l + S_u theta_u.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.boundary_layer.closures.select import exp
from solver.boundary_layer.edge import EdgeGas
from solver.boundary_layer.interval import momentum_energy, shear_lag
from solver.boundary_layer.laminar.two_equation import similarity
from solver.boundary_layer.transition.en import envelope_rate, interval_rate
from solver.boundary_layer.turbulent.lag_entrainment import CTRCEX, CTRCON

from .layout import Layout
from .stations import LAMINAR, TURBULENT, WAKE, Stations, evaluate

DLCON = 0.9
"""Wake factor of the lag equation's equilibrium term (XFOIL BLPINI)."""
NEWTON_W = 12
"""Newton iterations for the transition fraction w (quadratic convergence from w = 0.5)."""
STEP_W = 1e-30
HIEMENZ_HK = similarity(1.0)[0]
"""Hk of the closures' similarity solution ue ~ xi (m = 1), the stagnation-point flow."""


@dataclass(frozen=True, eq=False)
class Frozen:
    """What one Newton iteration holds fixed: the layout, xi, the station kinds, N_crit, the gas,
    the trailing-edge gap."""

    layout: Layout
    xi: np.ndarray
    kind: np.ndarray
    n_crit: float
    gas: EdgeGas
    te_gap: float


def _real(st: Stations) -> Stations:
    return Stations(**{k: np.real(v) for k, v in st.__dict__.items()})


def _at(a: Stations, b: Stations, w, gas: EdgeGas, kind: int) -> Stations:
    """The state interpolated linearly at fraction w of the intervals a -> b, with the closures of
    ``kind``."""
    def at(u, v):
        return u + w * (v - u)
    theta = at(a.theta, b.theta)
    return evaluate(at(a.xi, b.xi), theta, at(a.delta_star, b.delta_star), at(a.ue, b.ue), 0.0 * theta,
                    np.full(np.shape(theta), kind), gas)


def transition_gap(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas, w):
    """N_a + A(a, t) w (xi_b - xi_a) - N_crit at t = fraction w of the intervals a -> b (laminar
    closures at the interpolated state, A the interval rate of XFOIL's AXSET with N_t = N_crit):
    0 at the transition point (XFOIL TRCHEK2)."""
    t = _at(a, b, w, gas, LAMINAR)
    rate = interval_rate(envelope_rate(a.hk, a.theta, a.rt), envelope_rate(t.hk, t.theta, t.rt), n_a, n_crit,
                         a.theta, t.theta, n_crit)
    return n_a + rate * w * (b.xi - a.xi) - n_crit


def transition_fraction(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas):
    """w in [0, 1] of the transition points of the intervals a -> b: the root of transition_gap,
    a continuous function of both stations' states. Newton on the real parts (the derivative in w
    by complex step), then one Newton step with the (complex) states themselves, which carries
    the implicit derivative dw = -(df/dstate)/(df/dw) into w; w is held at 1 where N_crit is not
    reached within the interval, at 0 where N_a is beyond it already."""
    ra, rb, na = _real(a), _real(b), np.real(n_a)
    w = np.full(np.shape(na), 0.5)
    slope = np.ones_like(w)
    for _ in range(NEWTON_W):
        f = transition_gap(ra, rb, na, n_crit, gas, w + 1j * STEP_W)
        slope = np.maximum(f.imag / STEP_W, 1e-12)
        w = np.clip(w - f.real / slope, 0.0, 1.0)
    inside = (w > 0.0) & (w < 1.0)
    if not np.iscomplexobj(a.theta) and not np.iscomplexobj(n_a):
        return w
    f = transition_gap(a, b, n_a, n_crit, gas, w)
    return np.where(inside, w - (f - np.real(f)) / slope, w + 0j)


def transition_start(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas):
    """(w, laminar t, turbulent t) of transition intervals a -> b: t at fraction w
    (transition_fraction), the turbulent layer starting with S_t = 1.8 exp(-3.3/(Hk_t - 1)) S_eq,t
    (XFOIL TRDIF)."""
    w = transition_fraction(a, b, n_a, n_crit, gas)
    lam = _at(a, b, w, gas, LAMINAR)
    probe = _at(a, b, w, gas, TURBULENT)
    s = CTRCON * exp(-CTRCEX / (probe.hk - 1.0)) * probe.cq
    kind = np.full(np.shape(lam.theta), TURBULENT)
    return w, lam, evaluate(probe.xi, probe.theta, probe.delta_star, probe.ue, s, kind, gas)


def residual(frozen: Frozen, c3, theta, dstar, ue):
    """(N, 3) residuals (module docstring); complex inputs give complex residuals."""
    lay, kind = frozen.layout, frozen.kind
    st = evaluate(frozen.xi, theta, dstar, ue, c3, kind, frozen.gas)
    n = theta.shape[0]
    r = np.zeros((n, 3), dtype=np.result_type(theta, dstar, ue, c3, float))
    first = lay.first
    sim = st.take(first)
    r[first, 0], _ = momentum_energy(sim, sim, ulog=1.0, xlog=1.0)
    r[first, 1] = sim.hk - HIEMENZ_HK
    r[first, 2] = c3[first]

    rows = np.flatnonzero(lay.previous >= 0)
    prev = lay.previous[rows]
    a, b = st.take(prev), st.take(rows)
    mom, ke = momentum_energy(a, b)
    wake = kind[rows] == WAKE
    lag = shear_lag(a, b, lag_factor=np.where(wake, DLCON, 1.0), wall_term=np.where(wake, 0.0, 18.0))
    rate = interval_rate(envelope_rate(a.hk, a.theta, a.rt), envelope_rate(b.hk, b.theta, b.rt), c3[prev],
                         c3[rows], a.theta, b.theta, frozen.n_crit)
    ampl = c3[rows] - c3[prev] - rate * (b.xi - a.xi)
    laminar = kind[rows] == LAMINAR
    r[rows, 0], r[rows, 1] = mom, ke
    r[rows, 2] = np.where(laminar, ampl, lag)

    tr = (kind[rows] == TURBULENT) & (kind[prev] == LAMINAR)
    if tr.any():
        i, p = rows[tr], prev[tr]
        a, b = st.take(p), st.take(i)
        _, t_lam, t_turb = transition_start(a, b, c3[p], frozen.n_crit, frozen.gas)
        m1, k1 = momentum_energy(a, t_lam)
        m2, k2 = momentum_energy(t_turb, b)
        r[i, 0], r[i, 1], r[i, 2] = m1 + m2, k1 + k2, shear_lag(t_turb, b)

    w0 = lay.wake_start
    lo, up = lay.trailing_edges
    r[w0, 0] = theta[w0] - theta[lo] - theta[up]
    r[w0, 1] = dstar[w0] - dstar[lo] - dstar[up] - frozen.te_gap
    r[w0, 2] = c3[w0] * (theta[lo] + theta[up]) - c3[lo] * theta[lo] - c3[up] * theta[up]
    return r


def junction_derivatives(frozen: Frozen, c3, theta):
    """d(rows of wake station 0)/d(c3, theta, delta*) of the stations (w0, lower TE, upper TE):
    (3 rows, 3 stations, 3 variables)."""
    lay = frozen.layout
    w0 = lay.wake_start
    lo, up = lay.trailing_edges
    d = np.zeros((3, 3, 3))
    d[0, :, 1] = (1.0, -1.0, -1.0)
    d[1, :, 2] = (1.0, -1.0, -1.0)
    d[2, 0, 0] = theta[lo] + theta[up]
    d[2, 1, 0], d[2, 2, 0] = -theta[lo], -theta[up]
    d[2, 1, 1], d[2, 2, 1] = c3[w0] - c3[lo], c3[w0] - c3[up]
    return (w0, lo, up), d
