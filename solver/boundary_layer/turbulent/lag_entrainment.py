"""Lag-entrainment turbulent closure: momentum, kinetic-energy shape parameter and shear-lag
equations (interval.py) with the Drela & Giles (1987) / XFOIL turbulent closures.

The lag equation is Green, Gibson & Maskell's (1977, ARC R&M 3791) rate equation for the
maximum shear stress, in the form of Drela & Giles (1987, eq. 30) with the XFOIL 6.99 constants
(SCCON = 5.6, G-beta locus A = 6.7, B = 0.75, wall term 18/Re_theta).
Start at transition (XFOIL TRDIF): Ctau^(1/2) = 1.8 exp(-3.3/(Hk-1)) Ctau_eq^(1/2), at the
laminar theta and Hk of the transition point.
Separation: where the direct solution gives Hk > 2.5 (XFOIL's HTMAX, the limit of attached
turbulent flow the direct problem resolves) the station is solved in inverse mode with the
prescribed Hk = max(Hk_a - 0.15 dxi/theta_a, 2.5) (XFOIL MRCHUE): the relaxation towards
reattachment behind a bubble, or the layer held at incipient separation when the inviscid
pressure rise exceeds what it can follow (reported as turbulent separation).
In the transition zone (intermittency g < 1, station.py) the closures are the g-weighted sums of
the laminar and turbulent ones, and so are the direct-mode limit and the inverse-mode slope:
g 2.5 + (1 - g) 3.8 and -0.15 g + 0.03 (1 - g), the laminar method's at g = 0 (two_equation).
With the turbulent limit alone, a layer just past natural transition (g small: nearly laminar,
Hk 2.6-3 in the adverse pressure gradient behind the suction peak) was held at Hk = 2.5 in
inverse mode, reported separated with Cf > 0, and its theta grew far too slowly (NACA 0012, Re
3e6, alpha 0: Hk 2.5 from x 0.50 to 0.73).
"""

from __future__ import annotations

import math

from ..interval import solve_interval
from ..laminar.two_equation import HK_GROWTH as LAMINAR_HK_GROWTH
from ..laminar.two_equation import HK_LIMIT as LAMINAR_HK_LIMIT
from ..registry import TURBULENT
from ..station import EdgePoint, Station, evaluate

HK_LIMIT = 2.5
"""Direct-mode limit of Hk in turbulent flow (XFOIL MRCHUE HTMAX)."""
HK_DECAY = 0.15
"""-dHk/d(xi/theta) prescribed in separated turbulent flow (XFOIL MRCHUE)."""
CTRCON, CTRCEX = 1.8, 3.3
"""Initial shear stress at transition (XFOIL BLPINI)."""


@TURBULENT.register("lag_entrainment")
class LagEntrainment:
    name = "lag_entrainment"

    def start(self, t: Station, gas, intermittency: float) -> Station:
        probe = evaluate(t.edge, t.theta, t.hk, t.ue, 0.01, gas, turbulent_flow=True, intermittency=intermittency,
                         inverse=t.inverse)
        s = CTRCON * math.exp(-CTRCEX / (probe.hk - 1.0)) * probe.cq
        return evaluate(t.edge, t.theta, t.hk, t.ue, s, gas, turbulent_flow=True, intermittency=intermittency,
                        inverse=t.inverse)

    def step(self, a: Station, edge: EdgePoint, gas, intermittency: float, max_iter: int) -> Station:
        b = solve_interval(a, edge, gas, turbulent_flow=True, intermittency=intermittency, max_iter=max_iter)
        limit = direct_limit(intermittency)
        if b.converged and b.hk <= limit:
            return b
        target = max(a.hk + inverse_slope(intermittency) * (edge.xi - a.edge.xi) / a.theta, limit)
        return solve_interval(a, edge, gas, turbulent_flow=True, intermittency=intermittency, hk_target=target,
                              max_iter=max_iter)


def direct_limit(intermittency: float) -> float:
    """Largest Hk solved in direct mode: HK_LIMIT in turbulent flow, the laminar method's limit at
    intermittency 0, linear in between like the closures themselves (station.py)."""
    g = intermittency
    return g * HK_LIMIT + (1.0 - g) * LAMINAR_HK_LIMIT


def inverse_slope(intermittency: float) -> float:
    """dHk/d(xi/theta) prescribed in inverse mode: -HK_DECAY turbulent, the laminar +HK_GROWTH at
    intermittency 0, linear in between."""
    g = intermittency
    return -g * HK_DECAY + (1.0 - g) * LAMINAR_HK_GROWTH
