"""Restricted additive Schwarz (``schwarz.py``): the parts cover every cell once, the overlap grows
them, the operator is sum_i R~_i^T A_i^-1 R_i (checked against dense inverses), one subdomain is
the LU solve, it preconditions GMRES to tight tolerances, and a Schwarz-preconditioned solve of a
small passage reaches the flow of PARDISO's."""

import numpy as np
import pytest
from helpers.implicit_matrices import implicit_matrices
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerFlowConditions, EulerInputError, EulerSettings, solve_passage
from solver.euler import schwarz
from solver.euler.factors import lu_factors
from solver.euler.krylov import gmres
from solver.euler.schwarz import SchwarzFactors, SchwarzSettings

pytest.importorskip("pymetis", reason="the fast extra (pymetis) is not installed")


def _matrix(refine=3, cfl=1e4):
    (matrix,) = implicit_matrices(cfl, refine=refine)
    return matrix


def test_parts_own_every_unknown_once_and_the_overlap_grows_them():
    """1,008 cells in parts of ~100: the owned unknowns of all subdomains are a permutation of all
    unknowns; without overlap a subdomain is its part, each layer adds cells, and every grown
    subdomain holds its own cells."""
    matrix = _matrix()
    grown = {}
    for overlap in (0, 1, 2):
        lu = SchwarzFactors("double", SchwarzSettings(100, overlap))
        lu.factorise(matrix)
        parts = lu.subdomains
        assert len(parts) == int(np.ceil(matrix.shape[0] / 4 / 100))
        owned = np.concatenate([p.owned_global for p in parts])
        assert np.array_equal(np.sort(owned), np.arange(matrix.shape[0]))
        for p in parts:
            assert np.array_equal(p.unknowns[p.owned_local], p.owned_global)
        grown[overlap] = sum(len(p.unknowns) for p in parts)
    assert grown[0] == matrix.shape[0] < grown[1] < grown[2]


def test_the_operator_is_the_restricted_sum_of_subdomain_inverses():
    """M^-1 b against sum_i R~_i^T inv(A_i) R_i b made from dense inverses of the matrix's blocks
    (an independent construction), 448 cells in five parts: 1e-10 relative in double precision
    (round-off of the two solves of ~500 unknowns), 1e-4 in single (PARDISO's single-precision backward error is
    2-4e-4 without refinement, times the condition of the blocks)."""
    matrix = _matrix(refine=2)
    dense = matrix.toarray()
    b = np.random.default_rng(3).normal(size=matrix.shape[0])
    for precision, tolerance in (("double", 1e-10), ("single", 1e-4)):
        lu = SchwarzFactors(precision, SchwarzSettings(100, 1))
        lu.factorise(matrix)
        expected = np.zeros_like(b)
        for p in lu.subdomains:
            local = np.linalg.solve(dense[np.ix_(p.unknowns, p.unknowns)], b[p.unknowns])
            expected[p.owned_global] = local[p.owned_local]
        x = lu.solve(b)
        assert x.dtype == np.float64
        assert np.linalg.norm(x - expected) <= tolerance * np.linalg.norm(expected)


def test_the_coarse_correction_is_the_galerkin_two_level_operator():
    """With the coarse space: M^-1 b = C b + M_RAS^-1 (b - A C b), C = R0^T (R0 A R0^T)^-1 R0 with
    R0 the sums over each part's cells, built here densely from the parts of the solver's own
    partition: 1e-10 relative in double precision."""
    matrix = _matrix(refine=2)
    dense = matrix.toarray()
    b = np.random.default_rng(6).normal(size=matrix.shape[0])
    lu = SchwarzFactors("double", SchwarzSettings(100, 1, coarse=True))
    lu.factorise(matrix)
    R0 = np.zeros((4 * len(lu.subdomains), matrix.shape[0]))
    for number, p in enumerate(lu.subdomains):
        for k in range(4):
            R0[4 * number + k, p.owned_global[k::4]] = 1.0
    coarse = R0.T @ np.linalg.solve(R0 @ dense @ R0.T, R0 @ b)
    residual = b - dense @ coarse
    expected = coarse.copy()
    for p in lu.subdomains:
        local = np.linalg.solve(dense[np.ix_(p.unknowns, p.unknowns)], residual[p.unknowns])
        expected[p.owned_global] += local[p.owned_local]
    assert np.linalg.norm(lu.solve(b) - expected) <= 1e-10 * np.linalg.norm(expected)


