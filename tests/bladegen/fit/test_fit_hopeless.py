"""The refinement's prediction of a trial (bladegen.fit.refine.hopeless, bladegen.fit.solve.gauss_newton_costs):
one Gauss-Newton step from a start near a fit recovers that fit's misfit, so a start that only
needs to settle is not called hopeless, and one that cannot come back is."""

from __future__ import annotations

import numpy as np
import pytest
from fit_blades import exported

from bladegen.fit.model import ThroatCircle
from bladegen.fit.refine import hopeless
from bladegen.fit.solve import gauss_newton_costs, solve
from bladegen.fit.start import start_parameters
from bladegen.fit.strategy import fit_parameters
from bladegen.fit.throat import measure_throat


@pytest.fixture(scope="module")
def a1_fit(paper_cases, tmp_path_factory):
    """The A1 points as `bladegen design` writes them, the throat circle and their 4-node fit
    (bladegen.fit.strategy: the blade itself, to the points' 10 decimals)."""
    suction, pressure = exported("A1", tmp_path_factory.mktemp("a1"))
    cascade = paper_cases["A1"].blade.cascade
    centre = pressure[-1] + np.array([0.0, cascade.resolved_pitch])
    measured = measure_throat(suction, centre)
    throat = ThroatCircle(centre, measured.radius)
    points = {"suction": suction, "pressure": pressure}
    start = start_parameters(suction, pressure, (4, 4), measured.index, cascade.inlet_angle)
    return points, throat, fit_parameters(points, throat, start)


def _moved(fit, offset: float):
    """The fit with the suction surface's second node moved by `offset` [b] in y, not solved."""
    points, throat, solution = fit
    spline = solution.parameters.suction
    nodes = spline.nodes.copy()
    nodes[1, 1] += offset
    params = solution.parameters.with_spline("suction", type(spline)(nodes, spline.start_angle, spline.start_curvature,
                                                                     spline.end_angle, spline.throat_index))
    return solve(points, throat, params, max_evaluations=0)


def test_step_recovers_the_fit(a1_fit):
    """A node moved by 1e-4 b: the start's suction misfit rises from the fit's 3e-19 to 8e-7 b^2;
    the step predicts the fit's to within 1e-3 of that rise (measured: 1e-13 b^2), so the start
    is not hopeless."""
    points, throat, solution = a1_fit
    moved = _moved(a1_fit, 1e-4)
    rise = moved.cost("suction") - solution.cost("suction")
    assert rise > 1e3 * solution.cost("suction")
    predicted = gauss_newton_costs(points, throat, moved.parameters)
    assert abs(predicted["suction"] - solution.cost("suction")) < 1e-3 * rise
    assert not hopeless(points, throat, moved, moved, "suction")


def test_far_start_is_hopeless(a1_fit):
    """A node moved by 0.05 b (the suction surface bent away): the step lowers the start's misfit
    (0.16 b^2) but stays far above the fit's (measured: 3.9e-3 b^2), so the start is hopeless."""
    points, throat, solution = a1_fit
    far = _moved(a1_fit, 0.05)
    predicted = gauss_newton_costs(points, throat, far.parameters)["suction"]
    assert 1e3 * solution.cost("suction") < predicted < far.cost("suction")
    assert hopeless(points, throat, far, solution, "suction")
