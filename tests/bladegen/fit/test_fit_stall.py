"""The solve's `stall` and `restart` (bladegen.fit.solve.solve), which the node refinement's trials
(bladegen.fit.refine.CANDIDATE_STALL) and the joined solves (bladegen.fit.engine.JOINED_STALL, JOINED_RESTART)
use: CHUNK evaluations of the Levenberg-Marquardt solver that lower the misfit by less than that fraction
end the solve."""

from __future__ import annotations

import numpy as np
import pytest
from fit_blades import exported

from bladegen.fit.model import ThroatCircle
from bladegen.fit.solve import CHUNK, solve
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


def test_a_large_stall_ends_the_solve_at_the_run_that_gains_less(noisy_a1):
    """The full solve converges by ftol after 57 evaluations (measured); with stall 0.5 its second CHUNK
    of evaluations (which gains far less than half) ends it at 2 CHUNK evaluations, and the misfit is the full
    one's to 1e-6 (relative; measured 1.7e-7 and 2e-8): the evaluations after it gain nothing a candidate's
    comparison sees."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start)
    loose = solve(points, throat, start, stall=0.5)
    assert full.evaluations > 2 * CHUNK
    assert loose.evaluations == 2 * CHUNK
    assert loose.message.startswith("stalled") and "0.5" in loose.message
    for name in ("suction", "pressure"):
        assert loose.cost(name) == pytest.approx(full.cost(name), rel=1e-6)


def test_a_smaller_stall_solves_on(noisy_a1):
    """The stall given replaces the solve's own STALL: with stall 1e-6 the solve runs at least as long and
    ends no higher (the same bits where both converge before either stall test ends them)."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start)
    tight = solve(points, throat, start, stall=1e-6)
    assert tight.evaluations >= full.evaluations
    assert sum(tight.cost(n) for n in points) <= sum(full.cost(n) for n in points)


def test_restarted_runs_reach_the_same_minimum(noisy_a1):
    """One Levenberg-Marquardt run (the default) and runs restarted every CHUNK evaluations (the joined
    solves', bladegen.fit.engine.JOINED_RESTART) both converge (ftol), to the same total misfit within 1e-3
    relative, the solve's STALL: two points of the valley along which such a fit creeps (measured: 57
    evaluations and 3.5526e-4 b^2 in one run, 65 and 3.5542e-4 restarted)."""
    points, throat, start = noisy_a1
    one = solve(points, throat, start)
    restarted = solve(points, throat, start, restart=CHUNK)
    assert one.message.startswith("`ftol`") and restarted.message.startswith("`ftol`")
    total = {fit: sum(solution.cost(name) for name in points) for fit, solution in (("one", one), ("restarted", restarted))}
    assert total["restarted"] == pytest.approx(total["one"], rel=1e-3)
