"""The solve's `stall` (bladegen.fit.solve.solve), which the node refinement's trials use
(bladegen.fit.refine.CANDIDATE_STALL): a run of the Levenberg-Marquardt solver that lowers the misfit
by less than that fraction ends the solve, a stall below the solve's own STALL changes nothing."""

from __future__ import annotations

import numpy as np
import pytest
from fit_blades import exported

from bladegen.fit.model import ThroatCircle
from bladegen.fit.solve import CHUNK, STALL, solve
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
    """The full solve converges by ftol after 65 evaluations (measured); with stall 0.5 its second run
    (which gains far less than half) ends it at 2 CHUNK evaluations, and the misfit is the full one's
    to 1e-6 (relative; measured 1.3e-7 and 3e-8): the runs after it gain nothing a candidate's comparison sees."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start)
    loose = solve(points, throat, start, stall=0.5)
    assert full.evaluations > 2 * CHUNK
    assert loose.evaluations == 2 * CHUNK
    assert loose.message.startswith("stalled") and "0.5" in loose.message
    for name in ("suction", "pressure"):
        assert loose.cost(name) == pytest.approx(full.cost(name), rel=1e-6)


def test_a_stall_below_the_solves_own_changes_nothing(noisy_a1):
    """stall < STALL: the solve's own STALL applies, the same solution bit for bit."""
    points, throat, start = noisy_a1
    full = solve(points, throat, start)
    same = solve(points, throat, start, stall=0.1 * STALL)
    assert same.evaluations == full.evaluations
    assert np.array_equal(same.parameters.vector(), full.parameters.vector())
