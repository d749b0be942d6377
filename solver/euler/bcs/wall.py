"""Slip (inviscid) wall: q_b = (rho, V - (V.n) n, p) from the state reconstructed to the wall
face, so F(q_b).n = (0, p n, 0): no mass or energy flux, the wall pressure acts on momentum."""

from __future__ import annotations

import numpy as np

from . import BCS


@BCS.register("slip_wall")
def slip_wall(q_in, normal, data):
    un = q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1]
    return np.stack(
        [q_in[:, 0], q_in[:, 1] - un * normal[:, 0], q_in[:, 2] - un * normal[:, 1], q_in[:, 3]],
        axis=1,
    )
