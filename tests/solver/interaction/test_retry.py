"""The retry of a failed Newton solution of the layers (solver.interaction.newton.iterate_with_retry),
shared by the panel coupling (solve_coupled) and the Euler coupling (solve_euler_coupled): from the
start again with each step cap of RETRY_CAPS in turn, the full cap skipped when the failed solve
had that start already."""

from __future__ import annotations

import pytest
from helpers.naca import naca

from solver.boundary_layer import ViscousConditions
from solver.interaction import InteractionSettings, solve_coupled
from solver.interaction import newton
from solver.interaction.newton import MAX_CHANGE, RETRY_CAPS, NewtonReport, iterate_with_retry


def _failed(k: int) -> NewtonReport:
    return NewtonReport(False, k, 0.4, 1e-2, f"not converged in {k} Newton iterations (last relative change 4.00e-01)")


def _fake_iterate(outcomes: list[bool], calls: list):
    """iterate() that records (start, cap) and answers with the next of ``outcomes``."""
    def fake(coupling, start, max_iterations, tolerance, max_change=MAX_CHANGE):
        calls.append((start, max_change))
        converged = outcomes[len(calls) - 1]
        report = (NewtonReport(True, 7, 1e-8, 1e-9, "converged in 7 Newton iterations") if converged
                  else _failed(max_iterations))
        return report, "xi", coupling, start
    return fake


def test_the_caps_are_taken_in_turn_until_one_converges(monkeypatch):
    assert RETRY_CAPS == (MAX_CHANGE, MAX_CHANGE / 2)
    fresh = []

    def fresh_start(coupling):
        assert coupling == "coupling"
        fresh.append(f"fresh {len(fresh)}")
        return fresh[-1]

    # from another start (the Euler coupling's previous layers): the fresh start at the full cap, then half
    calls = []
    monkeypatch.setattr(newton, "iterate", _fake_iterate([False, False, True], calls))
    report, _, _, layers = iterate_with_retry("coupling", "previous", fresh_start, 120, 1e-6, start_is_fresh=False)
    assert calls == [("previous", MAX_CHANGE), ("fresh 0", MAX_CHANGE), ("fresh 1", MAX_CHANGE / 2)]
    assert report.converged and layers == "fresh 1"
    assert "step cap 0.25" in report.message and "not converged in 120 Newton iterations" in report.message
    # the first retry converges: no second one
    calls, fresh[:] = [], []
    monkeypatch.setattr(newton, "iterate", _fake_iterate([False, True], calls))
    report, *_ = iterate_with_retry("coupling", "previous", fresh_start, 120, 1e-6, start_is_fresh=False)
    assert calls == [("previous", MAX_CHANGE), ("fresh 0", MAX_CHANGE)] and report.converged
    # from the fresh start already (the panel coupling, the Euler coupling's first outer step): half the cap only
    calls, fresh[:] = [], []
    monkeypatch.setattr(newton, "iterate", _fake_iterate([False, False], calls))
    report, *_ = iterate_with_retry("coupling", "fresh", fresh_start, 120, 1e-6)
    assert calls == [("fresh", MAX_CHANGE), ("fresh 0", MAX_CHANGE / 2)]
    assert not report.converged and "step cap 0.25" in report.message   # flagged, saying what was tried
    # converged at once: no retry, the message untouched
    calls, fresh[:] = [], []
    monkeypatch.setattr(newton, "iterate", _fake_iterate([True], calls))
    report, *_ = iterate_with_retry("coupling", "fresh", fresh_start, 120, 1e-6)
    assert calls == [("fresh", MAX_CHANGE)] and fresh == [] and report.message == "converged in 7 Newton iterations"


def test_a_panel_coupling_that_fails_at_the_full_cap_is_retried_at_half_the_cap(monkeypatch):
    """solve_coupled through the shared retry: its first Newton solve made to fail (as a period-2 cycle
    would end it), the real solve at half the cap from the start converges, to the answer of the
    full cap within the Newton tolerance (1e-6 a step: CD to 1e-5 relative; measured 2e-15)."""
    upper, lower = naca("0012")
    conditions = ViscousConditions(reynolds=1e6, turbulence_intensity=0.07, exit_mach=0.01, pitch=20.0,
                                   exit_angle=0.0)
    settings = InteractionSettings(n_crit=9.0)
    plain = solve_coupled(upper, lower, 0.0, 20.0, conditions, settings)
    real, caps = newton.iterate, []

    def fails_at_the_full_cap(coupling, start, max_iterations, tolerance, max_change=MAX_CHANGE):
        caps.append(max_change)
        if max_change == MAX_CHANGE:
            return _failed(max_iterations), coupling.xi(start), coupling, start
        return real(coupling, start, max_iterations, tolerance, max_change)

    monkeypatch.setattr(newton, "iterate", fails_at_the_full_cap)
    retried = solve_coupled(upper, lower, 0.0, 20.0, conditions, settings)
    assert caps == [MAX_CHANGE, MAX_CHANGE / 2]
    assert plain.converged and retried.converged, retried.message
    assert "retried from the start with the step cap 0.25" in retried.message
    assert retried.drag_coefficient == pytest.approx(plain.drag_coefficient, rel=1e-5)
    assert retried.boundary_layers.suction.transition_x == pytest.approx(plain.boundary_layers.suction.transition_x,
                                                                        abs=1e-4)
