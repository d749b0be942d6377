"""Closure quantities of many stations at once (arrays, complex for complex-step derivatives).

The same closures as the one-way march (solver.boundary_layer.closures; station.py there), for
laminar, turbulent and wake stations. A wake station (XFOIL BLVAR, ITYP = 3) has Cf = 0,
Hk >= 1.00005, the slip velocity limited to 0.99995, the outer-layer dissipation of the turbulent
closure, at least the laminar wake value 2 * 1.10 (1 - 1/Hk)^2 / (Hk H*_lam Re_theta) (XFOIL
DILW), doubled (two shear layers), and the G-beta locus without the wall term.
"""

from __future__ import annotations

from solver.boundary_layer.closures import compressible, laminar, turbulent
from solver.boundary_layer.closures.select import maximum, minimum, real, where
from solver.boundary_layer.edge import EdgeGas

LAMINAR, TURBULENT, WAKE = 0, 1, 2
HK_MIN = 1.05
HK_MIN_WAKE = 1.00005


class Stations:
    """Station quantities by name, as the interval equations (solver.boundary_layer.interval)
    read them: theta, hk, ue, s, h, msq, rt, hs, hc, cf, di, us, cq, delta, delta_star, and
    edge.xi (the stations themselves). The stations are the last axis of each array; leading axes
    (the complex-step copies of solver.interaction.newton) broadcast."""

    def __init__(self, **values):
        self.__dict__.update(values)

    @property
    def edge(self):
        return self

    def take(self, index) -> Stations:
        return Stations(**{k: v[..., index] for k, v in self.__dict__.items()})


def evaluate(xi, theta, delta_star, ue, s, kind, gas: EdgeGas) -> Stations:
    """All closure quantities; kind per station: LAMINAR, TURBULENT or WAKE (the last axis of the
    state arrays, which may have leading axes)."""
    msq, re_u = gas.state(ue)
    values = closures(theta, delta_star, ue, s, msq, re_u, kind == WAKE, kind == LAMINAR, gas.gamma)
    return Stations(xi=xi, theta=theta, ue=ue, s=s, msq=msq, delta_star=delta_star, **dict(zip(CLOSURE_FIELDS, values)))


CLOSURE_FIELDS = ("hk", "h", "rt", "hs", "hc", "cf", "di", "us", "cq", "delta")
"""What closures() returns, in order."""


def closures(theta, delta_star, ue, s, msq, re_u, wake, lam, gamma: float):
    """CLOSURE_FIELDS of stations (arrays, ``wake`` and ``lam`` boolean masks) or of one station
    (scalars, ``wake`` and ``lam`` bools) at edge state (Me^2, re_u) (EdgeGas.state); written for
    both, and compiled as it is for one station by solver.interaction.compiled_jacobian."""
    rt = re_u * theta
    h = delta_star / theta
    hk = compressible.kinematic_from_shape(h, msq)
    hk = maximum(hk, where(wake, HK_MIN_WAKE, HK_MIN))
    hc = compressible.density_shape(hk, msq)
    hs_l = laminar.kinetic_energy_shape(hk)
    cf_l = laminar.skin_friction_rt(hk) / rt
    di_l = laminar.dissipation_rt(hk) / rt
    hs_t = turbulent.kinetic_energy_shape(hk, rt, msq)
    cf_t = where(wake, 0.0 * hk, turbulent.skin_friction(hk, rt, msq, gamma))
    us_raw = 0.5 * hs_t * (1.0 - (hk - 1.0) / (turbulent.GBCON * h))
    us = where(wake, minimum(us_raw, 0.99995), where(real(us_raw) > 0.95, 0.98 + 0.0 * us_raw, us_raw))
    outer = turbulent.outer_dissipation(hk, rt, hs_t, us, cf_t, s)
    di_wake = 2.0 * maximum(outer, 2.0 * 1.10 * (1.0 - 1.0 / hk) ** 2 / (hk * hs_l * rt))
    di_t = where(wake, di_wake, maximum(outer, di_l))
    cq = turbulent.equilibrium_shear(hk, rt, hs_t, us, h, where(wake, 0.0, turbulent.GCCON))
    delta = turbulent.layer_thickness(theta, hk, delta_star)
    return hk, h, rt, where(lam, hs_l, hs_t), hc, where(lam, cf_l, cf_t), where(lam, di_l, di_t), us, cq, delta


def with_shear(st: Stations, s) -> Stations:
    """Turbulent blade stations ``st`` (evaluated with any S) with S = s: only the dissipation
    depends on S (evaluate)."""
    outer = turbulent.outer_dissipation(st.hk, st.rt, st.hs, st.us, st.cf, s)
    return Stations(**{**st.__dict__, "s": s, "di": maximum(outer, laminar.dissipation_rt(st.hk) / st.rt)})
