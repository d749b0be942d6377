"""Intel oneMKL PARDISO through ctypes: one sparsity pattern analysed once, refactorised many times.

PARDISO (Schenk & Gärtner, Future Gener. Comput. Syst. 20, 2004; oneMKL Developer Reference,
"pardiso" and "pardiso iparm Parameter") is a supernodal direct solver whose dense kernels are
MKL's level-3 BLAS, threaded (OpenMP) over the machine's cores. Its phases are called apart:
11 (fill-reducing METIS ordering, symbolic factorisation; done once for the fixed pattern of
V/dt + J1), 22 (numerical factorisation; every refresh), 33 (solve), -1 (release). Matrix type
11 (real, non-symmetric) with ``pardisoinit``'s defaults for it: scaling and maximum weighted
matching, pivots perturbed below 1e-13 |A| (static pivoting).

Block-CSR matrices (scipy's BSR, square blocks) are passed as such (iparm[36] = block size):
the analysis then orders the graph of the blocks, not of the unknowns. On A2's Jacobians (4x4
blocks) it took 0.05 s instead of 0.32 s (medium) and 0.22 s instead of 1.28 s (finer), with
the same fill, factorisation and solve times; any other sparse matrix is passed as CSR.

``pardisoinit`` also asks for two steps of iterative refinement in every solve (three
triangular solves and two products): iparm[7] = 0 leaves refinement to perturbed pivots only,
0.030 s instead of 0.117 s a solve on the finer level. Backward error |A x - b| / |b| without
it: 2-4e-4 in single precision (SuperLU's partial pivoting: ~4e-6), 5e-13 in double. The
factors only set the step or precondition GMRES: the iterations, factorisations and solves of
A2 medium and finer are the same as with SuperLU's factors, and the solution too.

Measured in the solver on A2 at exit Mach 0.8 (2 cores; medians; SuperLU with the same
METIS ordering; same iterations, factorisations and solves with either library):

=========  =======  ==============================  ===============================
mesh       cells    PARDISO single / double         SuperLU single
=========  =======  ==============================  ===============================
medium     23,550   0.13 / 0.20 s, solve 0.012 s    0.43-0.50 s, solve 0.022-0.030 s
finer      84,634   0.38 / 0.62 s, solve 0.030 s    1.55-2.20 s, solve 0.07-0.10 s
=========  =======  ==============================  ===============================

(solves without reproducibility, see ``PardisoLU``). The analysis of the block pattern costs
0.05 s (medium) and 0.22 s (finer), once per solve. MKL runs OpenMP threads over the cores
(MKL_NUM_THREADS or OMP_NUM_THREADS limit them; Dask's workers set both to 1). MKL comes from
PyPI (the ``mkl`` wheel of the ``fast`` extra); where
libmkl_rt cannot be loaded, ``available()`` is False and SuperLU is used.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import os
import sys
import weakref

import numpy as np
import scipy.sparse as sp

from .errors import LinearSolverError

MATRIX_TYPE = 11  # real, non-symmetric
PHASE_ANALYSIS, PHASE_FACTORISATION, PHASE_SOLVE, PHASE_RELEASE = 11, 22, 33, -1
MKL_THREADING_INTEL, MKL_THREADING_GNU = 0, 3
ERRORS = {-1: "input inconsistent", -2: "not enough memory", -3: "reordering problem",
          -4: "zero pivot, numerical factorisation or iterative refinement problem",
          -5: "unclassified (internal) error", -6: "reordering failed", -7: "diagonal matrix is singular",
          -8: "32-bit integer overflow", -9: "not enough memory for out-of-core", -10: "error opening OOC files",
          -11: "read/write error with OOC files", -12: "pardiso_64 called from 32-bit library"}


def _candidates():
    """Paths to try for libmkl_rt: the loader's search, then the environment's lib directory
    (where the mkl wheel puts it: ``<prefix>/lib/libmkl_rt.so.N``)."""
    found = ctypes.util.find_library("mkl_rt")
    names = [found] if found else []
    names += sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")), key=len)
    return names


def _load():
    """libmkl_rt with its threading layer chosen, or None. The GNU OpenMP layer is chosen where
    libgomp is present (gmsh already loads it: one OpenMP runtime in the process), else Intel's."""
    for name in _candidates():
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            continue
        layer = MKL_THREADING_GNU if ctypes.util.find_library("gomp") else MKL_THREADING_INTEL
        lib.MKL_Set_Threading_Layer.argtypes = [ctypes.c_int]
        lib.MKL_Set_Threading_Layer(layer)
        lib.pardiso.restype = None
        lib.pardisoinit.restype = None
        return lib
    return None


