"""The complex-step Jacobian of the coupled solution's residual, compiled (numba).

The same arithmetic as the vectorised numpy evaluation it replaces (solver.interaction.newton:
the closures of every station in 5 copies, copy q < 4 with the station's variable q perturbed by
i STEP and copy 4 unperturbed, then the rows with either their own or their upstream station's
closures perturbed), but station by station in compiled loops. That evaluation made about a
thousand numpy calls on arrays of 5 x 191 numbers per Newton step (alpha 4 NACA 0012: 3.3-3.6 ms
of a 6-7 ms step); compiled, the Jacobian takes 1.2 ms (CPU, load 12-18, measured): the closures
about as long as numpy's (0.7 ms, mostly complex powers: their arithmetic), the rows and the
transition intervals (with the envelope rates) about 0.4 instead of 2.1 ms (numpy's call overhead).

The formulas are not written twice: the closures (solver.boundary_layer.closures, stations.closures), the
edge state (edge.edge_state), the envelope rates (transition.en) and the interval equations
(boundary_layer.interval) are compiled from their own source, which is written for floats and
arrays alike through closures/select.py; here select's functions get numba implementations for
one number (real or complex): where/maximum/minimum choose by real parts, exp/log/sqrt/tanh are
cmath's or math's. The transition intervals' few lines of logic (the secant root on the real parts,
its Newton step with the copies, the interpolated states) are written again here for one interval
(_root, _at, _transition_rows), each naming the numpy function it mirrors.

numba caches the compiled code on disk but checks only this file; the digest of every source it
compiles from (SOURCES) drops that cache when one of them changed (solver.euler.compiled).
"""

from __future__ import annotations

import cmath
import math
from collections import namedtuple
from pathlib import Path

import numpy as np
from numba import types
from numba.extending import overload, register_jitable

from solver.boundary_layer import edge as edge_module
from solver.boundary_layer import interval
from solver.boundary_layer.closures import compressible, laminar, select, turbulent
from solver.boundary_layer.transition import en
from solver.boundary_layer.turbulent.lag_entrainment import CTRCEX, CTRCON
from solver.euler.compiled import compiled, drop_stale_caches

from . import equations, stations
from .equations import DLCON, HIEMENZ_HK, NEWTON_W, STEP_W, W_MAX, W_TOLERANCE, Frozen
from .stations import LAMINAR, TURBULENT, WAKE

SOLVER = Path(__file__).resolve().parents[1]
SOURCES = ("interaction/compiled_jacobian.py", "interaction/stations.py", "interaction/equations.py",
           "boundary_layer/closures/select.py", "boundary_layer/closures/compressible.py",
           "boundary_layer/closures/laminar.py", "boundary_layer/closures/turbulent.py",
           "boundary_layer/edge.py", "boundary_layer/interval.py", "boundary_layer/transition/en.py")
"""The files the kernels below are compiled from (relative to solver/)."""
drop_stale_caches([SOLVER / name for name in SOURCES], [SOLVER / "interaction" / "__pycache__"],
                  "compiled_jacobian.*.nb[ic]", "compiled-jacobian-sources.sha256")

FIELDS = ("theta", "hk", "ue", "s", "h", "msq", "rt", "hs", "hc", "cf", "di", "us", "cq", "delta",
          "delta_star", "rate")
"""The closure quantities of a station copy, in the order of the kernels' arrays (stations.Stations
names; rate: the envelope rate at a laminar station, 0 elsewhere, equations.with_rates)."""
OWN_COPIES = (0, 1, 2, 3, 4, 4, 4, 4)
UPSTREAM_COPIES = (4, 4, 4, 4, 0, 1, 2, 3)
"""The closure copies a row's own and upstream stations read, in each of its 8 evaluations."""


def _complex(numba_type) -> bool:
    return isinstance(numba_type, types.Complex)


