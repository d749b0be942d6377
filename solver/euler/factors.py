"""Sparse LU factors of the implicit matrix V/dt + J1, refreshed many times on one sparsity pattern.

Two libraries, chosen by name (``LU_SOLVERS``; ``EulerSettings.linear_solver``): "pardiso"
(MKL PARDISO, ``pardiso.py``: analysed once, numerical refactorisations threaded over the cores)
and "superlu" (scipy). "auto", the default, takes PARDISO where MKL loads (the ``fast`` extra)
and SuperLU otherwise; should PARDISO report an error, it goes on with SuperLU for the rest of
the solve. Both are solved in the same precision (``factorisation_precision``) and give the
same converged solution (the factors only set the path to it). Measured on A2 at exit Mach 0.8
(``benchmarks/bench_euler.py``, same iterations, factorisations and solves with either; one
numerical factorisation / one solve, single precision): medium 0.13 / 0.012 s with PARDISO
(0.017-0.019 s a solve with PARDISO's numerical reproducibility, which is on: see ``pardiso.py``),
0.43-0.50 / 0.025 s with SuperLU; finer (84,634 cells) 0.38 / 0.030 s and 1.6-2.2 / 0.08-0.10 s.

A third, "ilu0", is not a factorisation: block ILU(0)-GMRES solves to a relative residual of
1e-2 (``incomplete.py``, ``ilu.py``), whose cost per solve is linear in the cells. It reaches
the same flow but is not the default: on A2 at exit Mach 0.8 its ramp solves hit their
iteration cap (the residuals' smooth error is what ILU(0) removes slowly: 13 / 22 / 31 GMRES
iterations to 1e-1 / 1e-2 / 1e-3 on a real right-hand side at CFL 67, medium), the CFL ramp
takes more steps and the run is several times slower than with PARDISO (see ``incomplete.py``).
A fourth, "multigrid", puts an agglomeration multigrid cycle (ILU(0) smoothing, ``multigrid.py``)
around the same GMRES solves: 4-13 GMRES iterations a solve instead of ~25, linear cost a cycle,
but still slower end to end than PARDISO on these meshes (see ``multigrid.py``), so not the default.
A fifth, "schwarz", is restricted additive Schwarz on METIS parts of ~8,000 cells with two layers
of overlap, each part's block factorised by PARDISO (``schwarz.py``): one fixed operator as the LU
is, but on A2 its Newton GMRES iterations grow with the parts and it is slower than PARDISO from
fine up (finest ladder 54 against 27 s CPU) for 10 % less peak memory (2D fill is n log n: parts
save only the log), so not the default (docs/euler.md, "Restricted additive Schwarz").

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

import warnings

import numpy as np
import scipy.sparse as sp

from . import pardiso
from .errors import EulerInputError, LinearSolverError
from .registry import Registry

PRECISIONS = {"single": np.float32, "double": np.float64}
PIVOTING = dict(diag_pivot_thresh=0.1, options={"SymmetricMode": True})


LU_SOLVERS = Registry("linear solver")
AUTO = "auto"
MKL_MISSING = "MKL is not installed (pip install 'bladegen[fast]'); use 'auto' or 'superlu'"


def linear_solver_names() -> tuple[str, ...]:
    """The values ``EulerSettings.linear_solver`` takes: "auto" and the registered libraries."""
    return (AUTO, *LU_SOLVERS.names())


def _dtype(precision: str):
    if precision not in PRECISIONS:
        raise EulerInputError(f"factorisation precision {precision!r} is not known; allowed: {sorted(PRECISIONS)}")
    return PRECISIONS[precision]


@LU_SOLVERS.register("superlu")
class SuperLUFactors:
    """``factorise(matrix)`` (scipy sparse, any values on the fixed pattern), then ``solve(b)`` (float64)."""

    fixed = True  # a solve is one fixed linear operator (GMRES need not keep its directions)

    def __init__(self, precision: str = "single"):
        self.dtype = _dtype(precision)
        self.matrix_dtype = self.dtype  # the values the matrix is assembled in (jacobian.py): the factors' own
        self.lu = None
        self.order = None  # symmetric permutation of the unknowns, None before the first factorisation
        self.permuted = False  # whether self.lu factorises the permuted matrix

    def factorise(self, matrix):
        """scipy.sparse.linalg and pymetis (the ordering) imported here, not by a process that
        factorises with PARDISO only: 2 MB less resident after importing the solver (162 -> 160 MB;
        numba imports scipy.linalg anyway)."""
        import scipy.sparse.linalg as spla

        from .ordering import nested_dissection

        self.lu = None  # free the old factors first: two sets at once added ~85 MB (A2 medium)
        matrix = sp.csc_matrix(matrix, dtype=self.dtype)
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


def _require_mkl(name: str, available: bool) -> None:
    """EulerInputError naming the linear solver where the MKL it needs does not load."""
    if not available:
        raise EulerInputError(f"linear_solver = '{name}': {MKL_MISSING}")


@LU_SOLVERS.register("pardiso")
def pardiso_factors(precision: str = "single") -> pardiso.PardisoLU:
    """MKL PARDISO factors (``pardiso.py``); EulerInputError where MKL is not installed."""
    dtype = _dtype(precision)
    _require_mkl("pardiso", pardiso.available())
    return pardiso.PardisoLU(dtype)


@LU_SOLVERS.register("ilu0")
def incomplete_factors(precision: str = "single"):
    """Block ILU(0)-GMRES solves (``incomplete.py``; the factors are single precision, the
    ``precision`` setting does not apply; numba, no MKL). Imported here, when chosen: its GMRES
    (``krylov.py``) is compiled by numba, which a case that only names a solver must not load
    (tests/app/test_startup_imports.py)."""
    from .incomplete import IncompleteFactors

    _dtype(precision)
    return IncompleteFactors()


@LU_SOLVERS.register("multigrid")
def multigrid_solves(precision: str = "single"):
    """Agglomeration-multigrid-GMRES solves (``multigrid.py``; smoothers single precision, the
    ``precision`` setting does not apply); EulerInputError where MKL is not installed. Imported
    when chosen, as incomplete_factors."""
    from .multigrid import MultigridSolves

    _dtype(precision)
    _require_mkl("multigrid", pardiso.available())
    return MultigridSolves()


@LU_SOLVERS.register("schwarz")
def schwarz_factors(precision: str = "single"):
    """Restricted additive Schwarz on METIS subdomains with overlap, each factorised by PARDISO
    (SuperLU without MKL) in ``precision`` (``schwarz.py``). Imported when chosen."""
    from .schwarz import SchwarzFactors

    return SchwarzFactors(precision)


class AutoFactors:
    """PARDISO where MKL loads, else SuperLU; after a PARDISO error, SuperLU for the rest of the
    solve (the failed matrix is factorised again by SuperLU; ``fallback`` holds the error). The
    matrix is not kept: after a failed solve SuperLU factorises the one PARDISO holds
    (``PardisoLU.matrix``, its values in the factors' precision, as SuperLU would round them), so
    no double-precision copy of the matrix lives beside the factors (41 MB on A2 finer)."""

    fixed = True  # either library's solve is one fixed linear operator

    def __init__(self, precision: str = "single"):
        self.precision = precision
        self.factors = pardiso_factors(precision) if pardiso.available() else SuperLUFactors(precision)
        self.matrix_dtype = self.factors.matrix_dtype  # either library's: the precision's
        self.fallback = None

    def _fall_back(self, error, matrix):
        self.fallback = str(error)
        warnings.warn(f"{error}; SuperLU takes over for the rest of this solve", RuntimeWarning, stacklevel=3)
        self.factors = SuperLUFactors(self.precision)
        self.factors.factorise(matrix)

    def factorise(self, matrix):
        try:
            self.factors.factorise(matrix)
        except LinearSolverError as error:
            self._fall_back(error, matrix)

    def solve(self, b: np.ndarray) -> np.ndarray:
        try:
            return self.factors.solve(b)
        except LinearSolverError as error:
            self._fall_back(error, self.factors.matrix())
            return self.factors.solve(b)


def lu_factors(name: str, precision: str):
    """Factors by library name: one of ``LU_SOLVERS`` or "auto"."""
    if name == AUTO:
        return AutoFactors(precision)
    return LU_SOLVERS.get(name)(precision)
