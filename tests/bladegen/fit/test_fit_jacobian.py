"""The fit's Jacobian (bladegen.fit.solve.Problem.jacobian: forward steps at fixed feet, the
stepped splines, leading edges and points of all columns built in batches) against central
differences of the residual itself (every foot projected again).

By the envelope theorem the derivative of a normal distance needs no re-projection, so both
Jacobians approximate the same matrix: the batched one with forward steps of 1e-7 (truncation
error about 1e-7 times the second derivative), the central one with steps of 1e-5 (about 1e-10
times the third). Each column must agree to 1e-5 of its largest entry.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from fit_blades import exported_start

from bladegen.fit.model import SURFACES
from bladegen.fit.solve import Problem

CENTRAL_STEP = 1e-5
AGREEMENT = 1e-5  # of a column's largest entry


@pytest.fixture(scope="module")
def a1_start(paper_cases, tmp_path_factory):
    """The A1 points as `bladegen design` writes them, its throat circle and the fit's starting
    parameters (four nodes per surface)."""
    return exported_start("A1", paper_cases["A1"].blade.cascade, tmp_path_factory.mktemp("a1"))


def _central(problem: Problem, x: np.ndarray) -> np.ndarray:
    columns = []
    for j in range(x.size):
        step = CENTRAL_STEP * max(1.0, abs(x[j]))
        up, down = x.copy(), x.copy()
        up[j] += step
        down[j] -= step
        columns.append((problem.residual(up) - problem.residual(down)) / (2.0 * step))
    return np.stack(columns, axis=1)


@pytest.mark.parametrize("nose", ["paper", "round", "shoulder"], ids=["paper nose", "round nose", "shoulder"])
@pytest.mark.parametrize("fair", [False, True], ids=["distances", "with unfairness rows"])
def test_jacobian_is_the_residuals_derivative(a1_start, nose, fair):
    points, throat, start = a1_start
    if nose == "round":
        start = start.with_leading_edge(start.leading_edge.round_nose())
    if nose == "shoulder":  # a shoulder as the A1 circle's fit has one (mu = 0 would leave the ln w0 columns zero)
        start = start.with_leading_edge(replace(start.leading_edge, shoulder=(-0.05, 0.03, np.log(0.001), np.log(0.004))))
    problem = Problem(points, throat, start, fairness=dict.fromkeys(SURFACES, 0.01) if fair else None)
    x = problem.base[problem.free] + 1e-4 * np.cos(np.arange(problem.free.size))  # off the start, nodes moved
    batched = problem.jacobian(x)
    central = _central(problem, x)
    assert batched.shape == central.shape == (problem.rows(), x.size)
    scale = np.max(np.abs(central), axis=0)
    assert np.all(scale > 0.0)  # every parameter moves some point
    assert np.all(np.max(np.abs(batched - central), axis=0) <= AGREEMENT * scale)

