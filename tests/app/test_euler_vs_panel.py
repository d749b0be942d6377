"""Two independent solvers on one blade: at a low exit Mach number the compressible Euler solution
and the incompressible panel method must give the same surface speeds.

A2, medium mesh, isentropic exit Mach 0.20 (inlet ~0.07): compressibility changes the speed
ratios by O(M^2) ~ 1 %, so the floor of the issue, 2 % of V2, leaves room for it and for the
discretisation errors of both. Speeds from the Euler wall pressure by the isentropic relation,
V/V2 = f(M)/f(M2), f(M) = M / sqrt(1 + (gamma-1)/2 M^2); compared over 0.05 < x < 0.95 (the
stagnation point and the trailing edge, where the panel method's TE node is known to be off,
are left out), at the Euler wall faces, the panel values interpolated in arc length.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import CASES

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import evaluate

EXIT_MACH = 0.20

pytestmark = pytest.mark.slow  # Euler on the medium mesh


@pytest.fixture(scope="module")
def both():
    case = load_case(CASES / "A2")
    case = dataclasses.replace(case, flow=dataclasses.replace(case.flow, exit_mach=EXIT_MACH))
    return evaluate(case, "euler", "medium").solution, evaluate(case, "panel", "medium").solution


def test_surface_speeds_agree_within_two_percent(both):
    euler, panel = both
    assert euler.summary.converged
    f = lambda m: m / np.sqrt(1.0 + 0.2 * m**2)
    for name in ("suction", "pressure"):
        e, p = euler.surfaces[name], panel.surfaces[name]
        v_euler = f(e.mach_is) / f(EXIT_MACH)
        v_panel = np.interp(e.s, p.s, p.extra["v_over_v2"])
        inside = (e.x > 0.05) & (e.x < 0.95)
        assert np.max(np.abs(v_euler - v_panel)[inside]) < 0.02, name


def test_exit_angles_agree(both):
    euler, panel = both
    assert abs(euler.summary.exit_flow_angle_deg - panel.summary.exit_flow_angle_deg) < 0.5
