"""Pseudo-time steppers: the GMRES kernel against a direct solve, and every registered stepper
reaching the same converged plate-cascade flow."""

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerSettings, EulerFlowConditions, pardiso, solve_passage
from solver.euler.implicit import STEPPERS, gmres


def test_gmres_solves_a_nonsymmetric_system():
    """Full Krylov space (n iterations) gives the exact solution; a Jacobi preconditioner is used
    on the right, so the reported residual is the true one (checked against |b - A x|)."""
    rng = np.random.default_rng(3)
    n = 25
    A = np.eye(n) * 4 + rng.normal(size=(n, n)) * 0.3
    b = rng.normal(size=n)
    x, iterations, relative = gmres(lambda v: A @ v, lambda v: v / np.diag(A), b, 1e-12, n)
    assert np.linalg.norm(A @ x - b) / np.linalg.norm(b) == pytest.approx(relative, abs=1e-12)
    assert np.abs(x - np.linalg.solve(A, b)).max() < 1e-10
    x5, _, rel5 = gmres(lambda v: A @ v, lambda v: v, b, 1e-14, 5)
    assert rel5 == pytest.approx(np.linalg.norm(A @ x5 - b) / np.linalg.norm(b), rel=1e-8)


def test_gmres_with_a_single_precision_basis_solves_to_its_tolerance():
    """A float32 basis (the Newton steps' with single-precision factors): the same iterations
    as the float64 basis on a system solved to 1e-4, the reported residual within 1e-6 of the
    true one (the basis vectors' rounding, ~6e-8 each) and the solution within 1e-6 of the
    float64 basis's."""
    rng = np.random.default_rng(5)
    n = 400
    A = np.eye(n) * 4 + rng.normal(size=(n, n)) * 0.1
    b = rng.normal(size=n)
    jacobi = lambda v: (v / np.diag(A)).astype(np.float32)  # a preconditioner of 7 digits, as PARDISO's
    x64, k64, rel64 = gmres(lambda v: A @ v, jacobi, b, 1e-4, 60)
    x32, k32, rel32 = gmres(lambda v: A @ v, jacobi, b, 1e-4, 60, basis_dtype=np.float32)
    true = np.linalg.norm(A @ x32 - b) / np.linalg.norm(b)
    assert k32 == k64 and rel32 <= 1e-4 and abs(true - rel32) < 1e-6
    assert np.abs(x32 - x64).max() < 1e-6 * np.abs(x64).max()


def test_gmres_without_directions_for_a_fixed_preconditioner():
    """flexible=False keeps no directions and makes x = M^-1 V y with one more preconditioner
    solve: for a fixed linear M the same iterations and the same x as the flexible form (to
    round-off, 1e-12), and the reported residual is the true one."""
    rng = np.random.default_rng(6)
    n = 60
    A = np.eye(n) * 4 + rng.normal(size=(n, n)) * 0.3
    b = rng.normal(size=n)
    calls = []
    jacobi = lambda v: calls.append(1) or v / np.diag(A)
    x, k, relative = gmres(lambda v: A @ v, jacobi, b, 1e-10, n)
    flexible_calls = len(calls)
    calls.clear()
    y, m, rel_fixed = gmres(lambda v: A @ v, jacobi, b, 1e-10, n, flexible=False)
    assert m == k and len(calls) == flexible_calls + 1
    assert np.abs(y - x).max() < 1e-12 * np.abs(x).max()
    assert np.linalg.norm(A @ y - b) / np.linalg.norm(b) == pytest.approx(rel_fixed, abs=1e-12)


@pytest.mark.parametrize("stepper", STEPPERS.names())
def test_steppers_reach_the_same_flow(stepper):
    """Unlimited second order (a frozen limiter would depend on the path to the freeze) and the
    residual criterion only: all steppers converge to the same discrete solution (1e-5)."""
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    common = dict(limiter="none", progress=False, tolerance_orders=10, output_tolerance=1e-14)
    reference = solve_passage(mesh, conditions, EulerSettings(**common))
    r = solve_passage(mesh, conditions, EulerSettings(stepper=stepper, **common))
    assert reference.converged and r.converged, r.reason
    assert r.reason.startswith("residual dropped")
    assert abs(r.exit_flow_angle_deg - reference.exit_flow_angle_deg) < 1e-5
    assert np.abs(r.wall.mach_is - reference.wall.mach_is).max() < 1e-5


