"""LU factors of the implicit matrix: both precisions solve the system, and later factorisations
on the same pattern (the ordering reused through a symmetric permutation) solve it too, with
METIS's nested dissection and with SuperLU's minimum degree where pymetis is missing; MKL
PARDISO's factors do the same, and "auto" takes PARDISO, SuperLU where MKL is missing or once
PARDISO has failed."""

import numpy as np
import pytest
from helpers.implicit_matrices import implicit_matrices

from solver.euler import EulerInputError, EulerSettings, factors, ordering, pardiso
from solver.euler.errors import LinearSolverError
from solver.euler.factors import AutoFactors, SuperLUFactors, lu_factors



def _matrices():
    """V/dt + J1 of a non-uniform flow on a small cascade at CFL 10 and 1e6 (same pattern)."""
    return implicit_matrices(10.0, 1e6)


@pytest.mark.parametrize("metis", [True, False], ids=["metis", "no-metis"])
@pytest.mark.parametrize("precision, tolerance", [("double", 1e-12), ("single", 1e-5)])
def test_factors_solve_and_reuse_the_ordering(precision, tolerance, metis, monkeypatch):
    """|A x - b| / |b| at round-off of the precision for the first factorisation and for a
    refactorisation of another matrix on the same pattern. With METIS every matrix is permuted
    by its ordering; without it the first uses SuperLU's own ordering, later ones are permuted."""
    if metis:
        pytest.importorskip("pymetis", reason="the fast extra (pymetis) is not installed")
    else:
        monkeypatch.setattr(ordering, "pymetis", None)
    b = np.random.default_rng(0).normal(size=_matrices()[0].shape[0])
    lu = SuperLUFactors(precision)
    for number, matrix in enumerate(_matrices()):
        lu.factorise(matrix)
        assert lu.permuted == (metis or number > 0)
        x = lu.solve(b)
        assert x.dtype == np.float64
        assert np.linalg.norm(matrix @ x - b) / np.linalg.norm(b) < tolerance
        assert np.abs(x - np.linalg.solve(matrix.toarray(), b)).max() < 1e3 * tolerance * np.abs(x).max()


def test_unknown_precision_raises():
    with pytest.raises(EulerInputError, match="precision 'half' is not known"):
        SuperLUFactors("half")
    with pytest.raises(EulerInputError, match="factorisation_precision = 'half'"):
        EulerSettings(factorisation_precision="half")