NOT_LOADED = object()
MKL = NOT_LOADED
"""libmkl_rt (None where it is missing), loaded by the first library() call: importing the
solver does not load MKL (0.1-0.3 s), only a factorisation or a settings check does."""


def library():
    """libmkl_rt, or None; loaded once."""
    global MKL
    if MKL is NOT_LOADED:
        MKL = _load()
    return MKL


def loaded():
    """libmkl_rt if it has been loaded, else None (does not load it)."""
    return None if MKL is NOT_LOADED else MKL


def available() -> bool:
    return library() is not None


def _address(array):
    return None if array is None else array.ctypes.data_as(ctypes.c_void_p)


def _pardiso(handle, iparm, phase, n, values=None, indptr=None, indices=None, b=None, x=None):
    """One call of ``pardiso`` (one matrix, one right-hand side, no messages); LinearSolverError
    naming PARDISO's error code on failure."""
    error = ctypes.c_int32(0)
    one = ctypes.c_int32(1)
    mkl = library()
    mkl.pardiso(_address(handle), ctypes.byref(one), ctypes.byref(one), ctypes.byref(ctypes.c_int32(MATRIX_TYPE)),
                ctypes.byref(ctypes.c_int32(phase)), ctypes.byref(ctypes.c_int32(n)), _address(values),
                _address(indptr), _address(indices), None, ctypes.byref(one), _address(iparm),
                ctypes.byref(ctypes.c_int32(0)), _address(b), _address(x), ctypes.byref(error))
    if error.value != 0:
        raise LinearSolverError(f"PARDISO phase {phase} failed: error {error.value} "
                                f"({ERRORS.get(error.value, 'unknown')})")


