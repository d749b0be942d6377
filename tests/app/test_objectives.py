"""Objective terms on distributions with known answers, and the target file."""

from __future__ import annotations


import numpy as np
import pytest
from helpers import fresh_case, without_viscous

from bladegen.app.studies.objectives import (
    TERMS,
    TRAILING_EDGE_CUT,
    TermInputs,
    objective,
    read_target,
    suction_distribution,
)
from bladegen.errors import CaseError
from solver.interface import SurfaceFlow

X = np.linspace(0.0, 1.0, 401)


def surface(mach, v=None):
    return SurfaceFlow(x=X, y=0 * X, s=X, p_over_p01=0 * X + 0.5, mach_is=mach,
                       extra={} if v is None else {"v_over_v2": v})


def test_trailing_edge_is_cut_and_values_sorted():
    v = 0.5 + 0.5 * X
    v[-1] = 2.6  # the panel method's Kutta-point spike
    d = suction_distribution(surface(0 * X, v), "v_over_v2")
    assert d.x.max() < 1.0 - TRAILING_EDGE_CUT + 1e-12 and d.value.max() < 1.0
    assert TERMS.get("peak_mach")(d, TermInputs()) == pytest.approx(d.value.max())


def test_terms_of_a_bumped_distribution():
    mach = 0.3 + 0.6 * X - 0.5 * np.clip(X - 0.6, 0, None) + 0.05 * np.exp(-((X - 0.1) / 0.02) ** 2)
    d = suction_distribution(surface(mach), "mach_is")
    value = objective(d, {"suction_bump": 2.0, "peak_mach": 1.0, "diffusion": 0.5}, TermInputs())
    peak = mach[X < 0.99].max()
    assert value.terms["peak_mach"] == pytest.approx(peak)
    assert value.terms["diffusion"] == pytest.approx(peak - d.value[-1])
    assert 0.02 < value.terms["suction_bump"] < 0.05
    assert value.total == pytest.approx(2 * value.terms["suction_bump"] + peak + 0.5 * value.terms["diffusion"])


def test_target_rms(tmp_path):
    path = tmp_path / "target.csv"
    path.write_text("x,mach_is\n0.1,0.5\n0.5,0.8\n0.9,0.7\n")
    target = read_target(path, "mach_is", "t")
    d = suction_distribution(surface(0.5 + 0.0 * X + 0.1), "mach_is")
    expected = np.sqrt(np.mean((0.6 - np.array([0.5, 0.8, 0.7])) ** 2))
    assert TERMS.get("target")(d, TermInputs(target)) == pytest.approx(expected)


@pytest.mark.parametrize("text, message", [
    ("x,v_over_v2\n0.1,1\n0.2,1\n", "columns x and mach_is"),
    ("x,mach_is\n0.1,a\n0.2,1\n", "not a number"),
    ("x,mach_is\n0.3,0.5\n0.2,0.6\n", "x increasing"),
])
def test_bad_target_files(tmp_path, text, message):
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(CaseError, match=message):
        read_target(path, "mach_is", "[optimise] target")


def test_the_loss_term_is_the_boundary_layers_profile_loss(tmp_path):
    """`loss` = Y of bladegen.app.viscous.inputs on the evaluated design (the case's [viscous] table)."""
    import dataclasses

    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import evaluate
    from bladegen.app.viscous.inputs import boundary_layers

    case = tmp_path / "A2"
    fresh_case("A2", case)
    text = without_viscous((case / "case.toml").read_text()).replace("exit_mach = 0.8", "exit_mach = 0.3")
    (case / "case.toml").write_text(text + "\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\n")
    run = evaluate(load_case(case), "euler", "coarse")  # the panel method is refused: its Kutta point
    value = TERMS.get("loss")(suction_distribution(run.solution.surfaces["suction"], "mach_is"),
                              TermInputs(None, run))
    expected = boundary_layers(run.case, run.section, run.solution.surfaces, run.solution.summary).profile_loss
    assert value == expected and 0.01 < value < 0.1
    assert dataclasses.is_dataclass(run)


def test_the_loss_term_needs_a_viscous_table(tmp_path):
    from bladegen.app.case import load_case

    case = tmp_path / "A1"
    fresh_case("A1", case)
    text = without_viscous((case / "case.toml").read_text())
    start = text.index("[optimise.objective]")
    (case / "case.toml").write_text(text[:start] + "[optimise.objective]\nloss = 1.0\n" +
                                    text[start:].split("\n", 1)[1])
    with pytest.raises(CaseError, match=r"\[optimise.objective\] loss = 1.0: the loss term needs the boundary layers"):
        load_case(case)