def test_newton_krylov_ends_with_newton_steps():
    """The default stepper reaches the Newton phase on the plate cascade: fewer factorisations than
    iterations, more preconditioner solves than iterations (GMRES), the last step gains more
    than two orders (the lagged defect correction gains ~0.5 a step here), and it converges on
    the residual criterion before the output one."""
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    r = solve_passage(mesh, conditions, EulerSettings(progress=False))
    assert EulerSettings().stepper == "newton_krylov"
    assert r.converged and r.reason.startswith("residual dropped"), r.reason
    assert r.factorisations < r.iterations < r.linear_solves
    steps = -np.diff(np.log10(r.residual_history))
    assert steps[-1] > 2.0


@pytest.mark.parametrize("stepper", ["newton_krylov", "backward_euler"])
def test_single_and_double_precision_factors_reach_the_same_flow(stepper):
    """The LU's precision changes the path of the iteration at most slightly, not the fixed point:
    the converged exit angle and surface Mach numbers agree to 1e-6."""
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    common = dict(stepper=stepper, limiter="none", progress=False, tolerance_orders=10, output_tolerance=1e-14)
    single = solve_passage(mesh, conditions, EulerSettings(factorisation_precision="single", **common))
    double = solve_passage(mesh, conditions, EulerSettings(factorisation_precision="double", **common))
    assert single.converged and double.converged
    assert abs(single.exit_flow_angle_deg - double.exit_flow_angle_deg) < 1e-6
    assert np.abs(single.wall.mach_is - double.wall.mach_is).max() < 1e-6


@pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")
def test_pardiso_and_superlu_reach_the_same_flow():
    """The LU library changes the path of the iteration at most at round-off, not the fixed point:
    the converged exit angle and surface Mach numbers agree to 1e-6."""
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    common = dict(limiter="none", progress=False, tolerance_orders=10, output_tolerance=1e-14)
    mkl = solve_passage(mesh, conditions, EulerSettings(linear_solver="pardiso", **common))
    superlu = solve_passage(mesh, conditions, EulerSettings(linear_solver="superlu", **common))
    assert mkl.converged and superlu.converged
    assert abs(mkl.exit_flow_angle_deg - superlu.exit_flow_angle_deg) < 1e-6
    assert np.abs(mkl.wall.mach_is - superlu.wall.mach_is).max() < 1e-6


def test_renew_makes_the_next_step_factorise_and_lag_counts_the_steps_on_the_factors():
    """lag is 0 after a step on factors made for it and counts the steps taken on them before (here
    the steps of restarted solves, which keep the factors); after renew() the next step factorises
    at its state (lag 0), and in double precision it is the first step again (same state, same CFL
    number, fresh factors: 1e-12 relative)."""
    from solver.euler.initial import initial_state
    from solver.euler.solve import Passage

    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    settings = EulerSettings(stepper="backward_euler", factorisation_precision="double", progress=False)
    passage = Passage(mesh, conditions, settings)
    stepper, disc = passage.stepper, passage.disc
    U = initial_state(passage.fm.centres, 0.0, 0.0, 0.6, 1.4)
    residual = disc.evaluate(U).residual
    first = stepper.step(U, residual, 10.0, None)
    assert (stepper.factorisations, stepper.lag) == (1, 0)
    for lag in (1, 2):
        stepper.restart()
        stepper.step(U, residual, 10.0, None)
        assert (stepper.factorisations, stepper.lag) == (0, lag)
    stepper.renew()
    renewed = stepper.step(U, residual, 10.0, None)
    assert (stepper.factorisations, stepper.lag) == (1, 0)
    assert np.abs(renewed - first).max() < 1e-12 * np.abs(first).max()


