"""Block ILU(0) of the implicit matrix V/dt + J1 (4x4 blocks on the cell graph): cost linear in cells.

Incomplete LU with no fill (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., 2003,
sections 10.3-10.4): M = L U keeps exactly the blocks of A; the compiled kernels and the
equations are in ``block_ilu.py`` (numba): factors in single precision, 64 B a block plus one
inverted pivot block a cell, no other storage (~0.3 kB a cell on triangles). The numbering of
the rows is chosen once, from the first matrix (``ORDERING``): "downwind" (``downwind.py``: each
cell after the cells upstream of it, from the matrix's couplings) or "rcm" (reverse
Cuthill-McKee of the cell graph, George & Liu 1981). On A2 medium the downwind order took fewer
GMRES iterations on every matrix of the solve (to 1e-2: 8 against 27 near convergence, 69
against 97 in the early ramp; ``incomplete.py``), made ILU(0) a convergent plain iteration where
reverse Cuthill-McKee's diverged (residual 0.019 against 3.1 after 8 sweeps at CFL 1e5), and
the "multigrid" solve 10.2 s CPU against 14.7 s for the same 23 iterations.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

from .errors import LinearSolverError

BLOCK = 4
ORDERINGS = ("downwind", "rcm")
ORDERING = "downwind"


def block_matrix(matrix) -> sp.bsr_matrix:
    """``matrix`` as BSR with 4x4 blocks, indices sorted."""
    if matrix.format != "bsr" or matrix.blocksize != (BLOCK, BLOCK):
        matrix = sp.bsr_matrix(matrix, blocksize=(BLOCK, BLOCK))
    matrix.sort_indices()
    return matrix


class BlockILU0:
    """Block ILU(0) factors of matrices on one fixed 4x4-block pattern: ``factorise(matrix)``,
    ``solve(b)`` (float64 in and out; M^-1 b). ``cells``: the cells in the factors' order;
    ``order`` the permutation of the unknowns (row i of the factors is unknown order[i])."""

    def __init__(self, ordering: str | None = None):
        from . import block_ilu  # numba: imported on first use (llvmlite adds ~110 MB to the process)

        self.kernels = block_ilu
        self.ordering = ORDERING if ordering is None else ordering
        if self.ordering not in ORDERINGS:
            raise LinearSolverError(f"block ILU(0): ordering {self.ordering!r} is not known; allowed: {ORDERINGS}")
        self.pattern = None  # (indptr, indices) of the analysed matrix, unpermuted
        self.factors = self.pivots = None

    def _analyse(self, matrix):
        """Ordering and permuted block pattern (once per pattern)."""
        n = matrix.shape[0] // BLOCK
        if self.ordering == "downwind":
            from .downwind import downwind_order

            self.cells = downwind_order(matrix.indptr, matrix.indices, matrix.data)
        else:
            blocks = sp.csr_matrix((np.ones(len(matrix.indices)), matrix.indices, matrix.indptr), shape=(n, n))
            graph = (blocks + blocks.T).tocsr()  # the cell graph, from the block pattern (no scalar copy)
            self.cells = reverse_cuthill_mckee(graph, symmetric_mode=True).astype(np.int64)
        self.order = (BLOCK * self.cells[:, None] + np.arange(BLOCK)[None, :]).ravel()
        rank = np.empty(n, np.int64)
        rank[self.cells] = np.arange(n)
        new_row = rank[np.repeat(np.arange(n), np.diff(matrix.indptr))]
        new_col = rank[matrix.indices]
        self.source = np.lexsort((new_col, new_row))  # block of ``matrix`` behind each permuted block
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(new_row, minlength=n))]).astype(np.int64)
        self.indices = new_col[self.source].astype(np.int64)
        rows = np.repeat(np.arange(n), np.diff(self.indptr))
        self.diagonal = np.flatnonzero(rows == self.indices)
        if len(self.diagonal) != n:
            raise LinearSolverError("block ILU(0): a diagonal block is missing from the pattern")
        self.pattern = (matrix.indptr.copy(), matrix.indices.copy())

    def factorise(self, matrix):
        """Block ILU(0) of ``matrix`` (BSR with 4x4 blocks, sorted, on the pattern of the first call)."""
        matrix = block_matrix(matrix)
        if self.pattern is None:
            self._analyse(matrix)
        elif not (np.array_equal(matrix.indptr, self.pattern[0]) and np.array_equal(matrix.indices, self.pattern[1])):
            raise LinearSolverError("block ILU(0): the matrix pattern changed after the analysis")
        values = np.array(matrix.data[self.source], dtype=np.float64)
        if self.factors is None:
            self.factors = np.empty(values.shape, np.float32)
            self.pivots = np.empty((len(self.diagonal), BLOCK, BLOCK), np.float32)
        row = self.kernels.factorise(self.indptr, self.indices, self.diagonal, values, self.factors, self.pivots)
        if row >= 0:
            raise LinearSolverError(f"block ILU(0): the pivot block of cell {int(self.cells[row])} is singular")

    def solve(self, b: np.ndarray) -> np.ndarray:
        """M^-1 b = U^-1 L^-1 b (the permutation to the factors' order inside the kernel)."""
        x = np.empty(len(b))
        self.kernels.solve(self.indptr, self.indices, self.diagonal, self.factors, self.pivots, self.cells,
                        np.ascontiguousarray(b, dtype=np.float64).reshape(-1, BLOCK), x.reshape(-1, BLOCK))
        return x
