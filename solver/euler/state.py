"""Conservative and primitive variables of the 2D Euler equations (perfect gas).

Conservative U = (rho, rho u, rho v, E), E = p/(gamma-1) + rho (u^2+v^2)/2;
primitive q = (rho, u, v, p). Arrays have shape (n, 4). Inside the solver all quantities are
non-dimensional: rho by rho01 = p01/(R T01), p by p01, velocities by sqrt(R T01), so that the
inlet total state is p0 = 1, T0 = 1 (R = 1) and a0^2 = gamma.

The per-state functions (``total_energy``, ``primitive``, ``normal_flux``) are compiled (numba) and
called by the compiled residual and Jacobian kernels (``kernels.py``); the array functions loop
over their rows.
"""

from __future__ import annotations

import numpy as np
from .compiled import compiled


@compiled
def total_energy(rho, u, v, p, gamma):
    """E = p/(gamma-1) + rho (u^2+v^2)/2 of one state."""
    return p / (gamma - 1.0) + 0.5 * rho * (u * u + v * v)


@compiled
def primitive(rho, mx, my, energy, gamma):
    """(rho, u, v, p) of one conservative state (rho, rho u, rho v, E)."""
    u = mx / rho
    v = my / rho
    return rho, u, v, (gamma - 1.0) * (energy - 0.5 * rho * (u * u + v * v))


@compiled
def normal_flux(rho, u, v, p, nx, ny, gamma):
    """F.n = (rho un, rho u un + p nx, rho v un + p ny, (E + p) un) of one state, n unit."""
    un = u * nx + v * ny
    mass = rho * un
    return mass, mass * u + p * nx, mass * v + p * ny, (total_energy(rho, u, v, p, gamma) + p) * un


@compiled
def _conservative_rows(q, gamma, out):
    for i in range(q.shape[0]):
        rho, u, v, p = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        out[i, 0], out[i, 1], out[i, 2] = rho, rho * u, rho * v
        out[i, 3] = total_energy(rho, u, v, p, gamma)


@compiled
def _primitive_rows(U, gamma, out):
    for i in range(U.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = primitive(U[i, 0], U[i, 1], U[i, 2], U[i, 3], gamma)


@compiled
def _flux_rows(q, normal, gamma, out):
    for i in range(q.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = normal_flux(q[i, 0], q[i, 1], q[i, 2], q[i, 3],
                                                                 normal[i, 0], normal[i, 1], gamma)


def _rows(values):
    """``values`` as a C-ordered float64 (n, 4) array (what the compiled loops take)."""
    return np.ascontiguousarray(values, dtype=np.float64).reshape(-1, 4)


def to_conservative(q: np.ndarray, gamma: float) -> np.ndarray:
    """U from q (shape (n, 4))."""
    q = _rows(q)
    out = np.empty_like(q)
    _conservative_rows(q, float(gamma), out)
    return out


def to_primitive(U: np.ndarray, gamma: float) -> np.ndarray:
    """q from U (shape (n, 4))."""
    U = _rows(U)
    out = np.empty_like(U)
    _primitive_rows(U, float(gamma), out)
    return out


def sound_speed(q: np.ndarray, gamma: float) -> np.ndarray:
    """a = sqrt(gamma p / rho)."""
    return np.sqrt(gamma * q[:, 3] / q[:, 0])


def physical_flux(q: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
    """Normal flux F.n of the states q (n, 4) through unit normals (n, 2)."""
    q = _rows(q)
    out = np.empty_like(q)
    _flux_rows(q, np.ascontiguousarray(normal, dtype=np.float64).reshape(-1, 2), float(gamma), out)
    return out
