"""The variables of ``state.py`` for one state at a time, compiled (numba), and the loops over
the rows of arrays that ``state.py``'s array functions call."""

from __future__ import annotations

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
def conservative_rows(q, gamma, out):
    for i in range(q.shape[0]):
        rho, u, v, p = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        out[i, 0], out[i, 1], out[i, 2] = rho, rho * u, rho * v
        out[i, 3] = total_energy(rho, u, v, p, gamma)


@compiled
def primitive_rows(U, gamma, out):
    for i in range(U.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = primitive(U[i, 0], U[i, 1], U[i, 2], U[i, 3], gamma)


@compiled
def flux_rows(q, normal, gamma, out):
    for i in range(q.shape[0]):
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = normal_flux(q[i, 0], q[i, 1], q[i, 2], q[i, 3],
                                                                 normal[i, 0], normal[i, 1], gamma)
