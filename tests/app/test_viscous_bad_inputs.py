"""Bad viscous inputs through `bladegen run` (issue 21): Re or Tu out of range, a flow solution
that cannot carry a boundary layer, layers separated over much of the surface and a coupling
that does not converge give a clear message or a flagged result, never a traceback and never a
loss presented as converged when it is not."""

from __future__ import annotations

import json

import pytest
from helpers import fresh_case, without_viscous

from bladegen.app.cli import EXIT_INPUT, EXIT_NOT_CONVERGED, EXIT_OK, main
from bladegen.app.viscous.inputs import SEPARATED_LIMIT


def a2(tmp_path, exit_mach: float = 0.3, **viscous) -> object:
    """A2 at ``exit_mach`` with a [viscous] table of Re 8e5, Tu 1 % and ``viscous``."""
    directory = fresh_case("A2", tmp_path / "cases" / "A2")
    path = directory / "case.toml"
    table = {"reynolds": 8e5, "turbulence_intensity": 1.0, **viscous}
    text = without_viscous(path.read_text()).replace("exit_mach = 0.8", f"exit_mach = {exit_mach}")
    path.write_text(text + "\n[viscous]\n" + "".join(f"{k} = {v!r}\n" for k, v in table.items()))
    return directory


def run(case, out, *extra) -> int:
    return main(["run", str(case), "--solver", "panel", "--level", "coarse", "--no-plots", "--out", str(out), *extra])


@pytest.mark.parametrize("key, value, allowed", [
    ("reynolds", 100.0, "[viscous] reynolds = 100.0: is outside the allowed range [1000.0, 1000000000.0]"),
    ("reynolds", 3e9, "[viscous] reynolds = 3000000000.0: is outside the allowed range"),
    ("turbulence_intensity", 25.0, "[viscous] turbulence_intensity = 25.0: is outside the allowed range [0.01, 20.0]"),
    ("turbulence_intensity", 0.0, "[viscous] turbulence_intensity = 0.0: is outside the allowed range"),
])
def test_re_or_tu_out_of_range_is_refused_naming_the_field(tmp_path, capsys, key, value, allowed):
    case = a2(tmp_path, **{key: value})
    assert run(case, tmp_path / "out") == EXIT_INPUT
    err = capsys.readouterr().err
    assert allowed in err and "Traceback" not in err
    assert main(["bucket", str(case), "--incidence=0:1:2", "--out", str(tmp_path / "out")]) == EXIT_INPUT
    assert allowed in capsys.readouterr().err


@pytest.mark.slow
def test_a_solution_without_an_edge_velocity_gives_no_loss_and_says_why(tmp_path, capsys):
    """The panel method at exit Mach 0.8 (its Karman-Tsien Mach number undefined on A2): the run
    goes on without boundary layers, says why, and `bl` refuses."""
    case, out = a2(tmp_path, exit_mach=0.8), tmp_path / "out"
    assert run(case, out) == EXIT_OK
    err = capsys.readouterr().err
    assert "A2: no boundary layers: " in err and "Mach number is not defined" in err and "Traceback" not in err
    summary = json.loads((out / "A2" / "summary.json").read_text())
    assert "profile_loss" not in summary and summary["boundary_layer_skipped"].startswith("no boundary layers: ")
    assert not (out / "A2" / "boundary_layer.csv").exists()
    assert main(["bl", str(case), "--out", str(out)]) == EXIT_INPUT
    assert "Mach number is not defined" in capsys.readouterr().err


@pytest.mark.slow
def test_layers_separated_over_much_of_the_surface_are_flagged(tmp_path, capsys):
    """A2 at Re 5e3: the suction layer separates at x = 0.30 and its reversed flow covers 20 % of
    the surface (a long bubble, then a turbulent separation at 0.90): warned of, on the console and
    in summary.json, with the separated part of each surface."""
    case, out = a2(tmp_path, reynolds=5e3), tmp_path / "out"
    status = run(case, out)
    err = capsys.readouterr().err
    summary = json.loads((out / "A2" / "summary.json").read_text())
    fraction = summary["boundary_layer"]["separated_fraction"]
    assert fraction["suction"] > 1.5 * SEPARATED_LIMIT and fraction["pressure"] < SEPARATED_LIMIT
    assert "suction boundary layer: separated over" in err and "take Y as an estimate" in err
    assert any("separated over" in w for w in summary["boundary_layer"]["warnings"])
    # converged or not, the exit status says which (3: the coupling is flagged)
    assert status == (EXIT_OK if summary["boundary_layer"]["converged"] else EXIT_NOT_CONVERGED)


@pytest.mark.slow
def test_a_coupling_that_does_not_converge_exits_3_and_its_loss_is_flagged(tmp_path, capsys):
    """A2 at Re 2e3 (the lowest Re but one decade): the Newton iteration of the coupling runs out."""
    case, out = a2(tmp_path, reynolds=2e3), tmp_path / "out"
    assert run(case, out) == EXIT_NOT_CONVERGED
    printed = capsys.readouterr()
    assert "A2: the coupled viscous-inviscid solution did not converge" in printed.err and "Traceback" not in printed.err
    assert "profile loss Y = " in printed.out and "(NOT converged: flagged)" in printed.out
    summary = json.loads((out / "A2" / "summary.json").read_text())
    assert summary["boundary_layer"]["converged"] is False
    assert summary["boundary_layer"]["interaction"]["converged"] is False
