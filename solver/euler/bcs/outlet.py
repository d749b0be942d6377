"""Subsonic outlets (the axial Mach number at the outlet below 1): one condition fixed, the
static pressure; entropy, tangential velocity and the Riemann invariant R+ = un + 2a/(gamma-1)
(n outward) taken from inside:
rho_b = rho (p_b/p)^(1/gamma), a_b = sqrt(gamma p_b/rho_b), un_b = R+ - 2 a_b/(gamma-1).

``subsonic_outlet``: p_b = p2 on every face. A pitchwise-uniform pressure reflects the waves
that reach the outlet, which is harmless where they have decayed (subsonic exits, outlet 1.5
axial chords downstream) but not for the trailing-edge shocks of a transonic exit.

``mean_pressure_outlet``: only the mass-averaged pressure is fixed,
p_b,i = p2 + (p_i - <p>),  <p> = sum(m_i p_i) / sum(m_i),  m_i = rho_i un_i |f_i|
from the inside states: the pitchwise variation of pressure leaves with the flow (a shock or an
expansion crosses the outlet without a reflected wave of the same pitchwise shape), and the
mean level, the one condition the subsonic axial outflow needs, is p2. This is the
"average-pressure" outlet of turbomachinery codes, the zeroth (pitch-averaged) Fourier mode of
Giles' steady non-reflecting condition (Giles, AIAA J. 28(12), 1990) with the others
extrapolated. The deviation p_i - <p> is computed by ``MeanPressureOutlet.face_data`` from the state
of the residual evaluation and passed in ``BoundaryData.exit_pressure`` as one pressure per
face; the Jacobian freezes it (dp_b/dq = 0 as for the uniform outlet), the residual does not.
Reverse flow at the outlet is not treated specially (place the outlet downstream of the wakes).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..state import sound_speed
from . import BCS


@BCS.register("subsonic_outlet")
def subsonic_outlet(q_in, normal, data):
    g = data.gamma
    k = 2.0 / (g - 1.0)
    un = q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1]
    riemann = un + k * sound_speed(q_in, g)
    pressure = np.broadcast_to(data.exit_pressure, len(q_in))
    rho = q_in[:, 0] * (pressure / q_in[:, 3]) ** (1.0 / g)
    un_b = riemann - k * np.sqrt(g * pressure / rho)
    du = (un_b - un)[:, None] * normal
    return np.stack([rho, q_in[:, 1] + du[:, 0], q_in[:, 2] + du[:, 1], pressure], axis=1)


class MeanPressureOutlet:
    """The uniform outlet's face state with per-face targets from ``face_data`` (see above)."""

    def __call__(self, q_in, normal, data):
        return subsonic_outlet(q_in, normal, data)

    @staticmethod
    def face_data(q_in, normal, length, data):
        """``data`` with exit_pressure the per-face p2 + (p_i - <p>), <p> mass-averaged."""
        mass = q_in[:, 0] * np.abs(q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1]) * length
        deviation = q_in[:, 3] - mass @ q_in[:, 3] / mass.sum()
        return dataclasses.replace(data, exit_pressure=data.exit_pressure + deviation)


BCS.register("mean_pressure_outlet")(MeanPressureOutlet())
