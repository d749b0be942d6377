"""End to end with the panel method: run, compare, report; stage reuse."""

from __future__ import annotations

import csv
import json
import re

import pytest
from helpers import CASES, fresh_case, run_coarse

from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.run.reuse import load_record


@pytest.fixture(scope="module")
def panel_run(tmp_path_factory):
    return run_coarse(tmp_path_factory.mktemp("run"), "panel", "A1", "A2")


def test_run_writes_surface_and_summary(panel_run):
    status, out = panel_run
    assert status == EXIT_OK
    for name in ("A1", "A2"):
        with open(out / name / "surface.csv") as f:
            rows = list(csv.DictReader(f))
        assert list(rows[0])[:6] == ["surface", "x", "y", "s", "p_over_p01", "mach_is"]
        assert {"v_over_v1", "v_over_v2", "cp"} <= set(rows[0])
        for surface in ("suction", "pressure"):
            s = [float(r["s"]) for r in rows if r["surface"] == surface]
            assert s[0] == 0.0 and all(b > a for a, b in zip(s, s[1:]))
        summary = json.loads((out / name / "summary.json").read_text())
        for key in ("solver", "converged", "iterations", "residual_drop", "wall_s", "cells", "exit_flow_angle_deg",
                    "exit_mach", "mass_flow_error", "loss"):
            assert key in summary, key
        assert summary["solver"] == "panel" and summary["converged"] is True
        assert -62.0 < summary["exit_flow_angle_deg"] < -58.0  # the design's -60 deg, from the circulation


def test_compare_outputs(panel_run):
    _, out = panel_run
    table = json.loads((out / "compare.json").read_text())
    assert [r["case"] for r in table["cases"]] == ["A1", "A2"]
    for r in table["cases"]:
        assert r["throat"] == pytest.approx(0.57735, abs=1e-5)
        assert 0.0 < r["peak_suction_x"] < 1.0
    header = (out / "compare.csv").read_text().split("\n")[0].split(",")
    assert "A1_suction_mach_is" in header and "A2_pressure_blade_curvature" in header
    assert (out / "compare.png").stat().st_size > 10_000


def test_report_is_self_contained(panel_run):
    _, out = panel_run
    assert main(["--quiet", "report", str(CASES / "A1"), "--out", str(out)]) == EXIT_OK
    page = (out / "A1" / "report.html").read_text()
    sources = re.findall(r'src="([^"]*)"', page) + re.findall(r'href="([^"]*)"', page)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    for title in ("Verdict", "Pictures", "Geometry", "Flow solution", "Case file"):
        assert f"<h2>{title}</h2>" in page
    for caption in ("Surface Mach number", "Cascade"):
        assert f"<figcaption>{caption}</figcaption>" in page


def test_report_of_a_coordinate_case(tmp_path):
    # a coordinate blade's report shows its file and points (and no designed throat)
    case = CASES / "A2_coordinates"
    assert main(["--quiet", "design", str(case), "--out", str(tmp_path)]) == EXIT_OK
    assert main(["--quiet", "report", str(case), "--out", str(tmp_path)]) == EXIT_OK
    page = (tmp_path / "A2_coordinates" / "report.html").read_text()
    assert "<th>coordinate file</th>" in page and "<figcaption>Cascade</figcaption>" in page
    assert "<th>throat o as designed</th><td class='text'>measured only</td>" in page


def test_second_run_reuses_design(panel_run):
    _, out = panel_run
    before = load_record(out / "A1")
    mtime = (out / "A1" / "blade.csv").stat().st_mtime_ns
    assert main(["--quiet", "run", str(CASES / "A1"), "--solver", "panel", "--level", "coarse",
                 "--out", str(out)]) == EXIT_OK
    assert (out / "A1" / "blade.csv").stat().st_mtime_ns == mtime
    assert load_record(out / "A1") == before


def test_report_without_outputs_is_a_clean_error(tmp_path, capsys):
    assert main(["report", str(CASES / "B1"), "--out", str(tmp_path / "none")]) == EXIT_INPUT
    assert "run" in capsys.readouterr().err


def test_compare_of_unsolved_case_is_a_clean_error(tmp_path, capsys):
    for name in ("B1", "B2"):
        fresh_case(name, tmp_path / name)
    assert main(["compare", str(tmp_path / "B1"), str(tmp_path / "B2"), "--out", str(tmp_path / "cmp")]) == EXIT_INPUT
    assert "cannot read" in capsys.readouterr().err
    assert not (tmp_path / "cmp" / "compare.png").exists()
