"""End to end: `bladegen run` with [viscous] on the coarse Euler solution of A2, `bladegen bl`,
stage reuse and removal, the report and compare; clean errors (panel method, exit codes)."""

from __future__ import annotations

import csv
import json

import pytest
from helpers import fresh_case, without_viscous

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.review.compare import compare_cases, read_columns
from bladegen.app.run.reuse import load_record
from bladegen.app.viscous.inputs import SUMMARY_KEYS
from solver.boundary_layer import STATES

VISCOUS = "\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\ninteraction = false\n"
COLUMNS = ["surface", "s", "x", "ue_over_u2", "theta", "delta_star", "H", "cf", "re_theta", "ue_inviscid", "state"]


def copy_case(tmp_path, name: str, extra: str = VISCOUS, replace: tuple[str, str] = ("", "")):
    """The paper case in tmp_path/cases/name with ``extra`` appended to its case file."""
    directory = tmp_path / "cases" / name
    fresh_case(name, directory)
    path = directory / "case.toml"
    path.write_text(without_viscous(path.read_text()).replace(*replace) + extra)
    return directory


def run(*args) -> int:
    return main(["--quiet", *map(str, args)])


@pytest.fixture(scope="module")
def euler(tmp_path_factory):
    root = tmp_path_factory.mktemp("viscous")
    case, out = copy_case(root, "A2"), root / "out"
    assert run("run", case, "--level", "coarse", "--out", out) == EXIT_OK
    return case, out / "A2"