@overload(select.where)
def _where(condition, if_true, if_false):
    if _complex(if_true) or _complex(if_false):     # numpy's promotion of the other to complex
        return lambda condition, if_true, if_false: complex(if_true) if condition else complex(if_false)
    return lambda condition, if_true, if_false: float(if_true) if condition else float(if_false)


@overload(select.real)
def _real(x):
    return lambda x: x.real


def _elementary(function, real_version, complex_version):
    @overload(function)
    def _implementation(x):
        if _complex(x):
            return lambda x: complex_version(x)
        return lambda x: real_version(x)


for _name in ("exp", "log", "sqrt", "tanh"):
    _elementary(getattr(select, _name), getattr(math, _name), getattr(cmath, _name))
for _function in (select.maximum, select.minimum, compressible.kinematic_from_shape, compressible.density_shape,
                  laminar.kinetic_energy_shape, laminar.skin_friction_rt, laminar.dissipation_rt,
                  turbulent.kinetic_energy_shape, turbulent.skin_friction, turbulent.outer_dissipation,
                  turbulent.equilibrium_shear, turbulent.layer_thickness, stations.closures, edge_module.edge_state,
                  en._ramp, en.critical_log_re_theta, en._attached, en.envelope_rate, en.interval_rate,
                  interval._upwind, interval.momentum_energy, interval.shear_lag, equations._laminar_at,
                  equations.transition_gap):
    register_jitable(_function)

Edge = namedtuple("Edge", ["xi"])
Point = namedtuple("Point", ("edge", "xi") + FIELDS)
"""One station copy as the interval equations read it (``a.edge.xi``, ``a.theta``, ...)."""
Gas = namedtuple("Gas", ["constants"])
"""The edge gas as equations.transition_gap reads it (EdgeGas.constants)."""
_IMAG = complex(0.0, 1.0)


@compiled
def _closure_copies(xi, c3, theta, dstar, ue, kind, step, gamma, q2, gm1h, t2, t0, reynolds, inv_gm1):
    """(5, N, len(FIELDS)) closure quantities of every station in 5 copies, copy q < 4 with variable
    q of (c3, theta, delta*, ue) perturbed by i step (module docstring)."""
    n = theta.size
    out = np.zeros((5, n, len(FIELDS)), dtype=np.complex128)
    for q in range(5):
        for i in range(n):
            s = c3[i] + _IMAG * (step if q == 0 else 0.0)
            th = theta[i] + _IMAG * (step if q == 1 else 0.0)
            ds = dstar[i] + _IMAG * (step if q == 2 else 0.0)
            u = ue[i] + _IMAG * (step if q == 3 else 0.0)
            msq, re_u = edge_module.edge_state(u, q2, gm1h, t2, t0, reynolds, inv_gm1)
            lam = kind[i] == LAMINAR
            hk, h, rt, hs, hc, cf, di, us, cq, delta = stations.closures(th, ds, u, s, msq, re_u, kind[i] == WAKE,
                                                                         lam, gamma)
            rate = en.envelope_rate(hk, th, rt) if lam else 0.0 * th
            row = out[q, i]
            row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7] = th, hk, u, s, h, msq, rt, hs
            row[8], row[9], row[10], row[11], row[12], row[13], row[14], row[15] = hc, cf, di, us, cq, delta, ds, rate
    return out


@register_jitable
def _point(values, copy, i, xi):
    v = values[copy, i]
    return Point(Edge(xi[i]), xi[i], v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11],
                 v[12], v[13], v[14], v[15])


@register_jitable
def _real_point(values, copy, i, xi):
    """The real parts of one station copy (a Point of floats)."""
    v = values[copy, i]
    return Point(Edge(xi[i]), xi[i], v[0].real, v[1].real, v[2].real, v[3].real, v[4].real, v[5].real, v[6].real,
                 v[7].real, v[8].real, v[9].real, v[10].real, v[11].real, v[12].real, v[13].real, v[14].real,
                 v[15].real)


