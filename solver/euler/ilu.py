"""Block ILU(0) of the implicit matrix V/dt + J1 (4x4 blocks on the cell graph): cost linear in cells.

Incomplete LU with no fill (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., 2003,
sections 10.3-10.4): M = L U keeps exactly the blocks of A. IKJ form, block row i in order:
  for each k < i in row i (ascending):  A_ik <- A_ik U_kk^-1,
      A_ij <- A_ij - A_ik A_kj  for every j > k with both (i, j) and (k, j) in the pattern,
then U_ii = A_ii. The rows are numbered by reverse Cuthill-McKee of the cell graph (George & Liu
1981): on A2 the GMRES iterations to 1e-2 of the matrices at CFL 650-9e4 were 12-16 from coarse
(13k cells) to finer (85k), the same as with the mesh's own numbering, where a three-colour
ordering took 21 (medium).

Factorisation: rows fall into levels (a row's level is one more than the highest of the rows
it reads, k < i in its pattern), rows of one level are independent, and each level is done
as numpy operations on all its rows at once: the s-th lower block of every row of the level,
then its updates (no two updates of one level and step touch one block). The work is O(blocks);
the Python overhead is O(levels), ~ sqrt(cells) on these passages (291 levels on A2 medium).

Solves: the block factors are written as one scalar CSR matrix, L' strictly below the diagonal
(unit diagonal implied) and U' on and above it, M = L' U' with
  L'_ik = L_ik l_k,  U'_ij = l_i^-1 U_ij,  U_ii = l_i u_i  (4x4 LU without pivoting),
which is the scalar ILU(0) of A on its block pattern (the format of MKL's ``dcsrilu0``, against
which the tests check it), and solved by MKL's sparse triangular solves (``mkl_sparse_s_trsv``,
single precision, one thread: they are sequential loops over the non-zeros). Needs MKL (the
``fast`` extra); without it ``available()`` is False.
"""

from __future__ import annotations

import ctypes

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import reverse_cuthill_mckee

from . import pardiso
from .errors import LinearSolverError

BLOCK = 4
SPARSE_OPERATION_NON_TRANSPOSE = 10
SPARSE_INDEX_BASE_ZERO = 0


class _Descr(ctypes.Structure):
    """MKL's ``struct matrix_descr`` (matrix type, fill mode, diagonal type)."""

    _fields_ = [("type", ctypes.c_int), ("mode", ctypes.c_int), ("diag", ctypes.c_int)]


TRIANGULAR, LOWER, UPPER, NON_UNIT, UNIT = 23, 40, 41, 50, 51
UNIT_LOWER = _Descr(TRIANGULAR, LOWER, UNIT)
NON_UNIT_UPPER = _Descr(TRIANGULAR, UPPER, NON_UNIT)


def available() -> bool:
    return pardiso.available()


def _mkl():
    mkl = pardiso.library()
    if mkl is None:
        raise LinearSolverError("block ILU(0) needs MKL's sparse triangular solves (install the 'fast' extra)")
    mkl.mkl_sparse_s_trsv.argtypes = [ctypes.c_int, ctypes.c_float, ctypes.c_void_p, _Descr,
                                      ctypes.c_void_p, ctypes.c_void_p]
    mkl.mkl_sparse_s_create_csr.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int32, ctypes.c_int32,
                                            ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    mkl.mkl_sparse_destroy.argtypes = [ctypes.c_void_p]
    mkl.MKL_Set_Num_Threads_Local.argtypes = [ctypes.c_int]
    mkl.MKL_Set_Num_Threads_Local.restype = ctypes.c_int
    return mkl


def _address(array):
    return array.ctypes.data_as(ctypes.c_void_p)


def block_lu(blocks):
    """LU without pivoting of every (n, b, b) block: (unit lower, upper), Doolittle."""
    upper = np.array(blocks, dtype=np.float64)
    b = upper.shape[1]
    unit_lower = np.broadcast_to(np.eye(b), upper.shape).copy()
    with np.errstate(divide="ignore", invalid="ignore"):  # a zero pivot is reported below
        for k in range(b - 1):
            factor = upper[:, k + 1:, k] / upper[:, k, k][:, None]
            unit_lower[:, k + 1:, k] = factor
            upper[:, k + 1:, :] -= factor[:, :, None] * upper[:, k, None, :]
            upper[:, k + 1:, k] = 0.0
    if not (np.all(np.isfinite(unit_lower)) and np.all(np.diagonal(upper, axis1=1, axis2=2) != 0)):
        raise LinearSolverError("block ILU(0): a pivot block has no LU without pivoting (zero pivot)")
    return unit_lower, upper


