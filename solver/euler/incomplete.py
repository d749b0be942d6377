"""Inexact solves of the implicit matrix V/dt + J1: GMRES preconditioned by its block ILU(0).

``factorise(matrix)`` keeps the matrix and makes its block ILU(0) (``ilu.py``; cost linear in the
cells, against ~cells^1.4 for the sparse LU); ``solve(b)`` runs right-preconditioned GMRES on the
matrix (``krylov.py``) from x = 0 until |b - A x| <= RTOL |b| or MAX_ITERATIONS, so that the
stepper sees an approximate LU solve. Its backward error, RTOL, stands against 2-4e-4 of the
single-precision PARDISO factors; the fixed point R(U) = 0 of the steps does not depend on it.
Used as the Newton steps' preconditioner, the inner GMRES varies from one product to the next,
which the outer GMRES allows (it keeps the preconditioned directions: flexible GMRES, Saad,
SIAM J. Sci. Comput. 14, 1993).

Measured (A2 at exit Mach 0.8, 2 cores shared with other sessions at load 6-13: CPU seconds,
minimum of repeats). One operation on the matrix of the initial flow at CFL 1e4, the compiled
block ILU(0) (``block_ilu.py``) against PARDISO (single precision, its two threads counted):

=======  ======  ======================  ======================  ==========
mesh     cells   ILU(0) factorise/solve  PARDISO factorise/solve  A x (BSR)
=======  ======  ======================  ======================  ==========
coarse   13,218  5.9 ms / 0.45 ms        92 ms / 8.1 ms           0.38 ms
medium   23,548  13.8 ms / 0.94 ms       201 ms / 17.1 ms         0.87 ms
fine     43,404  26.2 ms / 4.5 ms        465 ms / 28.3 ms         3.3 ms
finer    84,624  51.7 ms / 16.8 ms       873 ms / 61.1 ms         3.9 ms
=======  ======  ======================  ======================  ==========

(the factorisation linear in the cells, 15-17 times faster than PARDISO's; the numpy-level
version before took 0.056-0.336 s, its MKL triangular solves 1.9-13.1 ms). What it cannot do is
remove the smooth part of the error: on the solver's own right-hand sides (the first of every
factorisation of a PARDISO solve, A2 medium; ILU analysed on the first matrix as in the solver)
GMRES needs to 1e-1 / 1e-2, downwind order (reverse Cuthill-McKee in brackets), at CFL 10:
2/4 (2/5), 67: 10/19 (13/22), 650: 39/69 (60/97), 9201: 34/100+ (72/100+), 6672: 5/23 (11/55),
1.1e5: 3/8 (8/27); the last factorisation 2/7 (6/19) on coarse, 5/9 (10/40) on fine, 7/21
(9/89) on finer, the early ramp's (CFL ~1100) 35/56, 53/92, 60/100+ (52/89, 87/100+, 100+). The
early ramp, whose residual is the smooth error of the guessed start, is what it solves slowly,
at any CFL number (the same state's matrix at CFL 1e2 ... 1e7 took 44-63 iterations to 1e-1, one
near convergence 2-3; a factorisation at a capped CFL number, 1e2-1e4, preconditioned the
high-CFL matrices as well as their own; a cap on the stepper's CFL number, cfl_max = 3000,
took 48 iterations instead of 28 and 13.2 s CPU instead of 10.5 s on A2 medium, cfl_growth 1.5
or 3 instead of 2: 35 or 29 iterations, 11.2 or 11.5 s: a CFL cap does not help). Whole solves, A2 medium: 28
iterations, 11 factorisations, 49 solves, 13.4-14.9 s CPU, 10.5 s with one Gram-Schmidt pass
(PARDISO: 21 / 6 / 42, 3.5-5.3 s in the same minutes); 1323 inner GMRES iterations, 27 a solve
on average, at the cap of 30 from CFL ~700 on; with reverse Cuthill-McKee 29 / 13 / 58 and
17.0 s. Coarse / fine / finer: 21 / 8 / 36, 5.0 s; 49 / 24 / 88, 33.8 s; 51 / 25 / 112, 101 s
(PARDISO 2.5, 8.3, 37.5 s): time ~ cells^1.65 over the four levels. The coarse-level correction of the smooth error is ``multigrid.py``.
"""

from __future__ import annotations

from .ilu import BlockILU0
from .krylov import gmres

RTOL = 1e-2
MAX_ITERATIONS = 30
GRAM_SCHMIDT_PASSES = 1  # loose solves: one classical Gram-Schmidt pass (krylov.gmres)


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
        x, iterations, _ = gmres(self.matrix.dot, self.ilu.solve, b, RTOL, MAX_ITERATIONS, GRAM_SCHMIDT_PASSES)
        self.iterations += iterations
        return x
