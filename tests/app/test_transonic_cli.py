"""Transonic exits through the application: the panel method answers a sonic exit with one clean
message (exit 2) naming the Euler solver; A2 converges at exit Mach 1.1 and 1.2 by default."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import CASES

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, main
from bladegen.app.run.pipeline import evaluate
from solver.euler import EulerSettings
from solver.gas import total_to_static_pressure_ratio


def test_the_panel_method_refuses_a_transonic_exit_in_one_message(tmp_path, capsys):
    case = tmp_path / "A2"
    case.mkdir()
    text = (CASES / "A2" / "case.toml").read_text()
    assert "exit_mach = 0.8\n" in text
    (case / "case.toml").write_text(text.replace("exit_mach = 0.8\n", "exit_mach = 1.1\n"))
    assert main(["--quiet", "solve", str(case), "--solver", "panel", "--out", str(tmp_path / "out")]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1
    assert "[flow] exit_mach = 1.1: the panel method has no answer" in err and "--solver euler" in err


@pytest.mark.slow  # two Euler runs of A2 on the coarse mesh
@pytest.mark.parametrize("exit_mach", [1.1, 1.2])
def test_a2_at_a_transonic_exit_converges_by_default(exit_mach):
    """Default settings: converged, mass conserved to 1e-6, a supersonic mixed-out flow with a
    subsonic axial component, and a loss that is the shocks' entropy rise: the mass-averaged
    entropy of the outlet faces' cells as a total-pressure loss is within 10 % of the mixed-out Y
    (mixing adds the rest; measured 0.0472 against 0.0490 at 1.1 on the medium mesh)."""
    case = load_case(CASES / "A2")
    case = dataclasses.replace(case, flow=dataclasses.replace(case.flow, exit_mach=exit_mach),
                               solver=dataclasses.replace(case.solver, settings={"euler": EulerSettings(progress=False)}))
    r = evaluate(case, "euler", "coarse", "tri").solution.result
    assert r.converged, r.reason
    assert abs(r.mass_flow_error) < 1e-6
    assert exit_mach - 0.05 < r.mixed_out_mach < exit_mach
    assert r.mixed_out_mach * np.cos(np.radians(r.mixed_out_angle_deg)) < 1.0
    x = r.cell_centres[:, 0]
    near = x > x.max() - 0.05
    weight = r.rho[near] * r.u[near] * r.cell_areas[near]
    entropy = weight @ r.entropy[near] / weight.sum() / r.conditions.gas_constant
    p2 = 1.0 / total_to_static_pressure_ratio(exit_mach)
    assert (1.0 - np.exp(-entropy)) / (1.0 - p2) == pytest.approx(r.loss, rel=0.1)
    assert r.loss > 0.02