class PardisoLU:
    """LU factors of sparse matrices on one fixed pattern: ``factorise(matrix)``, ``solve(b)``.

    ``dtype`` np.float64 or np.float32 (iparm[27]: single-precision factors and solves).

    Runs are reproducible: iparm[33] > 0 is PARDISO's conditional numerical reproducibility
    for that number of OpenMP threads (MKL's count at the analysis, below). Without it the threaded
    factorisation and solves sum in a varying order: repeated factorisations of one A2 medium
    matrix solved to the same bits 1-4 times in 6, and two solves of one case differed by up to
    3e-10 in surface Mach number (A2 coarse). With it, 6 in 6 and 10 in 10 on A2 medium and
    finer matrices. It costs in the solves: 17-19 ms against 11-12 ms without (A2 medium, 2
    threads), 62-68 ms against 41-49 ms (finer); factorisations take the same time. MKL's
    global reproducibility mode (``MKL_CBWR_Set(AUTO)``), which this replaces, gave the same bits
    but took 26-27 ms and 78-108 ms a solve.

    The count iparm[33] is MKL's at the analysis (the solve's, ``cores.using``), not the machine's:
    every later phase runs on it (see ``_call``), and the bits are those of any other count (A2
    medium's Newton matrix: iparm[33] 1 or 2, on 1 or 2 threads, the same solution to the bit). On
    a busy machine a solve that chose one thread so no longer runs PARDISO on two, whose OpenMP
    threads spin at every barrier: the matrix of A2's ladder start (7,274 cells) at load ~10, CPU ms
    (min / median of 5), analysis 18.5 / 19.9 on one thread against 26.1 / 72.2 on two,
    factorisation 52.4 / 54.4 against 79.5 / 92.6."""

    fixed = True  # a solve is one fixed linear operator (GMRES need not keep its directions)

    def __init__(self, dtype=np.float64):
        mkl = library()
        if mkl is None:
            raise LinearSolverError("MKL PARDISO is not available (install the 'fast' extra: the mkl wheel)")
        self.dtype = np.dtype(dtype)
        self.matrix_dtype = self.dtype  # assembled in the factors' precision, factorised without a copy
        self.handle = np.zeros(64, np.int64)  # pt: PARDISO's internal pointers, zero before the first call
        self.iparm = np.zeros(64, np.int32)
        mkl.pardisoinit(self.handle.ctypes.data_as(ctypes.c_void_p), ctypes.byref(ctypes.c_int32(MATRIX_TYPE)),
                        self.iparm.ctypes.data_as(ctypes.c_void_p))
        self.iparm[7] = 0  # no iterative refinement unless a pivot was perturbed (pardisoinit: 2 steps always)
        self.iparm[27] = 1 if self.dtype == np.float32 else 0
        self.iparm[34] = 1  # zero-based indices
        self.pattern = None  # (indptr, indices) as int32, analysed
        self.block = None  # block size of the analysed pattern (1: CSR)
        self.values = None  # the factorised matrix's values (PARDISO may read them in the solve's refinement)

    def _call(self, phase, values, b=None, x=None):
        """One PARDISO phase on MKL's thread count of the reproducibility setting, iparm[33]: the
        conditional numerical reproducibility needs the same count in every phase, and a
        factorisation on fewer threads than the analysis's crashed inside MKL (segmentation fault:
        the coupled Euler solution's warm solves renewing the inviscid solve's factors under
        single_threaded, 1 thread against the analysis's 2)."""
        indptr, indices = self.pattern
        mkl = library()
        before = mkl.MKL_Set_Num_Threads_Local(int(self.iparm[33]))
        try:
            _pardiso(self.handle, self.iparm, phase, len(indptr) - 1, values, indptr, indices, b, x)
        finally:
            mkl.MKL_Set_Num_Threads_Local(before)

    def factorise(self, matrix):
        """Numerical factorisation of ``matrix`` (scipy sparse, the pattern of the first call)."""
        if matrix.format != "bsr" or matrix.blocksize[0] != matrix.blocksize[1]:
            matrix = sp.csr_matrix(matrix)
        matrix.sort_indices()
        block = matrix.blocksize[0] if matrix.format == "bsr" else 1
        if self.pattern is not None and (block != self.block or matrix.data.size != len(self.pattern[1]) * block * block):
            raise LinearSolverError("PARDISO factors: the matrix pattern changed after the analysis")
        self.values = None  # the last matrix's values go before the new ones are made (20 MB on A2 finer)
        values = np.ascontiguousarray(matrix.data, dtype=self.dtype).ravel()  # BSR: row-major blocks
        if self.pattern is None:
            self.pattern = (matrix.indptr.astype(np.int32, copy=False), matrix.indices.astype(np.int32, copy=False))
            self.block = block
            self.iparm[36] = block if block > 1 else 0
            self.iparm[33] = library().MKL_Get_Max_Threads()  # the solve's count (cores.using): every phase's
            self._call(PHASE_ANALYSIS, values)
            weakref.finalize(self, _pardiso, self.handle, self.iparm, PHASE_RELEASE, len(self.pattern[0]) - 1)
        self._call(PHASE_FACTORISATION, values)
        self.values = values

    def matrix(self):
        """The factorised matrix (scipy BSR or CSR) from the values PARDISO holds, in its precision."""
        indptr, indices = self.pattern
        n = (len(indptr) - 1) * self.block
        if self.block == 1:
            return sp.csr_matrix((self.values, indices, indptr), shape=(n, n))
        return sp.bsr_matrix((self.values.reshape(-1, self.block, self.block), indices, indptr), shape=(n, n))

    def solve(self, b: np.ndarray) -> np.ndarray:
        rhs = np.ascontiguousarray(b, dtype=self.dtype)
        x = np.empty_like(rhs)
        self._call(PHASE_SOLVE, self.values, rhs, x)
        return x.astype(np.float64)
