"""Conservative and primitive variables of the 2D Euler equations (perfect gas).

Conservative U = (rho, rho u, rho v, E), E = p/(gamma-1) + rho (u^2+v^2)/2;
primitive q = (rho, u, v, p). Arrays have shape (n, 4). Inside the solver all quantities are
non-dimensional: rho by rho01 = p01/(R T01), p by p01, velocities by sqrt(R T01), so that the
inlet total state is p0 = 1, T0 = 1 (R = 1) and a0^2 = gamma.
"""

from __future__ import annotations

import numpy as np


def to_conservative(q: np.ndarray, gamma: float) -> np.ndarray:
    """U from q (shape (n, 4))."""
    rho, u, v, p = q.T
    return np.stack(
        [rho, rho * u, rho * v, p / (gamma - 1.0) + 0.5 * rho * (u * u + v * v)], axis=1
    )


def to_primitive(U: np.ndarray, gamma: float) -> np.ndarray:
    """q from U (shape (n, 4))."""
    rho = U[:, 0]
    u = U[:, 1] / rho
    v = U[:, 2] / rho
    p = (gamma - 1.0) * (U[:, 3] - 0.5 * rho * (u * u + v * v))
    return np.stack([rho, u, v, p], axis=1)


def sound_speed(q: np.ndarray, gamma: float) -> np.ndarray:
    """a = sqrt(gamma p / rho)."""
    return np.sqrt(gamma * q[:, 3] / q[:, 0])


def physical_flux(q: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
    """Normal flux F.n = (rho un, rho u un + p nx, rho v un + p ny, (E + p) un), n unit."""
    rho, u, v, p = q.T
    un = u * normal[:, 0] + v * normal[:, 1]
    energy = p / (gamma - 1.0) + 0.5 * rho * (u * u + v * v)
    mass = rho * un
    return np.stack(
        [mass, mass * u + p * normal[:, 0], mass * v + p * normal[:, 1], (energy + p) * un],
        axis=1,
    )
