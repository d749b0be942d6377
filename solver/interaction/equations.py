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
  p and i (the implicit derivative, transition_fraction), at most W_MAX in a side's last interval. The turbulent layer starts at t with
  S_t = 1.8 exp(-3.3/(Hk_t - 1)) S_eq,t (XFOIL); the rows are the laminar equations p -> t plus
  the turbulent ones t -> i, and the shear lag t -> i;
- wake station 0 joins the trailing edges: theta = theta_l + theta_u, delta* = delta*_l +
  delta*_u + h_te (the trailing-edge gap), S theta = S_l theta_l + S_u theta_u.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.boundary_layer.closures.compressible import kinematic_from_shape
from solver.boundary_layer.closures.select import exp, maximum, minimum, where
from solver.boundary_layer.closures.turbulent import GCCON
from solver.boundary_layer.edge import EdgeGas, edge_state
from solver.boundary_layer.interval import momentum_energy, shear_lag
from solver.boundary_layer.laminar.two_equation import similarity
from solver.boundary_layer.transition.en import envelope_rate, interval_rate
from solver.boundary_layer.turbulent.lag_entrainment import CTRCEX, CTRCON

from .layout import Layout
from .stations import HK_MIN, LAMINAR, TURBULENT, WAKE, Stations, evaluate, with_shear

DLCON = 0.9
"""Wake factor of the lag equation's equilibrium term (XFOIL BLPINI)."""
NEWTON_W = 12
"""Most secant iterations for the transition fraction w (_real_root)."""
W_TOLERANCE = 1e-12
W_MAX = 0.9
"""Largest w of a side's last interval (a layer laminar to, or nearly to, the trailing edge: XFOIL
forces transition there). At w = 1 the trailing-edge station carries the laminar state itself,
Hk 3-4 in the adverse pressure gradient there, near the laminar closures' separation point
(dH*/dHk = 0), and Newton's steps cycled (NACA 4412 Re 3e6 alpha 4, lower side: H_te between 3.0
and 4.1 for 100 iterations); with a turbulent part of a tenth of the interval it converges."""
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


def _at(a: Stations, b: Stations, w, gas: EdgeGas) -> tuple[Stations, Stations]:
    """The states interpolated linearly at fraction w of the intervals a -> b, with the laminar
    and with the turbulent closures (S = 0), in one evaluation."""
    def at(u, v):
        return np.concatenate([u + w * (v - u)] * 2, axis=-1)
    theta = at(a.theta, b.theta)
    n = np.shape(w)[-1]
    kind = np.repeat([LAMINAR, TURBULENT], n)
    both = evaluate(at(a.xi, b.xi), theta, at(a.delta_star, b.delta_star), at(a.ue, b.ue), 0.0 * theta, kind, gas)
    return both.take(slice(0, n)), both.take(slice(n, 2 * n))


def _laminar_at(a: Stations, b: Stations, w, gas: EdgeGas):
    """(Hk, theta, Re_theta) of the laminar state at fraction w of the intervals a -> b (what the
    envelope rate reads, without the rest of the closures)."""
    def at(u, v):
        return u + w * (v - u)
    theta = at(a.theta, b.theta)
    msq, re_u = edge_state(at(a.ue, b.ue), *gas.constants)
    hk = maximum(kinematic_from_shape(at(a.delta_star, b.delta_star) / theta, msq), HK_MIN)
    return hk, theta, re_u * theta


def transition_gap(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas, w, rate_a=None):
    """N_a + A(a, t) w (xi_b - xi_a) - N_crit at t = fraction w of the intervals a -> b (laminar
    closures at the interpolated state, A the interval rate of XFOIL's AXSET with N_t = N_crit):
    0 at the transition point (XFOIL TRCHEK2). rate_a: the envelope rate at a, if known."""
    hk, theta, rt = _laminar_at(a, b, w, gas)
    if rate_a is None:
        rate_a = envelope_rate(a.hk, a.theta, a.rt)
    rate = interval_rate(rate_a, envelope_rate(hk, theta, rt), n_a, n_crit, a.theta, theta, n_crit)
    return n_a + rate * w * (b.xi - a.xi) - n_crit


