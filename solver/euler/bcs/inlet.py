"""Subsonic inlet: total pressure, total temperature and flow angle fixed; the Riemann invariant
R+ = un + 2a/(gamma-1) (n outward, travelling upstream) taken from inside.

With k = 2/(gamma-1), c = d.n (d the fixed flow direction) and a^2 + V^2/k = a0^2, R+ = c V + k a
gives (c^2 + k) V^2 - 2 c R+ V + R+^2 - k^2 a0^2 = 0; the positive root is V. Then
T/T0 = a^2/a0^2, p/p0 = (T/T0)^(gamma/(gamma-1)), rho = p/(R T).
"""

from __future__ import annotations

import numpy as np

from ..state import sound_speed
from . import BCS


@BCS.register("subsonic_inlet")
def subsonic_inlet(q_in, normal, data):
    g = data.gamma
    k = 2.0 / (g - 1.0)
    a0_sq = g  # R T0 = 1
    d = data.inlet_direction
    un = q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1]
    riemann = un + k * sound_speed(q_in, g)
    c = d[0] * normal[:, 0] + d[1] * normal[:, 1]
    disc = k * ((c * c + k) * k * a0_sq - riemann**2)
    speed = (c * riemann + np.sqrt(np.maximum(disc, 0.0))) / (c * c + k)
    speed = np.clip(speed, 0.0, np.sqrt(k * a0_sq) * 0.999)
    temperature = (a0_sq - speed**2 / k) / g
    pressure = temperature ** (g / (g - 1.0))
    return np.stack([pressure / temperature, speed * d[0], speed * d[1], pressure], axis=1)
