"""The refinement's warm route (bladegen.fit.refine.WARM_SCATTER) on the real A2 file (tests/helpers/real_blade.py:
404 points in mm rounded to 0.01 mm, a circular rounded trailing edge of radius 0.01 b): its 4-node fit has lost
the nose and the points scatter at 0.58 times the tolerance, so the trials skip the follow solve. The fit must be
at least as good as the follow route's (main 369fb4b, bench_fit --real: 8 / 4 nodes, largest deviation
3.06e-4 / 1.93e-4 b, the rounding kept): no more nodes, the largest deviation no more than 5 % above it, and the
file's rounding kept as the fitted circle (the joined fit's start, bladegen.fit.engine.arc_start; measured
8 / 4 nodes, 1.60e-4 / 1.38e-4 b, 2,791 residual evaluations against 4,779). Its 4-node fit is not solved on
once it has lost the nose after stage 2 (bladegen.fit.engine, step 3)."""

from __future__ import annotations

import pytest
from test_fit_real_file import _assert_rounding_kept, _fitted_file

import bladegen.fit.engine as engine
import bladegen.fit.refine as refine
from bladegen.fit.concurrent import WORKERS_VARIABLE

pytestmark = pytest.mark.slow  # one fit of the real A2 file: about 20 s CPU

FOLLOW_ROUTE = {"suction": (8, 3.06e-4), "pressure": (4, 1.93e-4)}  # (nodes, largest deviation [b]) on main
WITHIN = 1.05


@pytest.fixture(scope="module")
def a2_real(paper_cases, paper_blades, tmp_path_factory):
    routes, staged = [], []  # warm_route's answers; (asked to stop when lost, the fit) of each staged fit
    original, fit_leading_edges = refine.warm_route, engine.fit_leading_edges

    def recorded(*args):
        routes.append(original(*args))
        return routes[-1]

    def staged_fit(*args, lost=None, **options):
        staged.append((lost is not None, fit_leading_edges(*args, lost=lost, **options)))
        return staged[-1][1]

    with pytest.MonkeyPatch.context() as patch:
        # one process: a fit computed ahead on a worker (bladegen.fit.concurrent) would not be recorded here
        patch.setenv(WORKERS_VARIABLE, "1")
        patch.setattr(refine, "warm_route", recorded)
        patch.setattr(engine, "fit_leading_edges", staged_fit)
        fitted = _fitted_file("A2", paper_cases, paper_blades, tmp_path_factory)
    return routes, fitted, staged


def test_the_warm_route_is_taken(a2_real):
    routes, _, _ = a2_real
    assert routes == [True]


def test_the_first_fit_stops_when_it_has_lost_the_nose(a2_real):
    _, _, staged = a2_real
    (asked, first), (asked_fresh, fresh) = staged[:2]  # the 4-node fit, then the warm route's fresh (5, 4) fit
    assert asked and first.evaluations == 0 and not refine.nose_found(first)  # stages 3-4 not run
    assert not asked_fresh and fresh.evaluations > 0 and refine.nose_found(fresh)


def test_at_least_as_good_as_the_follow_route(a2_real):
    _, (_, _, report), _ = a2_real
    for name, (nodes, largest) in FOLLOW_ROUTE.items():
        surface = report["surfaces"][name]
        assert len(surface["nodes"]) <= nodes
        assert surface["max_deviation"] <= WITHIN * largest


def test_the_rounding_is_kept(a2_real):
    _, fitted, _ = a2_real
    _assert_rounding_kept(*fitted)