def _float(v, k: int) -> float:
    """Interval k of the (..., K) values v as a Python float (the real part of the first copy: the
    copies of the complex-step Jacobian share their real parts)."""
    return float(np.real(np.asarray(v)[..., k]).ravel()[0])


def _interval_floats(a: Stations, b: Stations, n_a, rate_a, k: int):
    """Interval k of a -> b in Python floats, for which closures/select.py takes the math-module
    path: (a, b with theta, delta*, ue, xi; N_a; the rate at a)."""
    def at(st):
        return Stations(**{name: _float(getattr(st, name), k) for name in ("theta", "delta_star", "ue", "xi")})
    return at(a), at(b), _float(n_a, k), _float(rate_a, k)


def _real_root(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas, rate_a=None):
    """(w, df/dw) of transition_gap on the real parts: for each interval a secant iteration in
    Python floats from the linear-in-N guess with the interval's end rates (a few hundred float
    operations instead of as many numpy calls; the copies of the complex-step Jacobian share
    their real parts), to W_TOLERANCE in w, clipped to [0, 1]; then df/dw at the roots by complex
    step, in one evaluation. rate_a: the envelope rate at a, if known."""
    ra, rb, na = _real(a), _real(b), np.real(n_a)
    rate_a = envelope_rate(ra.hk, ra.theta, ra.rt) if rate_a is None else np.real(rate_a)
    rate = interval_rate(rate_a, envelope_rate(rb.hk, rb.theta, rb.rt), na, n_crit, ra.theta, rb.theta, n_crit)
    guess = np.clip((n_crit - na) / np.maximum(rate * (rb.xi - ra.xi), 1e-12), 0.0, 1.0)
    slope_guess = np.maximum(rate * (rb.xi - ra.xi), 1e-12)
    w = np.array(guess, dtype=float)
    count = np.shape(w)[-1]
    for k in range(count):
        fa, fb, nk, rk = _interval_floats(ra, rb, na, rate_a, k)
        w_old, slope = _float(guess, k), _float(slope_guess, k)
        f_old = transition_gap(fa, fb, nk, n_crit, gas, w_old, rk)
        w_k = w_old
        for _ in range(NEWTON_W):
            w_k = min(max(w_old - f_old / slope, 0.0), 1.0)
            if abs(w_k - w_old) < W_TOLERANCE:
                break
            f_k = transition_gap(fa, fb, nk, n_crit, gas, w_k, rk)
            if f_k != f_old:
                slope = max((f_k - f_old) / (w_k - w_old), 1e-12)
            w_old, f_old = w_k, f_k
        w[..., k] = w_k
    f = transition_gap(ra, rb, na, n_crit, gas, w + 1j * STEP_W, rate_a)
    return w, np.maximum(f.imag / STEP_W, 1e-12)


def transition_fraction(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas, rate_a=None):
    """w in [0, 1] of the transition points of the intervals a -> b: the root of transition_gap,
    a continuous function of both stations' states. The root on the real parts (_real_root), then
    one Newton step with the (complex) states themselves, which carries the implicit derivative
    dw = -(df/dstate)/(df/dw) into w; w is held at 1 where N_crit is not reached within the
    interval, at 0 where N_a is beyond it already. rate_a: the envelope rate at a, if known."""
    w, slope = _real_root(a, b, n_a, n_crit, gas, rate_a)
    inside = (w > 0.0) & (w < 1.0)
    if not np.iscomplexobj(a.theta) and not np.iscomplexobj(n_a):
        return w
    f = transition_gap(a, b, n_a, n_crit, gas, w, rate_a)
    return np.where(inside, w - (f - np.real(f)) / slope, w + 0j)


def transition_start(a: Stations, b: Stations, n_a, n_crit: float, gas: EdgeGas, at_te, rate_a=None):
    """(w, laminar t, turbulent t) of transition intervals a -> b: t at fraction w
    (transition_fraction; at most W_MAX where b is a trailing edge, ``at_te``), the turbulent layer
    starting with S_t = 1.8 exp(-3.3/(Hk_t - 1)) S_eq,t (XFOIL TRDIF). rate_a: the envelope rate
    at a, if known."""
    w = transition_fraction(a, b, n_a, n_crit, gas, rate_a)
    w = where(at_te, minimum(w, W_MAX), w)
    lam, probe = _at(a, b, w, gas)
    return w, lam, with_shear(probe, CTRCON * exp(-CTRCEX / (probe.hk - 1.0)) * probe.cq)