@register_jitable
def _root(a, b, n_crit, gas):
    """w of the transition point on the real parts a, b of an interval (equations._real_root for one
    interval: the secant iteration from the linear-in-N guess)."""
    rate = en.interval_rate(a.rate, en.envelope_rate(b.hk, b.theta, b.rt), a.s, n_crit, a.theta, b.theta, n_crit)
    slope = max(rate * (b.xi - a.xi), 1e-12)
    w_old = min(max((n_crit - a.s) / slope, 0.0), 1.0)
    f_old = equations.transition_gap(a, b, a.s, n_crit, gas, w_old, a.rate)
    w_k = w_old
    for _ in range(NEWTON_W):
        w_k = min(max(w_old - f_old / slope, 0.0), 1.0)
        if abs(w_k - w_old) < W_TOLERANCE:
            break
        f_k = equations.transition_gap(a, b, a.s, n_crit, gas, w_k, a.rate)
        if f_k != f_old:
            slope = max((f_k - f_old) / (w_k - w_old), 1e-12)
        w_old, f_old = w_k, f_k
    return w_k


@register_jitable
def _at(a, b, w, lam, gamma, gas):
    """The state at fraction w of the interval a -> b with the laminar (``lam``) or the turbulent
    closures and S = 0 (equations._at for one interval)."""
    theta = a.theta + w * (b.theta - a.theta)
    xi = a.xi + w * (b.xi - a.xi)
    dstar = a.delta_star + w * (b.delta_star - a.delta_star)
    ue = a.ue + w * (b.ue - a.ue)
    s = 0.0 * theta
    c = gas.constants
    msq, re_u = edge_module.edge_state(ue, c[0], c[1], c[2], c[3], c[4], c[5])
    hk, h, rt, hs, hc, cf, di, us, cq, delta = stations.closures(theta, dstar, ue, s, msq, re_u, False, lam, gamma)
    return Point(Edge(xi), xi, theta, hk, ue, s, h, msq, rt, hs, hc, cf, di, us, cq, delta, dstar, 0.0 * theta)


@register_jitable
def _transition_rows(a, b, w, slope, at_te, n_crit, gamma, gas):
    """(momentum, energy, shear lag) of the transition interval a -> b of one copy, given the root
    w on the real parts and df/dw there (equations.transition_rows for one interval)."""
    f = equations.transition_gap(a, b, a.s, n_crit, gas, w, a.rate)    # one Newton step: w's derivatives
    wc = complex(w) - _IMAG * (f.imag / slope) if 0.0 < w < 1.0 else complex(w)
    if at_te:
        wc = select.minimum(wc, W_MAX)
    lam, probe = _at(a, b, wc, True, gamma, gas), _at(a, b, wc, False, gamma, gas)
    s_t = CTRCON * select.exp(-CTRCEX / (probe.hk - 1.0)) * probe.cq
    di = select.maximum(turbulent.outer_dissipation(probe.hk, probe.rt, probe.hs, probe.us, probe.cf, s_t),
                        laminar.dissipation_rt(probe.hk) / probe.rt)
    turb = Point(probe.edge, probe.xi, probe.theta, probe.hk, probe.ue, s_t, probe.h, probe.msq, probe.rt, probe.hs,
                 probe.hc, probe.cf, di, probe.us, probe.cq, probe.delta, probe.delta_star, probe.rate)
    mom_l, ke_l = interval.momentum_energy(a, lam, select.log(lam.ue / a.ue), select.log(lam.xi / a.xi))
    mom_t, ke_t = interval.momentum_energy(turb, b, select.log(b.ue / turb.ue), select.log(b.xi / turb.xi))
    return mom_l + mom_t, ke_l + ke_t, interval.shear_lag(turb, b, 1.0, turbulent.GCCON)


