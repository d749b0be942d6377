"""Agglomeration multigrid for the implicit matrix V/dt + J1 (4x4 blocks on the cell graph).

Levels: A_0 = A, A_{l+1} = R_l A_l P_l (``agglomeration.CoarseLevel``): cells agglomerated by
strongest coupling, about five to a coarse cell (``agglomeration.py``), R_l the sums over the
aggregates, P_l = (I - omega D^-1 A_l) R_l^T the smoothed-aggregation prolongation with omega =
PROLONGATION_SMOOTHING. Levels are added down to COARSEST_CELLS cells, whose matrix PARDISO
factorises (double precision). The agglomeration is made once, from the first matrix (the pattern
is fixed; the couplings' directions are the mesh's); every ``factorise`` forms the coarse
matrices anew and their block ILU(0) (``ilu.py``). Every level's cost is linear in its cells and
the cells fall ~4.8 times a level: O(n) a cycle.

Cycle z = B r on level l (B_L = A_L^-1 on the coarsest):
  x  = G_l(r)                                  pre-smoothing
  e  = P_l B_{l+1} R_l (r - A_l x)             coarse correction
  x += alpha e,  alpha = argmin |r - A_l (x + alpha e)|
  x += G_l(r - A_l x)                          post-smoothing
where G_l(r) is SMOOTHING_STEPS steps of GMRES on A_l preconditioned by its ILU(0), from zero.
The smoothing is GMRES, not the plain iteration x += M^-1 (r - A x), because that iteration
diverges on these matrices: A2 coarse, the last factorised matrix, residual 0.29, 0.21, 0.18,
0.20, 0.36, 0.83, 2.2 over seven ILU(0) sweeps (block symmetric Gauss-Seidel, tried too, grew it
1e5 times a sweep on fine's Newton-phase matrix). Residual-minimising steps and the scaled
correction never let the residual grow, so the cycle is a fair preconditioner however the
smoother behaves; it varies with r, which the outer GMRES allows (flexible: the preconditioned
directions are kept, ``krylov.py``). ``cycle_gmres`` = k > 0 makes the coarse levels' B_{l+1} k
steps of GMRES preconditioned by their cycle (the K-cycle, Notay & Vassilevski, Numer. Linear
Algebra Appl. 15, 2008).

Measured on A2 at exit Mach 0.8 (the solver's own matrices and right-hand sides, GMRES to 1e-2;
coarse / medium / fine / finer, 13k / 24k / 43k / 85k cells): the third factorisation of the CFL
ramp 10 / 9 / 11 / 11 iterations, the fourth 10 / 14 / 18 / 30, the last 4 / 5 / 6 / 8; ILU(0)
alone: 80+ on the ramp matrices, 19 / 27 / 34 on the last. Plain aggregation (omega = 0) took
21 / 29 / 42 on the fourth (coarse / medium / fine), omega = 0.67 and 1.0 stalled (80+ on fine);
the K-cycle (k = 2) 35 instead of 42 iterations on fine, but no less time; 3-4 smoothing steps
fewer iterations for the same time. The iteration counts grow with the mesh: on a synthetic
cascade of 7,168 cells the two-grid cycle with an exact coarse solve took 34 iterations to 1e-6
(19 on 1,792): the two-grid rate is what degrades, not the recursion.

End to end (A2 at exit Mach 0.8, CPU seconds at load 6-14, PARDISO in the same minutes): coarse
7.2 s against 2.5 s, medium 17.6 against 3.7 s, fine 73 against 8.7 s; 4-13 GMRES iterations a
solve, but the inexact solves (RTOL; 1e-3 instead took 24 s on medium) slow the CFL ramp: fine
33 iterations and 13 factorisations against 23 and 7; finer 611 s against 15.7 s (48 iterations,
20 factorisations, 202 solves, many at the iteration cap, against 23, 8 and 59). Not the default.

With the compiled ILU(0) in the downwind order (``ilu.py``, this session; ``benchmarks/bench_euler.py
--linear-solver multigrid --repeat 1``, load 8-13, CPU s): coarse 21 iterations, 7 factorisations,
34 solves, 13.3 s (numba's compilation included: the kernels were new); medium 23 / 8 / 41, 9.5 s;
fine 43 / 20 / 68, 43.4 s; finer 39 / 20 / 81, 100 s, peak 405 / 431 / 601 / 898 MB; PARDISO in
the same hour 2.5 / 4.8 / 8.3 / 37.5 s, 185 / 272 / 419 / 762 MB. Faster than before (medium 17.6
s, finer 611 s), still not the default: the cost of a cycle is linear, but the inexact solves
take more nonlinear iterations and factorisations on the finer levels.

``MultigridSolves``: ``factorise(matrix)``, ``solve(b)`` by GMRES on A preconditioned by the cycle
to RTOL (at most MAX_ITERATIONS), as ``incomplete.py`` does with ILU(0) alone.
"""

from __future__ import annotations

import numpy as np