@pytest.mark.slow
def test_run_writes_the_boundary_layer(euler):
    _, out = euler
    with open(out / "boundary_layer.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == COLUMNS
    flow = read_columns(out / "surface.csv")
    for surface in ("suction", "pressure"):
        block = [r for r in rows if r["surface"] == surface]
        s = [float(r["s"]) for r in block]
        assert all(b > a for a, b in zip(s, s[1:])) and s[0] > 0.0
        assert {r["state"] for r in block} <= set(STATES) and block[0]["state"] == "laminar"
        assert float(block[-1]["x"]) == pytest.approx(flow[surface]["x"][-1], abs=1e-9)  # to the last point
    summary = json.loads((out / "summary.json").read_text())
    assert set(SUMMARY_KEYS) <= set(summary) and summary["solver"] == "euler"
    for key in ("transition_x", "separation_x", "theta_te", "delta_star_te"):
        assert set(summary[key]) == {"suction", "pressure"}
    assert 0.0 < summary["theta_te"]["pressure"] < summary["theta_te"]["suction"] < 0.02
    assert 0.005 < summary["profile_loss"] < 0.1
    assert summary["boundary_layer"]["reynolds"] == 8e5 and summary["boundary_layer"]["warnings"] == []
    assert (out / "boundary_layer.png").stat().st_size > 20_000
    assert "viscous" in load_record(out)


@pytest.mark.slow
def test_report_and_compare_show_the_boundary_layer(euler, tmp_path):
    case, out = euler
    assert run("report", case, "--out", out.parent) == EXIT_OK
    page = (out / "report.html").read_text()
    assert "<h2>Boundary layer</h2>" in page and 'alt="Boundary layer"' in page
    assert "<th>momentum thickness at the trailing edge theta_te</th>" in page
    quality = json.loads((out / "mesh_quality.json").read_text())
    assert f"<th>smallest corner angle</th><td class='value'>{quality['min_angle_deg']:.1f}</td>" in page
    verdict = page[:page.index("<h2>Pictures</h2>")]
    summary = json.loads((out / "summary.json").read_text())
    assert f"profile loss Y = {summary['profile_loss']:.4f}" in verdict
    assert f"<th>profile loss Y (boundary layers, mixed out)</th><td class='value'>{summary['profile_loss']:.4f}" \
        in verdict
    other = copy_case(tmp_path, "A1", extra="")
    assert run("run", other, "--solver", "panel", "--level", "coarse", "--no-plots", "--out", tmp_path) == EXIT_OK
    compare_cases([load_case(other), load_case(case)], [tmp_path / "A1", out], tmp_path / "cmp")
    rows = {r["case"]: r for r in json.loads((tmp_path / "cmp" / "compare.json").read_text())["cases"]}
    summary = json.loads((out / "summary.json").read_text())
    assert rows["A2"]["profile_loss"] == summary["profile_loss"]
    assert rows["A2"]["theta_te_suction"] == summary["theta_te"]["suction"]
    assert rows["A2"]["transition_x_pressure"] == summary["transition_x"]["pressure"]
    assert rows["A1"]["profile_loss"] is None and rows["A1"]["theta_te_pressure"] is None
    table = json.loads((tmp_path / "cmp" / "compare.json").read_text())["table"].splitlines()
    assert "Y prof" in table[0] and table[2].split()[-5:] == ["-"] * 5


@pytest.mark.slow
def test_bl_command_reuses_and_reruns_on_the_stored_solution(euler, capsys):
    case, out = euler
    path = case / "case.toml"
    original = path.read_text()
    surface_mtime = (out / "surface.csv").stat().st_mtime_ns
    record = load_record(out)["viscous"]
    capsys.readouterr()
    assert main(["bl", str(case), "--out", str(out.parent)]) == EXIT_OK
    assert "boundary layers up to date" in capsys.readouterr().out
    assert load_record(out)["viscous"] == record
    try:
        path.write_text(original.replace("turbulence_intensity = 1.0", "turbulence_intensity = 4.0"))
        assert main(["bl", str(case), "--out", str(out.parent)]) == EXIT_OK
        assert "boundary layers written" in capsys.readouterr().out
        summary = json.loads((out / "summary.json").read_text())
        assert summary["boundary_layer"]["turbulence_intensity"] == 4.0 and summary["solver"] == "euler"
        assert (out / "surface.csv").stat().st_mtime_ns == surface_mtime  # the solution was not touched
        # a changed flow makes the stored solution out of date: bl refuses, run would re-solve
        path.write_text(original.replace("exit_mach = 0.8", "exit_mach = 0.75"))
        assert main(["bl", str(case), "--out", str(out.parent)]) == EXIT_INPUT
        assert "the stored euler solution (coarse level) is out of date" in capsys.readouterr().err
    finally:
        path.write_text(original)
    assert main(["bl", str(case), "--out", str(out.parent)]) == EXIT_OK


@pytest.mark.slow
def test_removing_the_table_removes_the_boundary_layer(tmp_path):
    case = copy_case(tmp_path, "A2", replace=("exit_mach = 0.8", "exit_mach = 0.3"))
    out = tmp_path / "out"
    assert run("run", case, "--level", "coarse", "--no-plots", "--out", out) == EXIT_OK
    assert (out / "A2" / "boundary_layer.csv").exists() and "profile_loss" in json.loads(
        (out / "A2" / "summary.json").read_text())
    path = case / "case.toml"
    path.write_text(path.read_text().replace(VISCOUS, ""))
    assert run("run", case, "--level", "coarse", "--no-plots", "--out", out) == EXIT_OK
    summary = json.loads((out / "A2" / "summary.json").read_text())
    assert not set(SUMMARY_KEYS) & set(summary) and summary["solver"] == "euler"
    assert not (out / "A2" / "boundary_layer.csv").exists() and not (out / "A2" / "boundary_layer.png").exists()
    assert "viscous" not in load_record(out / "A2")


@pytest.mark.slow
def test_the_panel_method_is_refused_and_leaves_no_stale_layers(tmp_path, capsys):
    """Its trailing-edge speed is its Kutta point's (bladegen.app.viscous.inputs.refuse_singular_trailing_edge)."""
    case = copy_case(tmp_path, "A2", replace=("exit_mach = 0.8", "exit_mach = 0.3"))
    out = tmp_path / "out"
    assert run("run", case, "--level", "coarse", "--no-plots", "--out", out) == EXIT_OK
    capsys.readouterr()
    status = main(["run", str(case), "--solver", "panel", "--level", "coarse", "--no-plots", "--out", str(out)])
    assert status == EXIT_INPUT
    error = capsys.readouterr().err
    assert "[viscous]: the panel solution's speed at the trailing edge is the singular speed of its Kutta point" in error
    assert "Traceback" not in error and error.count("\n") == 1
    assert not (out / "A2" / "boundary_layer.csv").exists()  # the layers of the Euler solution are gone
    assert "profile_loss" not in json.loads((out / "A2" / "summary.json").read_text())


def test_bl_errors(tmp_path, capsys):
    with_table = copy_case(tmp_path, "A2")
    assert main(["bl", str(with_table), "--out", str(tmp_path / "none")]) == EXIT_INPUT
    assert "no flow solution (summary.json) yet; run `bladegen run" in capsys.readouterr().err
    without = copy_case(tmp_path, "A1", extra="")
    assert main(["bl", str(without)]) == EXIT_INPUT
    assert "no [viscous] table: add one with reynolds" in capsys.readouterr().err
