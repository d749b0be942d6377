"""Agglomeration multigrid for the implicit matrix (``agglomeration.py``, ``multigrid.py``):
the agglomeration follows the strong couplings, the coarse matrix is R A P exactly (plain and
smoothed aggregation),
the cycle is a preconditioner that brings GMRES to tight tolerances, and the "multigrid" linear
solver reaches the flow of the LU factors."""

import numpy as np
import pytest
import scipy.sparse as sp
from helpers.implicit_matrices import implicit_matrices

from solver.euler import multigrid, pardiso
from solver.euler.agglomeration import CoarseLevel, agglomerate, coupling_graph, pair_cells
from solver.euler.factors import lu_factors
from solver.euler.krylov import gmres

needs_mkl = pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")


def _grid_graph(nx, ny, strong, weak):
    """Weighted graph of an nx x ny grid (node x + nx y): ``strong`` along x, ``weak`` along y."""
    index = np.arange(nx * ny).reshape(ny, nx)
    pairs = [(index[:, :-1].ravel(), index[:, 1:].ravel(), strong), (index[:-1].ravel(), index[1:].ravel(), weak)]
    rows = np.concatenate([np.concatenate([a, b]) for a, b, _ in pairs])
    cols = np.concatenate([np.concatenate([b, a]) for a, b, _ in pairs])
    weights = np.concatenate([np.full(2 * len(a), w) for a, _, w in pairs])
    return sp.csr_matrix((weights, (rows, cols)), shape=(nx * ny, nx * ny))