from . import pardiso
from .agglomeration import CoarseLevel, agglomerate, coupling_graph
from .errors import LinearSolverError
from .ilu import BlockILU0, block_matrix
from .incomplete import GRAM_SCHMIDT_PASSES
from .krylov import gmres

BLOCK = 4
COARSEST_CELLS = 1500
MAX_LEVELS = 12
SMOOTHING_STEPS = 2
PROLONGATION_SMOOTHING = 0.5
RTOL = 1e-2
MAX_ITERATIONS = 30


def _dot(a, b) -> float:
    return float(np.einsum("i,i->", a, b))  # not BLAS's threaded dot: see krylov.py


class Hierarchy:
    """Levels of one fixed pattern: ``factorise(matrix)``, then ``cycle(r)`` (B r, fine level)."""

    def __init__(self, cycle_gmres: int = 0, coarsest_cells: int | None = None, omega: float | None = None):
        self.cycle_gmres = cycle_gmres
        self.omega = PROLONGATION_SMOOTHING if omega is None else omega
        self.coarsest_cells = COARSEST_CELLS if coarsest_cells is None else coarsest_cells
        self.patterns = None  # CoarseLevel of each level but the coarsest, from the first matrix
        self.matrices, self.smoothers = [], []
        self.coarsest = pardiso.PardisoLU(np.float64)

    def _analyse(self, matrix):
        self.patterns = []
        while matrix.shape[0] // BLOCK > self.coarsest_cells and len(self.patterns) < MAX_LEVELS:
            aggregate = agglomerate(coupling_graph(matrix.indptr, matrix.indices, matrix.data))
            pattern = CoarseLevel(matrix.indptr, matrix.indices, aggregate, self.omega)
            self.patterns.append(pattern)
            matrix = pattern.coarse_matrix(matrix)
        self.smoothers = [BlockILU0() for _ in self.patterns]

    def factorise(self, matrix):
        matrix = block_matrix(matrix)
        if self.patterns is None:
            self._analyse(matrix)
        self.matrices = [matrix]
        for pattern in self.patterns:
            self.matrices.append(pattern.coarse_matrix(self.matrices[-1]))
        for smoother, level_matrix in zip(self.smoothers, self.matrices):
            smoother.factorise(level_matrix)
        self.coarsest.factorise(self.matrices[-1])

    @property
    def cells(self) -> list[int]:
        """Cells on every level, finest first."""
        return [m.shape[0] // BLOCK for m in self.matrices]

    def _coarse(self, level, r):
        """B_level r on a coarse level: the coarsest's LU, else its cycle (K-cycle on request)."""
        if level == len(self.patterns):
            return self.coarsest.solve(r)
        if self.cycle_gmres == 0:
            return self._cycle(level, r)
        return gmres(self.matrices[level].dot, lambda v: self._cycle(level, v), r, 0.0, self.cycle_gmres)[0]

    def _smooth(self, level, r):
        """SMOOTHING_STEPS of GMRES on A_level preconditioned by its ILU(0), from zero."""
        return gmres(self.matrices[level].dot, self.smoothers[level].solve, r, 0.0, SMOOTHING_STEPS, GRAM_SCHMIDT_PASSES)[0]

    def _cycle(self, level, r):
        A, pattern = self.matrices[level], self.patterns[level]
        x = self._smooth(level, r)
        residual = r - A.dot(x)
        e = pattern.prolong(self._coarse(level + 1, pattern.restrict(residual)))
        Ae = A.dot(e)
        size = _dot(Ae, Ae)
        if size > 0.0:
            alpha = _dot(Ae, residual) / size
            x += alpha * e
            residual -= alpha * Ae
        x += self._smooth(level, residual)
        return x

    def cycle(self, r: np.ndarray) -> np.ndarray:
        """B r: one multigrid cycle from zero (the coarsest LU alone on a small matrix)."""
        return self._cycle(0, r) if self.patterns else self.coarsest.solve(r)


class MultigridSolves:
    """``factorise(matrix)`` (4x4-block matrix on a fixed pattern), ``solve(b)`` by GMRES
    preconditioned by the multigrid cycle; ``iterations`` counts the outer GMRES iterations."""

    def __init__(self, rtol: float | None = None, max_iterations: int | None = None, cycle_gmres: int = 0):
        if not pardiso.available():
            raise LinearSolverError("agglomeration multigrid needs MKL (install the 'fast' extra)")
        self.hierarchy = Hierarchy(cycle_gmres)
        self.rtol = RTOL if rtol is None else rtol
        self.max_iterations = MAX_ITERATIONS if max_iterations is None else max_iterations
        self.matrix = None
        self.iterations = 0

    def factorise(self, matrix):
        self.hierarchy.factorise(matrix)
        self.matrix = self.hierarchy.matrices[0]

    def solve(self, b: np.ndarray) -> np.ndarray:
        x, iterations, _ = gmres(self.matrix.dot, self.hierarchy.cycle, b, self.rtol, self.max_iterations,
                                 GRAM_SCHMIDT_PASSES)
        self.iterations += iterations
        return x