def with_rates(st: Stations, kind) -> Stations:
    """``st`` with ``rate``: the envelope rate dN/dxi (XFOIL DAMPL) at its laminar stations, 0 at
    the others (the amplification rows read it at laminar stations only). The rate is a function
    of a station alone, so the complex-step Jacobian takes it from the closure copies of each
    station (solver.interaction.newton) instead of evaluating it again at both ends of every
    interval."""
    lam = np.flatnonzero(kind == LAMINAR)
    rate = np.zeros(np.shape(st.theta), dtype=np.result_type(st.hk, st.theta, st.rt))
    rate[..., lam] = envelope_rate(st.hk[..., lam], st.theta[..., lam], st.rt[..., lam])
    return Stations(**st.__dict__, rate=rate)


def residual(frozen: Frozen, c3, theta, dstar, ue):
    """(..., N, 3) residuals (module docstring); complex inputs give complex residuals, leading
    axes of the (..., N) inputs broadcast."""
    st = with_rates(evaluate(frozen.xi, theta, dstar, ue, c3, frozen.kind, frozen.gas), frozen.kind)
    return station_rows(frozen, st, st)


MOMENTUM_FIELDS = ("xi", "ue", "hk", "h", "theta", "msq", "cf", "hs", "hc", "di")
"""What solver.boundary_layer.interval.momentum_energy reads of a station."""
LAG_FIELDS = ("xi", "ue", "hk", "s", "cq", "cf", "rt", "delta", "delta_star", "us")
"""What solver.boundary_layer.interval.shear_lag reads."""


def _joined(parts: list[tuple[Stations, np.ndarray | None]], names, batch) -> Stations:
    """The stations of ``parts`` one after the other (each a Stations and the indices of the
    stations taken from it, None for all), the fields ``names`` each broadcast to the batch axes,
    so that one evaluation of the interval equations serves them all."""
    sizes = [np.shape(st.theta)[-1] if index is None else index.size for st, index in parts]
    ends = np.cumsum(sizes)

    def join(name):
        pieces = [getattr(st, name) if index is None else getattr(st, name)[..., index] for st, index in parts]
        out = np.empty(batch + (int(ends[-1]),), dtype=np.result_type(*pieces))
        for v, end, size in zip(pieces, ends, sizes):
            out[..., end - size:end] = v
        return out
    return Stations(**{name: join(name) for name in names})