@pytest.mark.parametrize("linear_solver", ["auto", "superlu"])
def test_single_precision_factors_get_the_jacobian_assembled_in_single_precision(linear_solver):
    """The factors name the precision the matrix is assembled in: float32 for single-precision LU
    factors, whose values then need no float64 copy; those values are the float64 assembly's to
    float32 accumulation error (each block value the sum of at most a few face contributions,
    summed in float32: a few ulps, 1e-6 of the largest |value| bounds it with margin), and PARDISO
    factorises them without a copy (and solves to a backward error below 1e-4, single precision
    without refinement). Double-precision factors get the float64 matrix, unchanged."""
    from solver.euler.initial import initial_state
    from solver.euler.solve import Passage

    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    for precision, dtype in (("single", np.float32), ("double", np.float64)):
        passage = Passage(mesh, conditions, EulerSettings(linear_solver=linear_solver,
                                                          factorisation_precision=precision, progress=False))
        assert passage.stepper.factors.matrix_dtype == dtype
    assembler = passage.stepper.assembler
    U = initial_state(passage.fm.centres, 0.0, 0.0, 0.6, 1.4)
    U = U * (1.0 + 0.05 * np.sin(np.arange(U.size)).reshape(U.shape))  # not uniform: every block non-zero
    diagonal = np.linspace(1.0, 2.0, passage.fm.n_cells)
    double = assembler.matrix(U, diagonal, 0.75)
    single = assembler.matrix(U, diagonal, 0.75, np.float32)
    assert double.dtype == np.float64 and single.dtype == np.float32
    assert np.array_equal(single.indices, double.indices) and np.array_equal(single.indptr, double.indptr)
    assert np.abs(single.data - double.data).max() < 1e-6 * np.abs(double.data).max()
    if pardiso.available():
        lu = pardiso.PardisoLU(np.float32)
        lu.factorise(single)
        assert np.shares_memory(lu.values, single.data)
        b = np.cos(np.arange(double.shape[0]))
        x = lu.solve(b)
        assert np.linalg.norm(double @ x - b) < 1e-4 * np.linalg.norm(b)


def test_a_frozen_limiter_lets_newton_begin_earlier():
    """At 2.2 orders below the first residual and CFL 500 (below NEWTON_ORDERS and NEWTON_CFL) the
    default stepper takes backward-Euler steps (a lag, no GMRES); once told the limiter is frozen it takes
    a Newton step there (lag None: FROZEN_NEWTON_ORDERS 2, FROZEN_NEWTON_CFL 300); after restart()
    the usual entry again."""
    from solver.euler.implicit import FROZEN_NEWTON_CFL, FROZEN_NEWTON_ORDERS, NEWTON_CFL, NEWTON_ORDERS
    from solver.euler.initial import initial_state
    from solver.euler.krylov import norm
    from solver.euler.solve import Passage

    assert FROZEN_NEWTON_ORDERS < 2.2 < NEWTON_ORDERS and FROZEN_NEWTON_CFL < 500.0 < NEWTON_CFL
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    conditions = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
    passage = Passage(mesh, conditions, EulerSettings(progress=False, linear_solver="superlu"))
    stepper, disc = passage.stepper, passage.disc
    U = initial_state(passage.fm.centres, 0.0, 0.0, 0.6, 1.4)
    residual = disc.evaluate(U).residual
    first = norm(residual[:, 0] / passage.fm.areas) * 10.0 ** 2.2
    function = lambda V: disc.evaluate(V).residual
    stepper.measure_from(first)
    stepper.step(U, residual, 500.0, function)
    stepper.step(U, residual, 500.0, function)
    assert stepper.lag is not None and stepper.krylov_iterations == 0
    stepper.limiter_frozen()
    stepper.step(U, residual, 500.0, function)
    assert stepper.lag is None and stepper.krylov_iterations > 0
    stepper.restart()
    stepper.measure_from(first)
    stepper.step(U, residual, 500.0, function)
    stepper.step(U, residual, 500.0, function)
    assert stepper.lag is not None
