"""Subsonic outlet: static pressure p2 fixed; entropy, tangential velocity and the Riemann
invariant R+ = un + 2a/(gamma-1) (n outward) taken from inside:
rho_b = rho (p2/p)^(1/gamma), a_b = sqrt(gamma p2/rho_b), un_b = R+ - 2 a_b/(gamma-1).
Reverse flow at the outlet is not treated specially (place the outlet downstream of the wakes).
"""

from __future__ import annotations

import numpy as np

from ..state import sound_speed
from . import BCS


@BCS.register("subsonic_outlet")
def subsonic_outlet(q_in, normal, data):
    g = data.gamma
    k = 2.0 / (g - 1.0)
    un = q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1]
    riemann = un + k * sound_speed(q_in, g)
    pressure = np.full(len(q_in), data.exit_pressure)
    rho = q_in[:, 0] * (pressure / q_in[:, 3]) ** (1.0 / g)
    un_b = riemann - k * np.sqrt(g * pressure / rho)
    du = (un_b - un)[:, None] * normal
    return np.stack([rho, q_in[:, 1] + du[:, 0], q_in[:, 2] + du[:, 1], pressure], axis=1)