def test_pairs_follow_the_strong_coupling():
    """On a grid coupled 10x more strongly along x every pair lies in one row (semi-coarsening);
    with the strengths swapped, in one column. Aggregates hold 2-4 nodes (a pair and the single
nodes that joined it, one from each end of the pair at most)."""
    nx, ny = 12, 7
    for strong, weak, same in ((10.0, 1.0, lambda n: n // nx), (1.0, 10.0, lambda n: n % nx)):
        aggregate = pair_cells(_grid_graph(nx, ny, strong, weak))
        sizes = np.bincount(aggregate)
        assert aggregate.min() == 0 and sizes.min() >= 2 and sizes.max() <= 4
        for members in (np.flatnonzero(aggregate == a) for a in range(len(sizes))):
            assert len(set(same(members))) == 1
        assert np.mean(sizes) > 1.8  # nearly all nodes paired


def test_two_passes_make_connected_aggregates_of_about_four():
    graph = _grid_graph(16, 16, 1.0, 1.0)
    aggregate = agglomerate(graph)
    sizes = np.bincount(aggregate)
    assert 3.0 < len(aggregate) / len(sizes) < 6.5
    for a in range(len(sizes)):  # each aggregate is connected in the graph
        members = np.flatnonzero(aggregate == a)
        sub = graph[members][:, members]
        assert sp.csgraph.connected_components(sub, directed=False)[0] == 1


@pytest.mark.parametrize("omega", [0.0, 0.5])
def test_coarse_matrix_is_r_a_p(omega):
    """The coarse matrix equals R A P, R the sums over aggregates (each cell's four unknowns)
    and P = (I - omega D^-1 A) R^T, formed densely; restrict / prolong are R and P."""
    (matrix,) = implicit_matrices(1e3)
    matrix.sort_indices()
    aggregate = agglomerate(coupling_graph(matrix.indptr, matrix.indices, matrix.data))
    level = CoarseLevel(matrix.indptr, matrix.indices, aggregate, omega)
    n, n_coarse = len(aggregate), aggregate.max() + 1
    injection = np.kron(np.eye(n_coarse)[aggregate], np.eye(4))  # (4n, 4 n_coarse)
    dense = matrix.toarray()
    jacobi = np.zeros_like(dense)
    for i in range(n):
        jacobi[4 * i:4 * i + 4, 4 * i:4 * i + 4] = np.linalg.inv(dense[4 * i:4 * i + 4, 4 * i:4 * i + 4])
    P = injection - omega * jacobi @ dense @ injection
    expected = injection.T @ dense @ P
    coarse = level.coarse_matrix(matrix).toarray()
    assert coarse.shape == (4 * n_coarse, 4 * n_coarse)
    assert np.abs(coarse - expected).max() < 1e-12 * np.abs(expected).max()
    rng = np.random.default_rng(5)
    r, e = rng.normal(size=4 * n), rng.normal(size=4 * n_coarse)
    assert np.allclose(level.restrict(r), injection.T @ r) and np.allclose(level.prolong(e), P @ e)


@needs_mkl
@pytest.mark.parametrize("cfl", [10.0, 1e6])
def test_cycle_preconditions_gmres_to_a_tight_tolerance(cfl):
    """Three levels on the small test matrix: one cycle reduces a random residual, and GMRES
    preconditioned by it reaches 1e-8, in fewer iterations than ILU(0)-GMRES needs."""
    (matrix,) = implicit_matrices(cfl)
    hierarchy = multigrid.Hierarchy(coarsest_cells=12)
    hierarchy.factorise(matrix)
    assert len(hierarchy.cells) >= 3 and hierarchy.cells[-1] <= 12
    b = np.random.default_rng(6).normal(size=matrix.shape[0])
    assert np.linalg.norm(b - matrix @ hierarchy.cycle(b)) < 0.5 * np.linalg.norm(b)
    x, iterations, relative = gmres(matrix.dot, hierarchy.cycle, b, 1e-8, 60)
    assert relative <= 1e-8 and np.linalg.norm(matrix @ x - b) <= 2e-8 * np.linalg.norm(b)
    ilu_solver = lu_factors("ilu0", "single")
    ilu_solver.factorise(matrix)
    _, ilu_iterations, _ = gmres(matrix.dot, ilu_solver.ilu.solve, b, 1e-8, 60)
    assert iterations < ilu_iterations


@needs_mkl
def test_multigrid_solves_meet_their_tolerance(monkeypatch):
    """Through the registry, with levels (coarsest 12 cells): |b - A x| <= RTOL |b| at both
    CFL numbers, refactorised on the same agglomeration."""
    monkeypatch.setattr(multigrid, "COARSEST_CELLS", 12)
    solver = lu_factors("multigrid", "single")
    assert isinstance(solver, multigrid.MultigridSolves)
    b = np.random.default_rng(7).normal(size=implicit_matrices(10.0)[0].shape[0])
    for cfl in (10.0, 1e6):
        (matrix,) = implicit_matrices(cfl)
        solver.factorise(matrix)
        x = solver.solve(b)
        assert np.linalg.norm(matrix @ x - b) <= multigrid.RTOL * np.linalg.norm(b)
    assert len(solver.hierarchy.patterns) >= 2 and solver.iterations >= 2


@needs_mkl
def test_cycle_needs_fewer_than_half_the_iterations_of_ilu0():
    """On the cascade with 2x and 4x the cells in each direction (448 and 1,792 cells; levels
    down to 60 cells), GMRES to 1e-6 at CFL 1e4: the cycle needs less than half the iterations of
    ILU(0). It is not mesh-independent: from 1,792 to 7,168 cells it went from 19 to 38 against
    ILU(0)'s 90 to 150+ (measured on this right-hand side), and the two-grid cycle with an exact
    coarse solve took 34 on 7,168 cells: the growth is the two-grid rate's, not the recursion's."""
    for refine in (2, 4):
        (matrix,) = implicit_matrices(1e4, refine=refine)
        b = np.random.default_rng(8).normal(size=matrix.shape[0])
        hierarchy = multigrid.Hierarchy(coarsest_cells=60)
        hierarchy.factorise(matrix)
        ilu_solver = lu_factors("ilu0", "single")
        ilu_solver.factorise(matrix)
        mg_iterations = gmres(matrix.dot, hierarchy.cycle, b, 1e-6, 150)[1]
        ilu_iterations = gmres(matrix.dot, ilu_solver.ilu.solve, b, 1e-6, 150)[1]
        assert mg_iterations < 0.5 * ilu_iterations
