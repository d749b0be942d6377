"""The solve's `stall` and `restart` (bladegen.fit.solve.solve), which the node refinement's trials use
(bladegen.fit.refine.CANDIDATE_STALL, one run): in restarted runs (the default) a run of the
Levenberg-Marquardt solver that lowers the misfit by less than that fraction ends the solve, and a stall
below the solve's own RESTARTED_STALL changes nothing; in one run (restart None) CHUNK evaluations that
lower it by less than the stall given end it."""

from __future__ import annotations

import numpy as np
import pytest
from fit_blades import exported

from bladegen.fit.model import ThroatCircle
from bladegen.fit.solve import CHUNK, RESTARTED_STALL, solve
from bladegen.fit.start import start_parameters
from bladegen.fit.throat import measure_throat


@pytest.fixture(scope="module")
def noisy_a1(paper_cases, tmp_path_factory):
    """A1's exported points with Gaussian noise of 1e-4 b (seed 0), the throat circle and the
    starting parameters with 6 / 4 nodes: a solve that takes more than two runs."""
    suction, pressure = exported("A1", tmp_path_factory.mktemp("a1"))
    cascade = paper_cases["A1"].blade.cascade
    centre = pressure[-1] + np.array([0.0, cascade.resolved_pitch])
    measured = measure_throat(suction, centre)
    rng = np.random.default_rng(0)
    points = {"suction": suction.copy(), "pressure": pressure.copy()}
    for p in points.values():
        p[1:-1] += 1e-4 * rng.standard_normal(p[1:-1].shape)
    start = start_parameters(points["suction"], points["pressure"], (6, 4), measured.index, cascade.inlet_angle)
    return points, ThroatCircle(centre, measured.radius), start


@pytest.mark.parametrize("restart", [CHUNK, None])
def test_a_large_stall_ends_the_solve_at_the_run_that_gains_less(noisy_a1, restart):
    """Restarted (the default) the full solve converges by ftol after 65 evaluations, in one run (restart None)
    after 57 (measured); with stall 0.5 its second run, or second CHUNK of evaluations, (which gains far less
    than half) ends it at 2 CHUNK evaluations, and the misfit is the full one's to 1e-6 (relative; measured
    1.3e-7 and 3e-8 restarted): the runs after it gain nothing a candidate's comparison sees."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start, restart=restart)
    loose = solve(points, throat, start, stall=0.5, restart=restart)
    assert full.evaluations > 2 * CHUNK
    assert loose.evaluations == 2 * CHUNK
    assert loose.message.startswith("stalled") and "0.5" in loose.message
    for name in ("suction", "pressure"):
        assert loose.cost(name) == pytest.approx(full.cost(name), rel=1e-6)


def test_a_stall_below_the_solves_own_changes_nothing(noisy_a1):
    """stall < RESTARTED_STALL: the solve's own RESTARTED_STALL applies, the same solution bit for bit."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start)
    same = solve(points, throat, start, stall=0.1 * RESTARTED_STALL)
    assert same.evaluations == full.evaluations
    assert np.array_equal(same.parameters.vector(), full.parameters.vector())


def test_one_run_and_restarted_runs_reach_the_same_minimum(noisy_a1):
    """One run and runs restarted every CHUNK evaluations (the default) both converge (ftol), to the same
    total misfit within 1e-3 relative, bladegen.fit.solve.STALL: two points of the valley along which such a
    fit creeps (measured by task NA: 57 evaluations and 3.5526e-4 b^2 in one run, 65 and 3.5542e-4 restarted)."""
    points, throat, start = noisy_a1
    one = solve(points, throat, start, restart=None)
    restarted = solve(points, throat, start)
    assert one.message.startswith("`ftol`") and restarted.message.startswith("`ftol`")
    total = {fit: sum(solution.cost(name) for name in points) for fit, solution in (("one", one), ("restarted", restarted))}
    assert total["restarted"] == pytest.approx(total["one"], rel=1e-3)
