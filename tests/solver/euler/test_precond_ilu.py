"""Block ILU(0) of the implicit matrix (``ilu.py``) against a reference scalar ILU(0) (Saad,
Iterative Methods for Sparse Linear Systems, 2003, algorithm 10.4, dense and masked), exact
where ILU(0) drops nothing, and the ILU(0)-GMRES linear solver (``incomplete.py``) meeting its
tolerance and reaching the same flow as the LU factors."""

import numpy as np
import pytest
import scipy.sparse as sp
from helpers.implicit_matrices import implicit_matrices
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerInputError, EulerSettings, EulerFlowConditions, ilu, incomplete, pardiso, solve_passage
from solver.euler.errors import LinearSolverError
from solver.euler.factors import lu_factors

needs_mkl = pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")


def _jacobian(cfl):
    """V/dt + J1 (4x4 BSR) of a non-uniform flow on a small jittered triangle cascade."""
    (matrix,) = implicit_matrices(cfl)
    return matrix


def _reference_ilu0_solve(A, b):
    """Scalar ILU(0) of the dense A on its non-zero pattern (IKJ), then L U x = b."""
    a = np.array(A, dtype=np.float64)
    mask = a != 0.0
    n = len(a)
    for i in range(1, n):
        for k in np.flatnonzero(mask[i, :i]):
            a[i, k] /= a[k, k]
            a[i, k + 1:] -= a[i, k] * a[k, k + 1:] * mask[i, k + 1:]
    lower, upper = np.tril(a, -1) + np.eye(n), np.triu(a)
    return np.linalg.solve(upper, np.linalg.solve(lower, b))


@pytest.mark.parametrize("cfl", [10.0, 1e6])
def test_block_ilu0_is_the_scalar_ilu0_of_the_permuted_matrix(cfl):
    """M^-1 b of the block factors equals the reference scalar ILU(0) of the matrix permuted to
    the factors' (reverse Cuthill-McKee) order, to the single precision of the stored factors."""
    matrix = _jacobian(cfl)
    factors = ilu.BlockILU0()
    factors.factorise(matrix)
    b = np.random.default_rng(0).normal(size=matrix.shape[0])
    p = factors.order
    expected = np.empty_like(b)
    expected[p] = _reference_ilu0_solve(matrix.toarray()[np.ix_(p, p)], b[p])
    x = factors.solve(b)
    assert x.dtype == np.float64
    assert np.abs(x - expected).max() < 1e-4 * np.abs(expected).max()
    # ILU(0) is not the LU: the test would pass for an exact solve only by accident
    assert np.abs(x - np.linalg.solve(matrix.toarray(), b)).max() > 1e-3 * np.abs(expected).max()


def test_block_ilu0_is_exact_without_fill():
    """A block-tridiagonal matrix (a chain of cells) numbered along the chain (reverse
    Cuthill-McKee's order) has no fill: ILU(0) is its LU."""
    rng = np.random.default_rng(2)
    n = 30
    blocks = {(i, j): rng.normal(size=(4, 4)) + (8 * np.eye(4) if i == j else 0)
              for i in range(n) for j in (i - 1, i, i + 1) if 0 <= j < n}
    dense = np.zeros((4 * n, 4 * n))
    for (i, j), block in blocks.items():
        dense[4 * i:4 * i + 4, 4 * j:4 * j + 4] = block
    matrix = sp.bsr_matrix(dense, blocksize=(4, 4))
    factors = ilu.BlockILU0("rcm")
    factors.factorise(matrix)
    b = rng.normal(size=4 * n)
    x = factors.solve(b)
    assert np.linalg.norm(dense @ x - b) / np.linalg.norm(b) < 1e-5  # float32 factors


def test_refactorisation_and_a_changed_pattern():
    """A second matrix on the analysed pattern is factorised anew (its own ILU(0)); a matrix on
    another pattern is refused with a LinearSolverError naming the cause."""
    low, high = _jacobian(10.0), _jacobian(1e6)
    factors = ilu.BlockILU0()
    factors.factorise(low)
    factors.factorise(high)
    b = np.random.default_rng(3).normal(size=high.shape[0])
    p = factors.order
    expected = np.empty_like(b)
    expected[p] = _reference_ilu0_solve(high.toarray()[np.ix_(p, p)], b[p])
    assert np.abs(factors.solve(b) - expected).max() < 1e-4 * np.abs(expected).max()
    other = sp.bsr_matrix(sp.eye(8) * 2.0, blocksize=(4, 4))
    with pytest.raises(LinearSolverError, match="pattern changed"):
        factors.factorise(other)


def test_incomplete_factors_meet_their_tolerance():
    """ILU(0)-GMRES through the registry: |b - A x| <= RTOL |b| at both CFL numbers."""
    b = np.random.default_rng(4).normal(size=_jacobian(10.0).shape[0])
    solver = lu_factors("ilu0", "single")
    assert isinstance(solver, incomplete.IncompleteFactors)
    for cfl in (10.0, 1e6):
        matrix = _jacobian(cfl)
        solver.factorise(matrix)
        x = solver.solve(b)
        assert np.linalg.norm(matrix @ x - b) <= incomplete.RTOL * np.linalg.norm(b)
    assert solver.iterations > 2  # an incomplete factorisation: GMRES had work to do