def station_rows(frozen: Frozen, own: Stations, upstream: Stations):
    """The residuals of every station (module docstring) with its own closures taken from ``own``
    and those of its upstream station from ``upstream`` (the same stations for the residual
    itself; the complex-step Jacobian perturbs one set or the other, solver.interaction.newton);
    both carry the laminar stations' envelope rates (with_rates). The junction rows read ``own``
    only. c3 is the stations' s. The momentum and energy equations of every other interval and the
    similarity stations are evaluated together, and so are the shear-lag equations; the transition
    intervals' rows are transition_rows'."""
    lay, kind = frozen.layout, frozen.kind
    n = kind.size
    batch = np.broadcast_shapes(np.shape(own.theta), np.shape(upstream.theta))[:-1]
    r = np.zeros(batch + (n, 3), dtype=np.result_type(*(getattr(st, name) for st in (own, upstream)
                                                        for name in ("theta", "delta_star", "ue", "s")), float))
    first = lay.first
    rows = np.flatnonzero(lay.previous >= 0)
    prev = lay.previous[rows]
    tr = (kind[rows] == TURBULENT) & (kind[prev] == LAMINAR)
    laminar = kind[rows] == LAMINAR
    lag = ~laminar & ~tr

    i, p = rows[laminar], prev[laminar]
    rate = interval_rate(upstream.rate[..., p], own.rate[..., i], upstream.s[..., p], own.s[..., i],
                         upstream.theta[..., p], own.theta[..., i], frozen.n_crit)
    r[..., i, 2] = own.s[..., i] - upstream.s[..., p] - rate * (own.xi[..., i] - upstream.xi[..., p])
    r[..., first, 1] = own.hk[..., first] - HIEMENZ_HK
    r[..., first, 2] = own.s[..., first]

    plain = rows[~tr]
    a_parts, b_parts = [(upstream, prev[~tr]), (own, first)], [(own, plain), (own, first)]
    xlog = [np.log(own.xi[..., plain] / upstream.xi[..., prev[~tr]]), np.ones(first.size)]  # ue ~ xi at the similarity stations
    lag_a, lag_b = [(upstream, prev[lag])], [(own, rows[lag])]
    wake = kind[rows[lag]] == WAKE
    lag_factor, wall_term = np.where(wake, DLCON, 1.0), np.where(wake, 0.0, GCCON)
    a, b = _joined(a_parts, MOMENTUM_FIELDS, batch), _joined(b_parts, MOMENTUM_FIELDS, batch)
    similarity = slice(plain.size, plain.size + first.size)
    ulog = np.log(b.ue / a.ue)
    ulog[..., similarity] = 1.0                                             # (XFOIL SIMI)
    xlog = np.concatenate([np.broadcast_to(v, batch + np.shape(v)[-1:]) for v in xlog], axis=-1)
    mom, ke = momentum_energy(a, b, ulog=ulog, xlog=xlog)
    r[..., plain, 0], r[..., plain, 1] = mom[..., :plain.size], ke[..., :plain.size]
    r[..., first, 0] = mom[..., similarity]
    a, b = _joined(lag_a, LAG_FIELDS, batch), _joined(lag_b, LAG_FIELDS, batch)
    r[..., rows[lag], 2] = shear_lag(a, b, lag_factor=lag_factor, wall_term=wall_term)
    i_tr = rows[tr]
    if i_tr.size:
        at_te = (i_tr == lay.trailing_edges[0]) | (i_tr == lay.trailing_edges[1])
        r[..., i_tr, 0], r[..., i_tr, 1], r[..., i_tr, 2] = transition_rows(frozen, upstream.take(prev[tr]),
                                                                            own.take(i_tr), at_te)

    w0 = lay.wake_start
    lo, up = lay.trailing_edges
    theta, dstar, c3 = own.theta, own.delta_star, own.s
    r[..., w0, 0] = theta[..., w0] - theta[..., lo] - theta[..., up]
    r[..., w0, 1] = dstar[..., w0] - dstar[..., lo] - dstar[..., up] - frozen.te_gap
    r[..., w0, 2] = (c3[..., w0] * (theta[..., lo] + theta[..., up]) - c3[..., lo] * theta[..., lo]
                     - c3[..., up] * theta[..., up])
    return r


def transition_rows(frozen: Frozen, a: Stations, b: Stations, at_te):
    """(momentum, energy, shear lag) residuals of the transition intervals a -> b (module
    docstring): the laminar equations a -> t plus the turbulent ones t -> b, and the shear lag
    t -> b, t at the transition point (transition_start; ``at_te``: b is a trailing edge). a and b
    carry the envelope rates (with_rates)."""
    _, t_lam, t_turb = transition_start(a, b, a.s, frozen.n_crit, frozen.gas, at_te, a.rate)
    batch = np.broadcast_shapes(np.shape(a.theta), np.shape(b.theta))[:-1]
    first, second = _joined([(a, None), (t_turb, None)], MOMENTUM_FIELDS, batch), _joined([(t_lam, None), (b, None)],
                                                                                          MOMENTUM_FIELDS, batch)
    k = np.shape(at_te)[-1]
    xlog = np.concatenate([np.broadcast_to(v, batch + (k,)) for v in (np.log(t_lam.xi / a.xi), np.log(b.xi / t_turb.xi))],
                          axis=-1)
    mom, ke = momentum_energy(first, second, ulog=np.log(second.ue / first.ue), xlog=xlog)
    shear = shear_lag(t_turb, b, lag_factor=1.0, wall_term=GCCON)
    return mom[..., :k] + mom[..., k:], ke[..., :k] + ke[..., k:], shear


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
