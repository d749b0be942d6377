"""Sparse LU factors of the implicit matrix V/dt + J1, refreshed many times on one sparsity pattern.

SuperLU (scipy) with the MMD_AT_PLUS_A ordering and symmetric-mode pivoting (threshold 0.1;
SuperLU's default partial pivoting destroys the ordering: 32x the fill-in and 150x the time,
measured at 2k cells). Two savings, both measured on the A2 medium matrix (94,200 unknowns,
1.5 M non-zeros, 11.4 M in L + U):

- the fill-reducing ordering depends on the pattern only, so it is computed once, before the
  first factorisation, and reused: every matrix is permuted symmetrically by it and factorised
  with the NATURAL ordering (same fill; 0.59 s instead of 0.72 s in double precision). The
  ordering is METIS nested dissection of the cell graph (``ordering.py``; 0.30 s instead of
  0.35 s on A2 medium in single precision, 0.63 s instead of 0.79 s on fine); without pymetis it
  is the MMD_AT_PLUS_A ordering of SuperLU's first factorisation;
- ``precision="single"`` factorises in float32 (0.42 s instead of 0.59 s, solves 0.018 s instead
  of 0.025 s, half the memory of the factors). The factors only precondition or approximate a
  Newton step whose matrix (the first-order Jacobian) is itself approximate: the backward error
  of a single-precision solve, |A x - b| / |b| ~ 4e-6 at CFL 1e4-1e8, is far below what the steps
  need, and the right-hand sides and updates stay in double precision.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from .errors import EulerInputError
from .ordering import nested_dissection

PRECISIONS = {"single": np.float32, "double": np.float64}
PIVOTING = dict(diag_pivot_thresh=0.1, options={"SymmetricMode": True})


class LUFactors:
    """``factorise(matrix)`` (CSC, any values on the fixed pattern), then ``solve(b)`` (float64)."""

    def __init__(self, precision: str = "single"):
        if precision not in PRECISIONS:
            raise EulerInputError(f"factorisation precision {precision!r} is not known; allowed: {sorted(PRECISIONS)}")
        self.dtype = PRECISIONS[precision]
        self.lu = None
        self.order = None  # symmetric permutation of the unknowns, None before the first factorisation
        self.permuted = False  # whether self.lu factorises the permuted matrix

    def factorise(self, matrix):
        self.lu = None  # free the old factors first: two sets at once added ~85 MB (A2 medium)
        matrix = matrix.astype(self.dtype)
        if self.order is None:
            self.order = nested_dissection(matrix)
        if self.order is None:  # no METIS: SuperLU's minimum degree, kept for later matrices
            self.lu = spla.splu(matrix, permc_spec="MMD_AT_PLUS_A", **PIVOTING)
            self.order = np.argsort(self.lu.perm_c)
            self.permuted = False
        else:
            p = self.order
            self.lu = spla.splu(matrix[p][:, p].tocsc(), permc_spec="NATURAL", **PIVOTING)
            self.permuted = True

    def solve(self, b: np.ndarray) -> np.ndarray:
        if not self.permuted:
            return self.lu.solve(b.astype(self.dtype)).astype(np.float64)
        x = np.empty(len(b))
        x[self.order] = self.lu.solve(b[self.order].astype(self.dtype))
        return x
