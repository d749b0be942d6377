"""The boundary layers of a flow solution (bladegen.app.viscous.inputs), in memory on the Euler solver's
coarse mesh at exit Mach 0.3 (about 10 s per solution on a loaded 2-core machine). The panel
method is refused: its trailing-edge speed is its Kutta point's (issue 23)."""

from __future__ import annotations

import dataclasses
import tomllib

import numpy as np
import pytest
from helpers import CASES
from helpers.two_circle_blade import rotate, two_circle_blade

from bladegen.app.case import load_case, parse_case
from bladegen.app.run.pipeline import evaluate
from bladegen.app.viscous.inputs import (
    SUMMARY_KEYS,
    TRAILING_EDGE_REGION,
    ViscousResult,
    boundary_layers,
)
from bladegen.errors import CaseError
from solver.boundary_layer import STATES

VISCOUS = {"reynolds": 8e5, "turbulence_intensity": 1.0, "interaction": False}
"""The one-way march: the coupled solution needs the panel method (solver/interaction)."""


def case_with(name: str, exit_mach: float = 0.3, viscous: dict | None = VISCOUS):
    """A paper case with [flow] exit_mach and a [viscous] table (None: none)."""
    with (CASES / name / "case.toml").open("rb") as file:
        data = tomllib.load(file)
    data["flow"]["exit_mach"] = exit_mach
    data.pop("viscous", None)
    if viscous is not None:
        data["viscous"] = dict(viscous)
    return parse_case(data, f"cases/{name}/case.toml", CASES / name)


def layers(case, spec=None) -> ViscousResult:
    run = evaluate(case, "euler", "coarse")
    return boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary, spec)


@pytest.fixture(scope="module")
def a2():
    case = case_with("A2")
    run = evaluate(case, "euler", "coarse")
    assert run.solution.summary.converged and run.solution.summary.within_range
    return case, run


def test_summary_keys_and_surfaces(a2):
    case, run = a2
    result = boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary)
    summary = result.summary()
    assert tuple(summary) == SUMMARY_KEYS
    assert summary["profile_loss"] == result.solution.profile_loss.total_pressure_loss > 0.0
    for key in ("transition_x", "transition_kind", "transition_criterion", "separation_x", "theta_te",
                "delta_star_te"):
        assert set(summary[key]) == {"suction", "pressure"}, key
    assert summary["boundary_layer"]["warnings"] == [] and summary["boundary_layer"]["converged"]
    for name in ("suction", "pressure"):
        layer = result.surface(name)
        assert set(layer.state) <= set(STATES)
        assert summary["theta_te"][name] == layer.theta[-1] > 0.0
        # lengths in axial chords from the leading edge; the march ends at the trailing edge
        flow = run.solution.surfaces[name]
        last_x = (flow.x[-1] - run.section.leading_edge[0]) / run.section.axial_chord
        assert layer.x[-1] == pytest.approx(last_x, abs=1e-9) and last_x > 0.999 and layer.x.min() > -0.01
        assert result.trailing_edge_start[name] == pytest.approx(layer.x[-1] - TRAILING_EDGE_REGION)


def test_separations_are_split_at_the_trailing_edge_region(a2):
    """Every separation of the march is reported once: upstream of the region as separation_x,
    inside it as trailing_edge_separation_x."""
    case, run = a2
    for tu in (1.0, 4.0):
        spec = dataclasses.replace(case.viscous, turbulence_intensity=tu)
        result = boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary, spec)
        for name in ("suction", "pressure"):
            layer, start = result.surface(name), result.trailing_edge_start[name]
            found = [x for x in (layer.laminar_separation_x, layer.turbulent_separation_x) if x is not None]
            upstream = result.separation_x(name)
            inside = result.trailing_edge_separation_x(name)
            assert upstream == min((x for x in found if x < start), default=None)
            assert inside == min((x for x in found if x >= start), default=None)


def test_loss_falls_with_reynolds_number_and_transition_moves_forward_with_turbulence(a2):
    case, run = a2

    def result(re, tu):  # the one-way march and its correlations (the coupled e^N: tests/solver/interaction)
        spec = dataclasses.replace(case.viscous, reynolds=re, turbulence_intensity=tu, interaction=False)
        return boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary, spec)

    losses = [result(re, 1.0).profile_loss for re in (2e5, 8e5, 3e6)]
    assert losses[0] > losses[1] > losses[2]
    tus = (1.0, 2.0, 4.0, 6.0)
    for name in ("suction", "pressure"):  # the pressure side stays laminar at Tu 1 % (None: no transition)
        onsets = [result(8e5, tu).surface(name).transition_x for tu in tus]
        onsets = [np.inf if x is None else x for x in onsets]
        assert all(b < a for a, b in zip(onsets, onsets[1:])), (name, onsets)


