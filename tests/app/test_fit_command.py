"""`bladegen fit` on coordinate cases: the new case, its fit/ folder, units, --solve, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import CASES, fresh_case
from helpers.blades import A2_PITCH, a2_points, write_coordinate_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.run.pipeline import case_section


def fitted_case(tmp_path, source, *extra):
    out = tmp_path / "fitted"
    assert main(["--quiet", "fit", str(source), "--out", str(out), "--nodes", "4", *extra]) == EXIT_OK
    return out


@pytest.fixture(scope="module")
def a2_fit(tmp_path_factory):
    return fitted_case(tmp_path_factory.mktemp("fit"), CASES / "A2_coordinates")


@pytest.mark.slow
def test_the_fitted_case_is_the_printed_a2(a2_fit, paper_cases):
    """A2 written by bladegen design and fitted back with its node count: the Table-1 inputs."""
    fitted, printed = load_case(a2_fit).blade, paper_cases["A2"].blade
    for name in ("suction", "pressure"):
        a, b = fitted.surface(name), printed.surface(name)
        assert a.start_angle == pytest.approx(b.start_angle, abs=1e-4)
        assert a.end_angle == pytest.approx(b.end_angle, abs=1e-4)
        assert a.start_curvature == pytest.approx(b.start_curvature, rel=1e-4)
    assert fitted.cascade.throat == pytest.approx(printed.cascade.resolved_throat, abs=1e-9)
    assert fitted.cascade.resolved_pitch == pytest.approx(printed.cascade.resolved_pitch, rel=1e-12)
    assert fitted.suction.throat_node == 3
    section = case_section(load_case(a2_fit))  # it builds, and keeps the flow tables of the original
    assert section.pitch == pytest.approx(A2_PITCH, rel=1e-12)
    assert load_case(a2_fit).flow.exit_mach == load_case(CASES / "A2_coordinates").flow.exit_mach


@pytest.mark.slow
def test_fit_folder(a2_fit):
    report = json.loads((a2_fit / "fit" / "fit.json").read_text())
    assert report["tolerance_met"] and report["surfaces"]["suction"]["nodes_used"] == 4
    assert report["surfaces"]["suction"]["max_deviation"] < 1e-9  # the file's 10 decimals
    assert (a2_fit / "fit" / "fit.png").stat().st_size > 20_000
    assert "max deviation" in (a2_fit / "case.toml").read_text().split("name =")[0]  # quality in the comments


@pytest.mark.slow
def test_any_unit_gives_the_same_fit(tmp_path, a2_fit):
    millimetres = write_coordinate_case(tmp_path / "mm", a2_points() * 10.0, A2_PITCH * 10.0)
    a, b = load_case(a2_fit).blade, load_case(fitted_case(tmp_path, millimetres)).blade
    assert np.allclose(a.suction.nodes, b.suction.nodes, atol=1e-8)
    assert a.cascade.resolved_pitch == pytest.approx(b.cascade.resolved_pitch, rel=1e-12)


@pytest.mark.slow
def test_solve_compares_the_flows(tmp_path):
    case = tmp_path / "A2_coordinates"
    fresh_case("A2_coordinates", case)
    (case / "case.toml").write_text((case / "case.toml").read_text() + '\n[mesh]\nlevel = "coarse"\n')
    out = fitted_case(tmp_path, case, "--solve")
    solve = json.loads((out / "fit" / "fit.json").read_text())["solve"]
    assert solve["original_converged"] and solve["fitted_converged"]
    for surface in ("suction", "pressure"):  # the same blade to 1e-10: the same flow to the meshes' difference
        assert solve[surface]["max_abs_mach_difference"] < 0.01
    assert (out / "fit" / "solve.png").stat().st_size > 20_000


def test_bad_inputs(tmp_path, capsys):
    assert main(["fit", str(CASES / "A2"), "--out", str(tmp_path / "x")]) == EXIT_INPUT
    assert "takes a coordinate case" in capsys.readouterr().err
    assert main(["fit", str(CASES / "A2_coordinates"), "--out", str(tmp_path / "y"), "--tolerance", "5"]) == EXIT_INPUT
    assert "tolerance" in capsys.readouterr().err
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    assert main(["fit", str(CASES / "A2_coordinates"), "--out", str(tmp_path / "busy")]) == EXIT_INPUT
    assert "not an empty directory" in capsys.readouterr().err
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()