@needs_mkl
@pytest.mark.parametrize("linear_solver", ["ilu0", "multigrid"])
def test_iterative_solves_reach_the_flow_of_the_lu_factors(linear_solver, monkeypatch):
    """The linear solver sets the path, not the fixed point: converged to 10 orders with either,
    exit angle and surface Mach numbers agree to 1e-6 (as PARDISO against SuperLU). Multigrid's
    coarsest level is set to 20 cells so that this small cascade has levels."""
    from solver.euler import multigrid

    monkeypatch.setattr(multigrid, "COARSEST_CELLS", 20)
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    common = dict(limiter="none", progress=False, tolerance_orders=10, output_tolerance=1e-14)
    lu = solve_passage(mesh, conditions, EulerSettings(linear_solver="superlu", **common))
    run = solve_passage(mesh, conditions, EulerSettings(linear_solver=linear_solver, **common))
    assert lu.converged and run.converged, run.reason
    assert run.reason.startswith("residual dropped")
    assert abs(run.exit_flow_angle_deg - lu.exit_flow_angle_deg) < 1e-6
    assert np.abs(run.wall.mach_is - lu.wall.mach_is).max() < 1e-6


def test_ilu0_needs_no_mkl(monkeypatch):
    """The block ILU(0) is compiled by numba: "ilu0" is accepted and solves where MKL is missing;
    "multigrid" (its coarsest level is a PARDISO LU) is refused by name, with the extra to install."""
    monkeypatch.setattr(pardiso, "MKL", None)
    assert not pardiso.available()
    EulerSettings(linear_solver="ilu0")
    solver = lu_factors("ilu0", "single")
    matrix = _jacobian(10.0)
    solver.factorise(matrix)
    b = np.ones(matrix.shape[0])
    assert np.linalg.norm(matrix @ solver.solve(b) - b) <= incomplete.RTOL * np.linalg.norm(b)
    with pytest.raises(EulerInputError, match="linear_solver = 'multigrid' is not allowed; MKL is not installed"):
        EulerSettings(linear_solver="multigrid")


def _upwind_chain_matrix(n, rng):
    """Block matrix of a chain of n cells, cell c coupled to c - 1 (its upstream neighbour) by a
    large block and to c + 1 by a small one, numbered at random: (BSR matrix, numbering)."""
    numbering = rng.permutation(n)  # numbering[c]: the row of the c-th cell along the flow
    dense = np.zeros((4 * n, 4 * n))
    for c in range(n):
        i = numbering[c]
        dense[4 * i:4 * i + 4, 4 * i:4 * i + 4] = rng.normal(size=(4, 4)) + 6 * np.eye(4)
        if c > 0:
            j = numbering[c - 1]
            dense[4 * i:4 * i + 4, 4 * j:4 * j + 4] = rng.normal(size=(4, 4)) - 2 * np.eye(4)
            dense[4 * j:4 * j + 4, 4 * i:4 * i + 4] = 0.01 * rng.normal(size=(4, 4))
    return sp.bsr_matrix(dense, blocksize=(4, 4)), numbering


def test_downwind_order_follows_the_flow():
    """On a chain whose couplings say "upstream" one way, the order is the chain from its inlet."""
    from solver.euler.downwind import downwind_order

    matrix, numbering = _upwind_chain_matrix(40, np.random.default_rng(5))
    matrix.sort_indices()
    assert np.array_equal(downwind_order(matrix.indptr, matrix.indices, matrix.data), numbering)


def test_downwind_ilu0_is_exact_on_a_one_way_graph():
    """Blocks only from upstream cells (a block lower-triangular matrix in flow order, numbered at
    random, each cell fed by three of its grid neighbours): in downwind order ILU(0) drops
    nothing and is the exact LU (to the float32 factors); in the random numbering it is not."""
    rng = np.random.default_rng(6)
    nx, ny = 12, 5
    n = nx * ny
    numbering = rng.permutation(n)
    dense = np.zeros((4 * n, 4 * n))
    for x in range(nx):
        for y in range(ny):
            i = numbering[x * ny + y]
            dense[4 * i:4 * i + 4, 4 * i:4 * i + 4] = rng.normal(size=(4, 4)) + 6 * np.eye(4)
            upstream = [(x - 1, y)] + ([(x, y - 1)] if y > 0 else []) + ([(x - 1, y + 1)] if y < ny - 1 else [])
            for ux, uy in upstream:
                if ux >= 0:
                    j = numbering[ux * ny + uy]
                    dense[4 * i:4 * i + 4, 4 * j:4 * j + 4] = rng.normal(size=(4, 4)) - 2 * np.eye(4)
    matrix = sp.bsr_matrix(dense, blocksize=(4, 4))
    b = rng.normal(size=4 * n)
    factors = ilu.BlockILU0("downwind")
    factors.factorise(matrix)
    assert np.linalg.norm(dense @ factors.solve(b) - b) / np.linalg.norm(b) < 1e-5
    unordered = _reference_ilu0_solve(dense, b)
    assert np.linalg.norm(dense @ unordered - b) / np.linalg.norm(b) > 1e-2


def test_unknown_ordering_is_refused():
    with pytest.raises(LinearSolverError, match="ordering 'metis' is not known; allowed"):
        ilu.BlockILU0("metis")


def test_a_singular_pivot_block_is_a_clear_error():
    """A diagonal block that is singular (here: a zero row in a cell with no neighbours) is
    reported with the cell, not returned as inf or NaN factors."""
    dense = np.eye(12) * 3.0
    dense[5, :] = 0.0  # cell 1's second equation vanishes
    factors = ilu.BlockILU0()
    with pytest.raises(LinearSolverError, match="pivot block of cell 1 is singular"):
        factors.factorise(sp.bsr_matrix(dense, blocksize=(4, 4)))
