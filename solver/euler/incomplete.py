"""Inexact solves of the implicit matrix V/dt + J1: GMRES preconditioned by its block ILU(0).

``factorise(matrix)`` keeps the matrix and makes its block ILU(0) (``ilu.py``; cost linear in the
cells, against ~cells^1.4 for the sparse LU); ``solve(b)`` runs right-preconditioned GMRES on the
matrix (``krylov.py``) from x = 0 until |b - A x| <= RTOL |b| or MAX_ITERATIONS, so that the
stepper sees an approximate LU solve. Its backward error, RTOL, stands against 2-4e-4 of the
single-precision PARDISO factors; the fixed point R(U) = 0 of the steps does not depend on it.
Used as the Newton steps' preconditioner, the inner GMRES varies from one product to the next,
which the outer GMRES allows (it keeps the preconditioned directions: flexible GMRES, Saad,
SIAM J. Sci. Comput. 14, 1993).
"""

from __future__ import annotations

from .ilu import BlockILU0
from .krylov import gmres

RTOL = 1e-2
MAX_ITERATIONS = 30


class IncompleteFactors:
    """``factorise(matrix)`` (4x4-block BSR on a fixed pattern), ``solve(b)`` by ILU(0)-GMRES;
    ``iterations`` counts the inner GMRES iterations."""

    def __init__(self):
        self.ilu = BlockILU0()
        self.matrix = None
        self.iterations = 0

    def factorise(self, matrix):
        self.ilu.factorise(matrix)
        self.matrix = matrix.tobsr() if matrix.format != "bsr" else matrix

    def solve(self, b):
        x, iterations, _ = gmres(self.matrix.dot, self.ilu.solve, b, RTOL, MAX_ITERATIONS)
        self.iterations += iterations
        return x