def test_nested_dissection_orders_whole_cells():
    """The METIS ordering is a permutation of the unknowns that keeps each cell's four together,
    built on the symmetric cell graph (no self loops) of the matrix's block pattern."""
    pytest.importorskip("pymetis", reason="the fast extra (pymetis) is not installed")
    matrix = _matrices()[0]
    graph = ordering.cell_graph(matrix)
    assert (graph != graph.T).nnz == 0 and graph.diagonal().sum() == 0
    assert graph.shape == (matrix.shape[0] // 4,) * 2
    p = ordering.nested_dissection(matrix)
    assert np.array_equal(np.sort(p), np.arange(matrix.shape[0]))
    cells = p.reshape(-1, 4)
    assert np.array_equal(cells, 4 * (cells[:, :1] // 4) + np.arange(4))


def _solves(lu, tolerance):
    """Factorise both matrices in turn with ``lu`` and check |A x - b| / |b| < tolerance."""
    b = np.random.default_rng(1).normal(size=_matrices()[0].shape[0])
    for matrix in _matrices():
        lu.factorise(matrix)
        x = lu.solve(b)
        assert x.dtype == np.float64
        assert np.linalg.norm(matrix @ x - b) / np.linalg.norm(b) < tolerance


needs_mkl = pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")


@needs_mkl
@pytest.mark.parametrize("precision, tolerance", [("double", 1e-12), ("single", 1e-5)])
def test_pardiso_factors_solve_and_refactorise(precision, tolerance):
    """PARDISO's analysis of the first matrix serves the second (same pattern, other values):
    both solve to round-off of the precision (the same bounds as SuperLU's)."""
    _solves(lu_factors("pardiso", precision), tolerance)


@needs_mkl
def test_pardiso_takes_a_matrix_not_in_block_form_as_csr():
    """A scalar sparse matrix (here the Jacobian in CSC) is factorised as CSR, to the same bound."""
    lu = lu_factors("pardiso", "double")
    b = np.random.default_rng(1).normal(size=_matrices()[0].shape[0])
    for matrix in _matrices():
        lu.factorise(matrix.tocsc())
        assert np.linalg.norm(matrix @ lu.solve(b) - b) / np.linalg.norm(b) < 1e-12
    assert lu.block == 1
    with pytest.raises(LinearSolverError, match="pattern changed"):
        lu.factorise(_matrices()[0])  # the same matrix in 4x4 blocks: another pattern


@needs_mkl
def test_pardiso_refuses_another_pattern():
    lu = lu_factors("pardiso", "double")
    matrix = _matrices()[0]
    lu.factorise(matrix)
    smaller = matrix.tocsr()[:-4, :-4].tobsr(blocksize=(4, 4))
    with pytest.raises(LinearSolverError, match="pattern changed"):
        lu.factorise(smaller)


def test_auto_takes_pardiso_where_mkl_loads_else_superlu(monkeypatch):
    auto = AutoFactors("single")
    assert isinstance(auto.factors, pardiso.PardisoLU) == pardiso.available()
    monkeypatch.setattr(pardiso, "MKL", None)
    auto = AutoFactors("single")
    assert isinstance(auto.factors, SuperLUFactors)
    _solves(auto, 1e-5)


@needs_mkl
def test_auto_falls_back_to_superlu_when_pardiso_fails(monkeypatch):
    """A PARDISO error (here: a zero pivot reported by a stand-in) leaves the solve to SuperLU,
    which factorises the same matrix; the error is kept."""

    def fail(self, matrix):
        raise LinearSolverError("PARDISO phase 22 failed: error -4 (zero pivot)")

    monkeypatch.setattr(pardiso.PardisoLU, "factorise", fail)
    auto = AutoFactors("double")
    with pytest.warns(RuntimeWarning, match="error -4.*SuperLU takes over"):
        _solves(auto, 1e-12)
    assert isinstance(auto.factors, SuperLUFactors)
    assert "error -4" in auto.fallback


@needs_mkl
@pytest.mark.parametrize("precision", ["double", "single"])
def test_pardiso_gives_back_the_factorised_matrix_in_its_precision(precision):
    """``PardisoLU.matrix()``: the last factorised matrix from the values PARDISO keeps, rounded
    to the factors' precision (what SuperLU factorises after a failed solve)."""
    lu = lu_factors("pardiso", precision)
    matrix = _matrices()[1]
    lu.factorise(matrix)
    dtype = np.float32 if precision == "single" else np.float64
    back = lu.matrix()
    assert back.dtype == dtype and back.blocksize == (4, 4)
    assert np.array_equal(back.toarray(), matrix.toarray().astype(dtype))


@needs_mkl
def test_auto_falls_back_to_superlu_when_a_pardiso_solve_fails(monkeypatch):
    """A PARDISO error in a solve leaves it to SuperLU, which factorises the matrix PARDISO held
    (AutoFactors keeps no copy of it) and solves to SuperLU's double-precision bound."""

    def fail(self, b):
        raise LinearSolverError("PARDISO phase 33 failed: error -4 (zero pivot)")

    auto = AutoFactors("double")
    matrix = _matrices()[0]
    auto.factorise(matrix)
    assert not hasattr(auto, "matrix")
    monkeypatch.setattr(pardiso.PardisoLU, "solve", fail)
    b = np.random.default_rng(2).normal(size=matrix.shape[0])
    with pytest.warns(RuntimeWarning, match="error -4.*SuperLU takes over"):
        x = auto.solve(b)
    assert isinstance(auto.factors, SuperLUFactors)
    assert np.linalg.norm(matrix @ x - b) / np.linalg.norm(b) < 1e-12


@pytest.mark.parametrize("name", ["pardiso", "multigrid"])
def test_mkl_solvers_without_mkl_are_a_clear_error(monkeypatch, name):
    """The linear solvers that need MKL (multigrid: its coarsest level) refuse by name without it."""
    monkeypatch.setattr(pardiso, "MKL", None)
    with pytest.raises(EulerInputError, match=f"linear_solver = '{name}': MKL is not installed"):
        lu_factors(name, "single")
    with pytest.raises(EulerInputError, match=f"linear_solver = '{name}' is not allowed; MKL is not installed"):
        EulerSettings(linear_solver=name)


def test_without_mkl_auto_is_superlu_and_unknown_names_are_refused(monkeypatch):
    monkeypatch.setattr(pardiso, "MKL", None)
    with pytest.raises(EulerInputError, match="linear_solver = 'umfpack' is not allowed"):
        EulerSettings(linear_solver="umfpack")
    assert isinstance(factors.lu_factors("auto", "single").factors, SuperLUFactors)


@needs_mkl
def test_pardiso_repeats_bit_for_bit():
    """PARDISO's conditional numerical reproducibility is on: new factors of one matrix solve to the
    same bits every time (the threaded factorisation does not reorder its sums)."""
    matrix = _matrices()[1]
    b = np.random.default_rng(2).normal(size=matrix.shape[0])
    answers = []
    for _ in range(5):
        lu = lu_factors("pardiso", "single")
        lu.factorise(matrix)
        answers.append(lu.solve(b))
    assert all(np.array_equal(answer, answers[0]) for answer in answers)
