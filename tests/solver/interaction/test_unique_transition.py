"""The coupled answer is the case's, not Newton's path's (issue 21): solved from starts with
transition seeded upstream and downstream of the start's own (solve.initial_iterate), the same
case gives the same drag and the same transition stations, with N_crit reached inside each
side's transition interval; kinds that cannot settle are flagged (solver.interaction.newton)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.naca import naca

from solver.boundary_layer import ViscousConditions
from solver.interaction import InteractionSettings, solve_coupled
from solver.interaction import solve as solve_module
from solver.interaction.isolated import mean_angle_flow
from solver.interaction.newton import Coupling
from solver.interaction.stations import LAMINAR, TURBULENT

PITCH = 20.0


def seeded(shift: int):
    """solve.initial_iterate with each blade side's transition ``shift`` stations downstream of the
    start's (upstream if negative): the new laminar stations take the N of the last laminar one,
    the new turbulent ones S = 0.07 (the start's turbulent value)."""
    original = solve_module.initial_iterate

    def start(coupling, xi, reynolds):
        it = original(coupling, xi, reynolds)
        for b in (0, 1):
            ids = np.flatnonzero(coupling.layout.branch == b)
            first = int(np.argmax(it.kind[ids] != LAMINAR))
            if shift > 0:
                moved = ids[first:min(first + shift, ids.size - 1)]
                it.kind[moved], it.c3[moved] = LAMINAR, it.c3[ids[first - 1]]
            else:
                moved = ids[max(first + shift, 1):first]
                it.kind[moved], it.c3[moved] = TURBULENT, 0.07
        return it
    return start


def isolated(section: str, reynolds: float, alpha: float):
    """The coupled solution of the isolated airfoil at the inviscid solution's vector-mean angle
    alpha (a cascade of pitch 20 chords, solver.interaction.isolated)."""
    upper, lower = naca(section)
    settings = InteractionSettings(n_crit=9.0)
    flow = mean_angle_flow(upper, lower, alpha, PITCH, settings.panel_points)
    c = ViscousConditions(reynolds=reynolds * flow.v2_over_vm, turbulence_intensity=0.07, exit_mach=0.01,
                          pitch=PITCH, exit_angle=flow.exit_angle)
    return solve_coupled(upper, lower, flow.inlet_angle, PITCH, c, settings)


@pytest.mark.parametrize("section, reynolds, alpha", [
    ("0012", 3e6, 6.0),   # before: 0.0073076 (the kinds held after 12 moves) or 0.0073436 by the start
    ("0012", 3e5, 6.0),   # before: the stations of node 72 or of panel 71 by the start, CD 3e-5 apart
])
def test_the_answer_does_not_depend_on_where_transition_starts(monkeypatch, section, reynolds, alpha):
    """From the start's transition, 4 stations downstream and 3 upstream of it: converged, CD the same
    to 1e-6 relative (before, validation/coupled_xfoil.py's 24 cases so started: up to 7 % apart) (the Newton tolerance is 1e-6 on the step, and its last steps converge
    quadratically: measured 10 digits the same), the same laminar, turbulent and separated stations,
    and on each side N_crit reached strictly inside the transition interval (the solution's
    transition point between two stations, not held at either: w = 0 or 1 would put it on one)."""
    answers = []
    for shift in (0, 4, -3):
        monkeypatch.setattr(solve_module, "initial_iterate", seeded(shift))
        r = isolated(section, reynolds, alpha)
        assert r.converged, (shift, r.message)
        answers.append(r)
    reference = answers[0]
    for r in answers[1:]:
        assert r.drag_coefficient == pytest.approx(reference.drag_coefficient, rel=1e-6)
        for side in ("suction", "pressure"):
            a, b = getattr(reference.boundary_layers, side), getattr(r.boundary_layers, side)
            assert b.state == a.state, side       # laminar, turbulent or separated, station by station
            assert b.transition_x == pytest.approx(a.transition_x, abs=1e-6)
    for side in (reference.boundary_layers.suction, reference.boundary_layers.pressure):
        assert np.min(np.abs(side.x - side.transition_x)) > 1e-6     # not held at a station (w 0 or 1)


def test_kinds_that_fail_the_test_twice_are_flagged_not_converged(monkeypatch):
    """A test without hysteresis that moves the lower side's first turbulent station to laminar and
    back, after every converged Newton solution (a forced two-cycle): the solution comes back
    flagged, the message saying that transition moves to and fro and where."""
    original = Coupling.update_kinds
    station = []

    def flipping(self, it, xi, hysteresis=0.05, advance=2):
        if hysteresis > 0.0:
            return original(self, it, xi, hysteresis, advance)
        if not station:
            ids = np.flatnonzero(self.layout.branch == 0)
            station.append(ids[int(np.argmax(it.kind[ids] != LAMINAR))])
        j = station[0]
        if it.kind[j] == LAMINAR:
            it.kind[j], it.c3[j] = TURBULENT, 0.07
        else:
            it.kind[j], it.c3[j] = LAMINAR, it.c3[j - 1]
        return True

    monkeypatch.setattr(Coupling, "update_kinds", flipping)
    r = isolated("0012", 1e6, 0.0)
    assert not r.converged
    assert "transition moves to and fro (lower side x" in r.message, r.message
    assert "no solution has N reach N_crit inside its transition interval" in r.message
    assert not r.boundary_layers.pressure.converged