class _Schedule:
    """Symbolic part, from the block pattern (indptr, indices; sorted, diagonal present) only:
    per level, per step s the positions ik of the rows' s-th lower blocks and their columns k,
    the updates (ij, ik, kj) of that step, then the level's rows (whose pivots it inverts)."""

    def __init__(self, indptr, indices):
        n = len(indptr) - 1
        rows = np.repeat(np.arange(n), np.diff(indptr))
        self.diagonal = np.flatnonzero(rows == indices)
        if len(self.diagonal) != n:
            raise LinearSolverError("block ILU(0): a diagonal block is missing from the pattern")
        level = [0] * n  # one pass in row order (a row reads earlier rows only); lists: ~1 us a row
        cols, starts, diag = indices.tolist(), indptr.tolist(), self.diagonal.tolist()
        for i in range(n):
            level[i] = max((level[k] + 1 for k in cols[starts[i]:diag[i]]), default=0)
        level = np.asarray(level, np.int64)
        lower = np.flatnonzero(indices < rows)
        step = lower - indptr[rows[lower]]
        # updates: pairs (ik, ij) of one row with col(ij) > col(ik), col(ik) < row; (k, j) looked up
        keys = rows.astype(np.int64) * n + indices  # ascending (CSR order)
        row_end = indptr[rows + 1]
        ik_all, ij_all = [], []
        for offset in range(1, int(np.diff(indptr).max())):
            ij = lower + offset
            keep = ij < row_end[lower]
            ik_all.append(lower[keep])
            ij_all.append(ij[keep])
        ik_u, ij = np.concatenate(ik_all), np.concatenate(ij_all)
        wanted = indices[ik_u].astype(np.int64) * n + indices[ij]
        kj = np.minimum(np.searchsorted(keys, wanted), len(keys) - 1)
        found = keys[kj] == wanted
        ik_u, ij, kj = ik_u[found], ij[found], kj[found]
        group_of = level[rows] * (n + 1) + (np.arange(len(indices)) - indptr[rows])  # (level, step) of a lower block
        self.steps = []
        lower_order = np.lexsort((lower, group_of[lower]))
        update_order = np.lexsort((ij, group_of[ik_u]))
        lower_groups, update_groups = group_of[lower][lower_order], group_of[ik_u][update_order]
        level_order = np.argsort(level, kind="stable")
        level_bounds = np.searchsorted(level[level_order], np.arange(level.max() + 2))
        steps_in_level = np.zeros(level.max() + 1, np.int64)  # a level-0 row has no lower blocks
        np.maximum.at(steps_in_level, level[rows[lower]], step + 1)
        for lv in range(level.max() + 1):
            steps = []
            for s in range(int(steps_in_level[lv])):
                g = lv * (n + 1) + s
                a, b = np.searchsorted(lower_groups, [g, g + 1])
                c, d = np.searchsorted(update_groups, [g, g + 1])
                ik = lower[lower_order[a:b]]
                u = update_order[c:d]
                steps.append((ik, indices[ik], ij[u], ik_u[u], kj[u]))
            self.steps.append((steps, level_order[level_bounds[lv]:level_bounds[lv + 1]]))
        self.levels = len(self.steps)
        self.n = n


def _scalar_pattern(indptr, indices):
    """Scalar CSR of a 4x4-block CSR pattern: (index into the flattened (blocks, 4, 4) values of
    every scalar entry in CSR order, indptr, indices). Scalar row 4i + a holds row a of every
    block of block row i, block after block (so its columns are sorted): value 16 p + 4 a + c of
    block p = s_i + t (s_i the row's first block, r_i its blocks) goes to 16 s_i + 4 r_i a + 4 t + c."""
    n, blocks = len(indptr) - 1, len(indices)
    position = np.arange(blocks)
    first = indptr[np.repeat(np.arange(n), np.diff(indptr))]  # s_i of every block
    count = np.diff(indptr)[np.repeat(np.arange(n), np.diff(indptr))]  # r_i of every block
    entries = np.empty(BLOCK * BLOCK * blocks, np.int32)
    scalar_indices = np.empty(BLOCK * BLOCK * blocks, np.int32)
    for a in range(BLOCK):  # 16 passes over the blocks: no (16 x blocks) temporaries
        for c in range(BLOCK):
            target = BLOCK * BLOCK * first + BLOCK * count * a + BLOCK * (position - first) + c
            entries[target] = BLOCK * BLOCK * position + BLOCK * a + c
            scalar_indices[target] = BLOCK * indices + c
    scalar_indptr = (BLOCK * BLOCK * np.repeat(indptr[:-1], BLOCK)
                     + BLOCK * np.tile(np.arange(BLOCK), n) * np.repeat(np.diff(indptr), BLOCK))
    scalar_indptr = np.append(scalar_indptr, BLOCK * BLOCK * blocks).astype(np.int32)
    return entries, scalar_indptr, scalar_indices


