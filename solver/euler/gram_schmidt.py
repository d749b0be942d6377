"""The single-precision GMRES basis's Gram-Schmidt pass in float64, compiled (krylov.gmres with
``basis_dtype`` np.float32). Its own module so that importing krylov.py (by the steppers, hence by a
case's settings) does not load numba."""

from __future__ import annotations

import numpy as np

from .compiled import compiled


@compiled
def orthogonalise(basis, k, w, h):
    """One classical Gram-Schmidt pass of w (float64) against the rows basis[:k] of any float
    type: h = basis[:k] w, w -= h basis[:k], every product and sum in float64 (no float64 copy of
    the basis, which numpy's mixed-type products would make)."""
    n = w.shape[0]
    for i in range(k):
        total = 0.0
        for j in range(n):
            total += basis[i, j] * w[j]
        h[i] = total
    for i in range(k):
        for j in range(n):
            w[j] -= h[i] * basis[i, j]


orthogonalise(np.zeros((1, 1), np.float32), 1, np.zeros(1), np.zeros(1))  # numba loads it now, not in a solve