def test_the_coarse_correction_keeps_the_iterations_from_growing_with_the_parts():
    """GMRES to 1e-6 at CFL 1e4 on 4,032 cells in 41 parts of ~100, one layer of overlap: with
    the coarse correction in fewer than 0.7 times the iterations of one level (measured: 42
    against 85; on 1,008 cells in 11 parts 29 against 46, so the one-level count grows with the
    parts and the two-level one much less)."""
    matrix = _matrix(refine=6)
    b = np.random.default_rng(0).normal(size=matrix.shape[0])
    iterations = {}
    for coarse in (False, True):
        lu = SchwarzFactors("single", SchwarzSettings(100, 1, coarse))
        lu.factorise(matrix)
        x, iterations[coarse], relative = gmres(matrix.dot, lu.solve, b, 1e-6, 300)
        assert relative <= 1e-6 and len(lu.subdomains) == 41
    assert iterations[True] < 0.7 * iterations[False]


def test_one_subdomain_is_the_lu_solve_and_refactorises_on_the_pattern():
    """Fewer cells than subdomain_cells: one subdomain, M^-1 = A^-1 (|A x - b| / |b| < 1e-12 in
    double precision), for both matrices of one pattern (the decomposition made once)."""
    b = np.random.default_rng(4).normal(size=implicit_matrices(10.0)[0].shape[0])
    lu = SchwarzFactors("double", SchwarzSettings(10_000, 2))
    for matrix in implicit_matrices(10.0, 1e6):
        lu.factorise(matrix)
        assert len(lu.subdomains) == 1
        assert np.linalg.norm(matrix @ lu.solve(b) - b) < 1e-12 * np.linalg.norm(b)


def test_it_preconditions_gmres_and_the_overlap_helps():
    """GMRES to 1e-8 on the 1,008-cell matrix at CFL 1e4 with ten subdomains: converged, the true
    residual within 10x of the estimate's tolerance (single-precision subdomain factors), and with
    two layers of overlap in fewer iterations than without (block Jacobi on the parts)."""
    matrix = _matrix()
    b = np.random.default_rng(5).normal(size=matrix.shape[0])
    iterations = {}
    for overlap in (0, 2):
        lu = SchwarzFactors("single", SchwarzSettings(100, overlap))
        lu.factorise(matrix)
        x, iterations[overlap], relative = gmres(matrix.dot, lu.solve, b, 1e-8, 200)
        assert relative <= 1e-8
        assert np.linalg.norm(matrix @ x - b) <= 1e-7 * np.linalg.norm(b)
    assert iterations[2] < iterations[0]


@pytest.mark.parametrize("cells, overlap, match", [(0, 1, "subdomain_cells = 0"), (2.5, 1, "subdomain_cells = 2.5"),
                                                   (100, -1, "overlap = -1"), (100, 1.0, "overlap = 1.0")])
def test_bad_settings_are_refused_by_name(cells, overlap, match):
    with pytest.raises(EulerInputError, match=match):
        SchwarzSettings(cells, overlap)
    with pytest.raises(EulerInputError, match="coarse = 'yes'"):
        SchwarzSettings(100, 1, "yes")


def test_registered_by_name():
    assert isinstance(lu_factors("schwarz", "single"), SchwarzFactors)
    assert EulerSettings(linear_solver="schwarz").linear_solver == "schwarz"


def test_a_schwarz_solve_reaches_the_lu_solves_flow(monkeypatch):
    """A cascade of 512 cells in parts of 100 (6 subdomains, one layer of overlap) against the
    LU ("auto": PARDISO, SuperLU without MKL), limiter off, 10 orders: both converge and the exit
    angle and surface Mach numbers agree to 1e-6. The preconditioner sets the path, not the fixed
    point R(U) = 0: at 10 orders the residual left is ~1e-10 of the first, so the states differ
    by that times the inverse Jacobian's norm; 1e-6 is the solver's output tolerance."""
    monkeypatch.setattr(schwarz, "SUBDOMAIN_CELLS", 100)
    monkeypatch.setattr(schwarz, "OVERLAP", 1)
    mesh = plate_cascade(n_up=8, n_blade=16, n_down=8, ny=8, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    lu, ras = (solve_passage(mesh, conditions, EulerSettings(linear_solver=name, limiter="none", progress=False,
                                                             tolerance_orders=10, output_tolerance=1e-14))
               for name in ("auto", "schwarz"))
    assert lu.converged and ras.converged and lu.cells == 512
    assert abs(lu.exit_flow_angle_deg - ras.exit_flow_angle_deg) < 1e-6
    assert np.abs(lu.wall.mach_is - ras.wall.mach_is).max() < 1e-6