class BlockILU0:
    """Block ILU(0) factors of matrices on one fixed 4x4-block pattern: ``factorise(matrix)``,
    ``solve(b)`` (float64 in and out; M^-1 b). Rows in reverse Cuthill-McKee order of the cells."""

    def __init__(self):
        self.mkl = _mkl()
        self.pattern = None  # (indptr, indices) of the analysed matrix, unpermuted
        self.handle = None

    def _analyse(self, matrix):
        """Ordering, permuted block pattern, schedule and scalar CSR pattern (once per pattern)."""
        n = matrix.shape[0] // BLOCK
        blocks = sp.csr_matrix((np.ones(len(matrix.indices)), matrix.indices, matrix.indptr), shape=(n, n))
        graph = (blocks + blocks.T).tocsr()  # the cell graph, from the block pattern (no scalar copy)
        cells = reverse_cuthill_mckee(graph, symmetric_mode=True).astype(np.int64)
        self.order = (BLOCK * cells[:, None] + np.arange(BLOCK)[None, :]).ravel()
        rank = np.empty(n, np.int64)
        rank[cells] = np.arange(n)
        new_row = rank[np.repeat(np.arange(n), np.diff(matrix.indptr))]
        new_col = rank[matrix.indices]
        self.source = np.lexsort((new_col, new_row))  # block of ``matrix`` behind each permuted block
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(new_row, minlength=n))]).astype(np.int64)
        self.indices = new_col[self.source]
        self.schedule = _Schedule(self.indptr, self.indices)
        self.csr_entries, self.csr_indptr, self.csr_indices = _scalar_pattern(self.indptr, self.indices)
        self.pattern = (matrix.indptr.copy(), matrix.indices.copy())

    def factorise(self, matrix):
        """Block ILU(0) of ``matrix`` (BSR with 4x4 blocks, sorted, on the pattern of the first call)."""
        if matrix.format != "bsr" or matrix.blocksize != (BLOCK, BLOCK):
            matrix = sp.bsr_matrix(matrix, blocksize=(BLOCK, BLOCK))
        matrix.sort_indices()
        if self.pattern is None:
            self._analyse(matrix)
        elif not (np.array_equal(matrix.indptr, self.pattern[0]) and np.array_equal(matrix.indices, self.pattern[1])):
            raise LinearSolverError("block ILU(0): the matrix pattern changed after the analysis")
        A = np.array(matrix.data[self.source], dtype=np.float64)
        pivot_inverse = np.empty((self.schedule.n, BLOCK, BLOCK))
        diagonal = self.schedule.diagonal
        for steps, level_rows in self.schedule.steps:
            for ik, k, ij, ik_u, kj in steps:
                A[ik] = A[ik] @ pivot_inverse[k]
                if len(ij):
                    A[ij] -= A[ik_u] @ A[kj]
            pivots = A[diagonal[level_rows]]
            try:
                pivot_inverse[level_rows] = np.linalg.inv(pivots)
            except np.linalg.LinAlgError as error:
                raise LinearSolverError(f"block ILU(0): a singular pivot block ({error})") from None
        self._scalar_factors(A)

    def _scalar_factors(self, A):
        """L' and U' (see the module docstring) in one float32 CSR matrix, and its MKL handle."""
        n = self.schedule.n
        rows = np.repeat(np.arange(n), np.diff(self.indptr))
        unit_lower, upper_part = block_lu(A[self.schedule.diagonal])
        lower = self.indices < rows
        upper = self.indices > rows
        A[lower] = A[lower] @ unit_lower[self.indices[lower]]
        A[upper] = np.linalg.inv(unit_lower)[rows[upper]] @ A[upper]
        A[self.schedule.diagonal] = upper_part + unit_lower - np.eye(BLOCK)
        self.values = np.ascontiguousarray(A.reshape(-1)[self.csr_entries], dtype=np.float32)
        self._release()
        handle = ctypes.c_void_p()
        status = self.mkl.mkl_sparse_s_create_csr(ctypes.byref(handle), SPARSE_INDEX_BASE_ZERO, BLOCK * n, BLOCK * n,
                                                  _address(self.csr_indptr), _address(self.csr_indptr[1:]),
                                                  _address(self.csr_indices), _address(self.values))
        if status != 0:
            raise LinearSolverError(f"block ILU(0): mkl_sparse_s_create_csr failed (status {status})")
        self.handle = handle

    def _release(self):
        if self.handle is not None:
            self.mkl.mkl_sparse_destroy(self.handle)
            self.handle = None

    def __del__(self):
        if getattr(self, "handle", None) is not None and getattr(self, "mkl", None) is not None:
            self._release()

    def solve(self, b: np.ndarray) -> np.ndarray:
        """M^-1 b = U'^-1 L'^-1 b (permuted to the factors' order and back)."""
        rhs = np.ascontiguousarray(b[self.order], dtype=np.float32)
        middle = np.empty_like(rhs)
        threads = self.mkl.MKL_Set_Num_Threads_Local(1)
        try:
            for descr, source, target in ((UNIT_LOWER, rhs, middle), (NON_UNIT_UPPER, middle, rhs)):
                status = self.mkl.mkl_sparse_s_trsv(SPARSE_OPERATION_NON_TRANSPOSE, 1.0, self.handle, descr,
                                                    _address(source), _address(target))
                if status != 0:
                    raise LinearSolverError(f"block ILU(0): mkl_sparse_s_trsv failed (status {status})")
        finally:
            self.mkl.MKL_Set_Num_Threads_Local(threads)
        x = np.empty(len(b))
        x[self.order] = rhs
        return x
