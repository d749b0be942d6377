"""Compiled kernels of the block ILU(0) of a 4x4-block CSR matrix (numba): factorisation, the
two triangular solves. Cost and memory linear in the blocks.

Block ILU(0) in IKJ form (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., 2003,
algorithm 10.4 with blocks): for every block row i in order and every k < i in its pattern,
ascending,
  A_ik <- A_ik U_kk^-1,   A_ij <- A_ij - A_ik A_kj  for j > k with (i, j) and (k, j) in the pattern,
then U_ii = A_ii is inverted. M = L U, L = I + (the A_ik, k < i), U = (the A_ij, j >= i). A
solve M x = b is  y_i = b_i - sum_{k<i} L_ik y_k,  x_i = U_ii^-1 (y_i - sum_{j>i} U_ij x_j).

The factorisation works in double precision on a float64 copy of the matrix; the factors are
kept in single precision (L and U blocks on the matrix's pattern, and the inverted pivots), 64 B
a block; the solves accumulate in double precision. The 4x4 pivot inversion is Gauss-Jordan
with partial pivoting; a pivot block that is singular to working precision makes the kernel
return the failing row (the caller raises).
"""

from __future__ import annotations

import numpy as np
from .compiled import compiled

BLOCK = 4


@compiled
def _invert(block, out):
    """out = block^-1 (4x4, Gauss-Jordan with partial pivoting); False if singular."""
    a = np.empty((BLOCK, 2 * BLOCK))
    for r in range(BLOCK):
        for c in range(BLOCK):
            a[r, c] = block[r, c]
            a[r, BLOCK + c] = 1.0 if r == c else 0.0
    scale = 0.0
    for r in range(BLOCK):
        for c in range(BLOCK):
            scale = max(scale, abs(block[r, c]))
    if not scale > 0.0:
        return False
    for c in range(BLOCK):
        p = c
        for r in range(c + 1, BLOCK):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if abs(a[p, c]) <= 1e-13 * scale:
            return False
        if p != c:
            for k in range(2 * BLOCK):
                a[c, k], a[p, k] = a[p, k], a[c, k]
        inv = 1.0 / a[c, c]
        for k in range(2 * BLOCK):
            a[c, k] *= inv
        for r in range(BLOCK):
            if r != c:
                f = a[r, c]
                if f != 0.0:
                    for k in range(2 * BLOCK):
                        a[r, k] -= f * a[c, k]
    for r in range(BLOCK):
        for c in range(BLOCK):
            out[r, c] = a[r, BLOCK + c]
    return True


@compiled
def factorise(indptr, indices, diagonal, values, factors, pivots):
    """Block ILU(0) of the matrix (indptr, indices sorted, ``diagonal`` the position of each
    row's diagonal block, ``values`` (blocks, 4, 4) float64, overwritten): ``factors`` (float32,
    same shape) gets L below and U on and above the diagonal, ``pivots`` (rows, 4, 4) float32
    the inverted U_ii. Returns -1, or the row whose pivot block is singular."""
    n = len(indptr) - 1
    where = np.full(n, -1, np.int64)  # position of column j in the current row
    inverse = np.empty((n, BLOCK, BLOCK))
    product = np.empty((BLOCK, BLOCK))
    for i in range(n):
        start, end = indptr[i], indptr[i + 1]
        for p in range(start, end):
            where[indices[p]] = p
        for p in range(start, diagonal[i]):
            k = indices[p]
            for r in range(BLOCK):  # A_ik <- A_ik U_kk^-1
                for c in range(BLOCK):
                    s = 0.0
                    for m in range(BLOCK):
                        s += values[p, r, m] * inverse[k, m, c]
                    product[r, c] = s
            values[p] = product
            for q in range(diagonal[k] + 1, indptr[k + 1]):
                t = where[indices[q]]
                if t >= 0:  # A_ij -= A_ik A_kj
                    for r in range(BLOCK):
                        for c in range(BLOCK):
                            s = 0.0
                            for m in range(BLOCK):
                                s += product[r, m] * values[q, m, c]
                            values[t, r, c] -= s
        if not _invert(values[diagonal[i]], inverse[i]):
            return i
        for p in range(start, end):
            where[indices[p]] = -1
    for p in range(len(indices)):
        for r in range(BLOCK):
            for c in range(BLOCK):
                factors[p, r, c] = values[p, r, c]
    for i in range(n):
        for r in range(BLOCK):
            for c in range(BLOCK):
                pivots[i, r, c] = inverse[i, r, c]
    return -1


@compiled
def _subtract_product(acc, block, vector):
    """acc -= block @ vector (a 4x4 block, float32 or float64, and a 4-vector)."""
    for r in range(BLOCK):
        s = 0.0
        for c in range(BLOCK):
            s += block[r, c] * vector[c]
        acc[r] -= s


@compiled
def solve(indptr, indices, diagonal, factors, pivots, cells, b, x):
    """x = (L U)^-1 b in the original numbering: row i of the factors is cell ``cells[i]``;
    b and x (cells, 4) float64 (x may not alias b)."""
    n = len(indptr) - 1
    y = np.empty((n, BLOCK))
    acc = np.empty(BLOCK)
    for i in range(n):  # forward: y_i = b_i - sum L_ik y_k
        cell = cells[i]
        for r in range(BLOCK):
            acc[r] = b[cell, r]
        for p in range(indptr[i], diagonal[i]):
            _subtract_product(acc, factors[p], y[indices[p]])
        for r in range(BLOCK):
            y[i, r] = acc[r]
    for i in range(n - 1, -1, -1):  # backward: y_i <- U_ii^-1 (y_i - sum U_ij y_j)
        for r in range(BLOCK):
            acc[r] = y[i, r]
        for p in range(diagonal[i] + 1, indptr[i + 1]):
            _subtract_product(acc, factors[p], y[indices[p]])
        cell = cells[i]
        for r in range(BLOCK):
            s = 0.0
            for c in range(BLOCK):
                s += pivots[i, r, c] * acc[c]
            y[i, r] = s
            x[cell, r] = s