@compiled
def _rows(values, xi, kind, previous, first, w0, lo, up, n_crit, te_gap, gamma, gas, step, own_copies,
          upstream_copies, residual, own, upstream):
    """Fill residual (N, 3) and its derivatives by the own (N, 3, 4) and the upstream station's
    (c3, theta, delta*, ue) (N, 3, 4) from the closure copies ``values`` (_closure_copies):
    equations.station_rows, the junction row w0 included (whose derivatives the caller takes by
    hand), in 8 copies (OWN_COPIES, UPSTREAM_COPIES)."""
    n = kind.size
    similarity = complex(1.0)
    for i in range(n):
        p = previous[i]
        transition = p >= 0 and kind[i] == TURBULENT and kind[p] == LAMINAR
        w = 0.0
        if transition:
            w = _root(_real_point(values, upstream_copies[0], p, xi), _real_point(values, own_copies[0], i, xi),
                      n_crit, gas)
        for c in range(8):
            b = _point(values, own_copies[c], i, xi)
            if i == w0:
                tl, tu = _point(values, own_copies[c], lo, xi), _point(values, own_copies[c], up, xi)
                r0 = b.theta - tl.theta - tu.theta
                r1 = b.delta_star - tl.delta_star - tu.delta_star - te_gap
                r2 = b.s * (tl.theta + tu.theta) - tl.s * tl.theta - tu.s * tu.theta
            elif p < 0:
                r0 = interval.momentum_energy(b, b, similarity, 1.0)[0]
                r1 = b.hk - HIEMENZ_HK
                r2 = b.s
            elif transition:
                ra, rb = _real_point(values, upstream_copies[c], p, xi), _real_point(values, own_copies[c], i, xi)
                f = equations.transition_gap(ra, rb, ra.s, n_crit, gas, w + _IMAG * STEP_W, ra.rate)
                slope = max(f.imag / STEP_W, 1e-12)
                r0, r1, r2 = _transition_rows(_point(values, upstream_copies[c], p, xi), b, w, slope, i == lo or i == up,
                                              n_crit, gamma, gas)
            else:
                a = _point(values, upstream_copies[c], p, xi)
                r0, r1 = interval.momentum_energy(a, b, select.log(b.ue / a.ue), math.log(xi[i] / xi[p]))
                if kind[i] == LAMINAR:
                    rate = en.interval_rate(a.rate, b.rate, a.s, b.s, a.theta, b.theta, n_crit)
                    r2 = b.s - a.s - rate * (xi[i] - xi[p])
                elif kind[i] == WAKE:
                    r2 = interval.shear_lag(a, b, DLCON, 0.0)
                else:
                    r2 = interval.shear_lag(a, b, 1.0, turbulent.GCCON)
            if c == 0:
                residual[i, 0], residual[i, 1], residual[i, 2] = r0.real, r1.real, r2.real
            target = own if c < 4 else upstream
            target[i, 0, c % 4], target[i, 1, c % 4], target[i, 2, c % 4] = r0.imag / step, r1.imag / step, r2.imag / step


def jacobian(frozen: Frozen, c3, theta, dstar, ue_c, step: float):
    """(R (N, 3), dR/d(own station) (N, 3, 4), dR/d(upstream station) (N, 3, 4)) by complex step of
    size ``step`` (module docstring; solver.interaction.newton.Coupling.jacobian)."""
    lay, kind = frozen.layout, frozen.kind.astype(np.int64)
    xi = np.ascontiguousarray(frozen.xi, dtype=float)
    gas = frozen.gas
    values = _closure_copies(xi, *(np.ascontiguousarray(v, dtype=float) for v in (c3, theta, dstar, ue_c)), kind, step,
                             gas.gamma, *gas.constants)
    n = kind.size
    residual, own, upstream = np.zeros((n, 3)), np.zeros((n, 3, 4)), np.zeros((n, 3, 4))
    lo, up = lay.trailing_edges
    _rows(values, xi, kind, lay.previous.astype(np.int64), lay.first.astype(np.int64), lay.wake_start, lo, up,
          frozen.n_crit, frozen.te_gap, gas.gamma, Gas(gas.constants), step, np.array(OWN_COPIES),
          np.array(UPSTREAM_COPIES), residual, own, upstream)
    return residual, own, upstream
