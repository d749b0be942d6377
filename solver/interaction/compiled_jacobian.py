"""The complex-step Jacobian of the coupled solution's residual, compiled (numba).

The same arithmetic as the vectorised numpy evaluation it replaces (solver.interaction.newton:
the closures of every station in 5 copies, copy q < 4 with the station's variable q perturbed by
i STEP and copy 4 unperturbed, then the rows with either their own or their upstream station's
closures perturbed), but station by station in compiled loops: that evaluation made about a
thousand numpy calls on arrays of 5 x 191 numbers per Newton step, and their overhead, not the
arithmetic, was its time (alpha 4 NACA 0012: 3.3-3.6 ms of a 6-7 ms step, measured).

Nothing is written twice: the closures (solver.boundary_layer.closures, stations.closures), the
edge state (edge.edge_state), the envelope rates (transition.en) and the interval equations
(boundary_layer.interval) are compiled from their own source, which is written for floats and
arrays alike through closures/select.py; here select's functions get numba implementations for
one number (real or complex): where/maximum/minimum choose by real parts, exp/log/sqrt/tanh are
cmath's or math's. The rows of the transition intervals (a root for the transition point per
interval, equations.transition_rows) stay with numpy, on the copies of their two stations only.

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
from solver.euler.compiled import compiled, drop_stale_caches

from . import stations
from .equations import DLCON, HIEMENZ_HK, Frozen, transition_rows
from .stations import LAMINAR, TURBULENT, WAKE, Stations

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
                  interval._upwind, interval.momentum_energy, interval.shear_lag):
    register_jitable(_function)

Edge = namedtuple("Edge", ["xi"])
Point = namedtuple("Point", ("edge", "xi") + FIELDS)
"""One station copy as the interval equations read it (``a.edge.xi``, ``a.theta``, ...)."""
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


@compiled
def _rows(values, xi, kind, previous, first, w0, lo, up, n_crit, te_gap, step, own_copies, upstream_copies,
          residual, own, upstream):
    """Fill residual (N, 3) and its derivatives by the own (N, 3, 4) and the upstream station's
    (c3, theta, delta*, ue) (N, 3, 4) from the closure copies ``values`` (_closure_copies), for the
    similarity stations (``first``), the junction row w0 (whose derivatives the caller takes by
    hand) and every interval but the transition intervals (equations.station_rows; skipped here)."""
    n = kind.size
    similarity = complex(1.0)
    for i in range(n):
        p = previous[i]
        if p >= 0 and kind[i] == TURBULENT and kind[p] == LAMINAR:
            continue
        if p < 0 and i != first[0] and i != first[1] and i != w0:
            continue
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
    lay, kind = frozen.layout, frozen.kind
    xi = np.ascontiguousarray(frozen.xi, dtype=float)
    gas = frozen.gas
    values = _closure_copies(xi, *(np.ascontiguousarray(v, dtype=float) for v in (c3, theta, dstar, ue_c)),
                             kind.astype(np.int64), step, gas.gamma, *gas.constants)
    n = kind.size
    residual, own, upstream = np.zeros((n, 3)), np.zeros((n, 3, 4)), np.zeros((n, 3, 4))
    lo, up = lay.trailing_edges
    previous = lay.previous.astype(np.int64)
    _rows(values, xi, kind.astype(np.int64), previous, lay.first.astype(np.int64), lay.wake_start, lo, up,
          frozen.n_crit, frozen.te_gap, step, np.array(OWN_COPIES), np.array(UPSTREAM_COPIES), residual, own, upstream)
    rows = np.flatnonzero(previous >= 0)
    i_tr = rows[(kind[rows] == TURBULENT) & (kind[previous[rows]] == LAMINAR)]
    if i_tr.size:
        p_tr = previous[i_tr]

        def copies(order, index):
            fields = values[np.array(order)][:, index, :]
            return Stations(xi=xi[index], **{name: fields[..., k] for k, name in enumerate(FIELDS)})
        a, b = copies(UPSTREAM_COPIES, p_tr), copies(OWN_COPIES, i_tr)
        at_te = (i_tr == lo) | (i_tr == up)
        r = np.stack(transition_rows(frozen, a, b, at_te), axis=-1)       # (8, K, 3)
        residual[i_tr] = r[0].real
        d = r.imag / step
        own[i_tr], upstream[i_tr] = d[:4].transpose(1, 2, 0), d[4:].transpose(1, 2, 0)
    return residual, own, upstream
