"""Conservative and primitive variables of the 2D Euler equations (perfect gas).

Conservative U = (rho, rho u, rho v, E), E = p/(gamma-1) + rho (u^2+v^2)/2;
primitive q = (rho, u, v, p). Arrays have shape (n, 4). Inside the solver all quantities are
non-dimensional: rho by rho01 = p01/(R T01), p by p01, velocities by sqrt(R T01), so that the
inlet total state is p0 = 1, T0 = 1 (R = 1) and a0^2 = gamma.

The per-state functions (``state_functions.py``: ``total_energy``, ``primitive``, ``normal_flux``)
are compiled (numba) and called by the compiled residual and Jacobian kernels (``kernels.py``); the
array functions here loop over their rows there. This module imports numba only when one of them
is called (the application reads a case's Euler settings without it).
"""

from __future__ import annotations

import numpy as np


def _rows(values):
    """``values`` as a C-ordered float64 (n, 4) array (what the compiled loops take)."""
    return np.ascontiguousarray(values, dtype=np.float64).reshape(-1, 4)


def to_conservative(q: np.ndarray, gamma: float) -> np.ndarray:
    """U from q (shape (n, 4))."""
    from .state_functions import conservative_rows

    q = _rows(q)
    out = np.empty_like(q)
    conservative_rows(q, float(gamma), out)
    return out


def to_primitive(U: np.ndarray, gamma: float) -> np.ndarray:
    """q from U (shape (n, 4))."""
    from .state_functions import primitive_rows

    U = _rows(U)
    out = np.empty_like(U)
    primitive_rows(U, float(gamma), out)
    return out


def sound_speed(q: np.ndarray, gamma: float) -> np.ndarray:
    """a = sqrt(gamma p / rho)."""
    return np.sqrt(gamma * q[:, 3] / q[:, 0])


def physical_flux(q: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
    """Normal flux F.n of the states q (n, 4) through unit normals (n, 2)."""
    from .state_functions import flux_rows

    q = _rows(q)
    out = np.empty_like(q)
    flux_rows(q, np.ascontiguousarray(normal, dtype=np.float64).reshape(-1, 2), float(gamma), out)
    return out
