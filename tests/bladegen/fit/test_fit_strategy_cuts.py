"""The fit's strategy skips work that cannot change its answer (issue 24, fast fits): the round-nose
try where the 4-node fit's leading edge has not found the nose (bladegen.fit.refine.nose_found: its
delta outside the case key's range, as the real A2 file's delta = 430), and a fresh refit of the
refinement where the surface's RMS deviation is already within the tolerance
(bladegen.fit.refine.fresh_worth_trying), and stages 3-4 of a fit whose caller only compares with it once
it has lost the nose (bladegen.fit.strategy.fit_leading_edges `lost`, the first fit of the warm route).
Checked on A1 as `bladegen design` writes it (its 4-node fit is the blade itself to the points' 10 decimals)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fit_blades import exported

from bladegen.fit.refine import nose_found
from bladegen.fit.model import ThroatCircle
from bladegen.fit.refine import FRESH_ABOVE, deviations, fresh_worth_trying
from bladegen.fit.start import start_parameters
from bladegen.fit.strategy import fit_leading_edges, fit_splines
from bladegen.fit.throat import measure_throat
from bladegen.parse import ROOT_THICKNESS_RANGE


@pytest.fixture(scope="module")
def a1_splines(paper_cases, tmp_path_factory):
    """(points, throat circle, bladegen.fit.strategy.Splines) of A1 as `bladegen design` writes it, 4 nodes."""
    suction, pressure = exported("A1", tmp_path_factory.mktemp("a1"))
    cascade = paper_cases["A1"].blade.cascade
    centre = pressure[-1] + np.array([0.0, cascade.resolved_pitch])
    measured = measure_throat(suction, centre)
    points = {"suction": suction, "pressure": pressure}
    throat = ThroatCircle(centre, measured.radius)
    start = start_parameters(suction, pressure, (4, 4), measured.index, cascade.inlet_angle)
    return points, throat, fit_splines(points, throat, start)


@pytest.fixture(scope="module")
def a1_fit(a1_splines):
    return fit_leading_edges(*a1_splines)  # stages 1-4: bladegen.fit.strategy.fit_parameters


def _with_delta(solution, delta: float):
    params = solution.parameters
    return replace(solution, parameters=params.with_leading_edge(replace(params.leading_edge, root_thickness=delta)))


def test_a_fitted_nose_is_found(a1_fit):
    delta = a1_fit.parameters.leading_edge.root_thickness
    assert delta in ROOT_THICKNESS_RANGE and nose_found(a1_fit)


@pytest.mark.parametrize("delta", [430.2, -71.8, 0.0, ROOT_THICKNESS_RANGE.hi])  # real A2's and A2-with-a-circle's
def test_a_leading_edge_outside_the_key_range_has_not_found_the_nose(a1_fit, delta):
    assert not nose_found(_with_delta(a1_fit, delta))


def test_a_fresh_fit_only_above_the_tolerance_and_the_scatter(a1_fit):
    rms = deviations(a1_fit, "suction")[1]
    assert 0.0 < rms < 1e-8  # the blade itself
    assert fresh_worth_trying(a1_fit, "suction", 0.0, 0.5 * rms)
    assert not fresh_worth_trying(a1_fit, "suction", 0.0, 2.0 * rms)  # within the tolerance
    assert not fresh_worth_trying(a1_fit, "suction", rms / FRESH_ABOVE, 0.5 * rms)  # at the scatter



def test_a_fit_lost_after_stage_2_is_not_solved_on(a1_splines):
    seen = []
    stopped = fit_leading_edges(*a1_splines, lost=lambda params: seen.append(params) or True)
    assert len(seen) == 1 and np.array_equal(seen[0].vector(), stopped.parameters.vector())
    assert stopped.evaluations == 0  # returned as stage 2 left it, no stage 3-4 solve
    full = fit_leading_edges(*a1_splines)
    assert full.evaluations > 0 and sum(full.cost(n) for n in full.feet) < sum(stopped.cost(n) for n in stopped.feet)


def test_a_fit_not_lost_after_stage_2_is_the_whole_fit(a1_splines):
    kept = fit_leading_edges(*a1_splines, lost=lambda fit: False)
    assert np.array_equal(kept.parameters.vector(), fit_leading_edges(*a1_splines).parameters.vector())