@pytest.mark.slow
def test_lengths_are_in_axial_chords_from_the_leading_edge(tmp_path):
    """A2 from coordinates, and the same file scaled by 2 and moved: the same boundary layers."""
    source = CASES / "A2_coordinates"
    results = []
    for name, scale, shift in (("unit", 1.0, 0.0), ("scaled", 2.0, 0.4)):
        directory = tmp_path / name
        directory.mkdir()
        lines = (source / "blade.dat").read_text().splitlines()
        points = scale * np.array([[float(v) for v in line.split()] for line in lines[1:]]) + shift
        (directory / "blade.dat").write_text(lines[0] + "\n" + "\n".join(f"{x:.12f} {y:.12f}" for x, y in points))
        text = (source / "case.toml").read_text().replace("exit_mach = 0.8", "exit_mach = 0.3")
        text = text.replace("pitch = 1.1547005383792515", f"pitch = {1.1547005383792515 * scale!r}")
        (directory / "case.toml").write_text(text + "\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\n")
        results.append(layers(load_case(directory)))
    unit, scaled = results
    assert scaled.conditions.pitch == pytest.approx(unit.conditions.pitch, rel=1e-12)
    assert scaled.profile_loss == pytest.approx(unit.profile_loss, rel=1e-6)
    for name in ("suction", "pressure"):
        a, b = unit.surface(name), scaled.surface(name)
        np.testing.assert_allclose(b.x, a.x, atol=1e-9)
        np.testing.assert_allclose(b.theta, a.theta, rtol=1e-6)
        assert b.transition_x == pytest.approx(a.transition_x, abs=1e-9)


@pytest.mark.slow
def test_a_closed_rounded_trailing_edge_ends_the_march_at_its_separation_points(tmp_path):
    """The wedge of bladegen.closure models the base: the march stops where the surfaces leave the
    rounding, and the base thickness enters the loss (t/b, -Cpb t/w)."""
    points = rotate(two_circle_blade(), -50.0)
    cases = {}
    for name, closure in (("closed", "trailing_edge_closure = 2.5\n"), ("rounded", "trailing_edge_closure = false\n")):
        directory = tmp_path / name
        directory.mkdir()
        (directory / "blade.dat").write_text("two circles\n" + "\n".join(f"{x:.10f} {y:.10f}" for x, y in points))
        (directory / "case.toml").write_text(
            f'[blade]\ncoordinates = "blade.dat"\n{closure}[cascade]\npitch = 0.6\ninlet_angle = 0.0\n'
            f"exit_angle = -50.0\n[flow]\nexit_mach = 0.3\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\n")
        cases[name] = load_case(directory)
    run = evaluate(cases["closed"], "euler", "coarse")
    section = run.section
    result = boundary_layers(cases["closed"], section, run.solution.surfaces, run.solution.summary)
    chord, origin = section.axial_chord, section.leading_edge
    assert result.conditions.trailing_edge_thickness == pytest.approx(section.closure.thickness / chord, rel=1e-12)
    loss = result.solution.profile_loss
    assert loss.base == pytest.approx(0.15 * section.closure.thickness / chord / loss.mixing_width, rel=1e-12)
    for surface, separation in zip(section.upper_and_lower(), section.closure.separation):
        flow = run.solution.surfaces[surface.name]
        spacing = np.max(np.hypot(np.diff(flow.x), np.diff(flow.y))) / chord
        layer = result.surface(surface.name)
        end = np.array([layer.x[-1], layer.y[-1]])
        assert np.linalg.norm(end - (separation - origin) / chord) <= spacing  # the last point before it
    assert not any("rounded" in w for w in result.warnings)
    rounded = layers(cases["rounded"])
    assert any("rounded and not closed" in w for w in rounded.warnings)
    assert rounded.conditions.trailing_edge_thickness == 0.0


def test_a_flagged_solution_is_said_to_be_flagged(a2):
    case, run = a2
    summary = dataclasses.replace(run.solution.summary, converged=False, reason="stalled at 1e-3")
    result = boundary_layers(case, run.section, run.solution.surfaces, summary)
    assert any("did not converge (stalled at 1e-3)" in w for w in result.warnings)
    summary = dataclasses.replace(run.solution.summary, within_range=False, warnings=("M > 0.9 at x = 0.1..0.2",))
    result = boundary_layers(case, run.section, run.solution.surfaces, summary)
    warnings = result.summary()["boundary_layer"]["warnings"]
    assert any("outside its method's range (M > 0.9 at x = 0.1..0.2)" in w for w in warnings)


@pytest.mark.parametrize("exit_mach, jump", [(0.3, "M_is 0.272 -> 0.702"), (0.5, "M_is 0.448 -> 2.162"),
                                             (0.8, "M_is 0.680 -> undefined")])
def test_the_panel_methods_singular_trailing_edge_speed_is_refused(exit_mach, jump):
    """Issue 23: on A2 at exit Mach 0.5 the march took the Kutta point's speed (ue/u2 3.19 at x = 1)
    and gave Y = 0.0021 where Euler gives 0.0309; at 0.8 the estimate is not even defined there."""
    with pytest.raises(CaseError) as error:
        case = case_with("A2", exit_mach=exit_mach)
        run = evaluate(case, "panel", "coarse")
        boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary)
    message = str(error.value)
    assert message.startswith("cases/A2/case.toml: [viscous]: the panel solution's speed at the trailing edge is the "
                              f"singular speed of its Kutta point (suction surface: {jump} at its last point)")
    assert "--solver euler" in message


def test_no_viscous_table_is_refused(a2):
    case, run = a2
    bare = dataclasses.replace(case, viscous=None)
    with pytest.raises(CaseError, match=r"no \[viscous\] table: add one with reynolds and turbulence_intensity"):
        boundary_layers(bare, run.section, run.solution.surfaces, run.solution.summary)
