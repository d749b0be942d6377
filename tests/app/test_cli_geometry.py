"""Command line: design, check and search outputs; bad input gives one message, no traceback."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

from helpers import CASES, fresh_case

from bladegen.app.cli import EXIT_CHECK_FAILED, EXIT_INPUT, EXIT_OK, main
from bladegen.app.run.geometry_outputs import GEOMETRY_PLOTS, GEOMETRY_TABLES, SPLINE_PLOTS


def test_design_writes_every_output(tmp_path):
    root = tmp_path / "out"
    assert main(["--quiet", "design", str(CASES / "A2"), "--out", str(root)]) == EXIT_OK
    out = root / "A2"  # --out ROOT: ROOT/<case directory name>
    expected = GEOMETRY_TABLES + GEOMETRY_PLOTS + SPLINE_PLOTS + ("stages.json",)
    assert sorted(p.name for p in out.iterdir()) == sorted(expected)
    with open(out / "blade.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["surface", "s", "x", "y", "curvature", "dcurvature_ds"]
    for surface in ("suction", "pressure"):
        mine = [r for r in rows if r["surface"] == surface]
        assert len(mine) >= 400
        assert float(mine[0]["s"]) == 0.0 and float(mine[0]["x"]) == 0.0
        assert abs(float(mine[-1]["x"]) - 1.0) < 1e-12
        s = [float(r["s"]) for r in mine]
        assert all(b > a for a, b in zip(s, s[1:]))
    report = json.loads((out / "geometry.json").read_text())
    assert report["name"] == "A2" and "checks" in report
    lines = (out / "blade.dat").read_text().split("\n")
    assert lines[0] == "A2"
    first, last = lines[1].split(), lines[-2].split()
    assert first == last  # Selig: starts and ends at the (point) trailing edge


def test_design_without_plots_writes_the_tables_only(tmp_path):
    assert main(["--quiet", "design", str(CASES / "A2"), "--out", str(tmp_path), "--no-plots"]) == EXIT_OK
    assert sorted(p.name for p in (tmp_path / "A2").iterdir()) == sorted(GEOMETRY_TABLES + ("stages.json",))


def test_check_exit_status_reflects_the_checks(capsys):
    assert main(["check", str(CASES / "A1")]) == EXIT_CHECK_FAILED
    assert "FAIL  suction convex" in capsys.readouterr().out


def write_case(tmp_path, text):
    case = tmp_path / "bad"
    case.mkdir()
    (case / "case.toml").write_text(text)
    return case


def test_bad_case_one_message_no_traceback_nothing_written(tmp_path):
    good = (CASES / "A1" / "case.toml").read_text()
    case = write_case(tmp_path, good.replace("inlet_angle = 0.0", 'inlet_angle = "zero"'))
    proc = subprocess.run([sys.executable, "-m", "bladegen.app.cli", "design", str(case)],
                          capture_output=True, text=True)
    assert proc.returncode == EXIT_INPUT
    assert "Traceback" not in proc.stderr
    assert "inlet_angle" in proc.stderr and "zero" in proc.stderr
    assert proc.stderr.count("\n") == 1
    assert not (case / "output").exists()


def test_unreachable_throat_is_a_clean_error(tmp_path, capsys):
    good = (CASES / "A1" / "case.toml").read_text()
    case = write_case(tmp_path, good.replace("throat_ratio = 0.5 ", "throat_ratio = 0.99"))
    assert main(["design", str(case)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "throat" in err and not (case / "output").exists()


def test_failed_design_leaves_earlier_outputs_intact(tmp_path):
    case = tmp_path / "A1"
    fresh_case("A1", case)
    assert main(["--quiet", "design", str(case)]) == EXIT_OK
    before = {p.name: p.read_bytes() for p in (case / "output").iterdir()}
    text = (case / "case.toml").read_text()
    (case / "case.toml").write_text(text.replace("throat_ratio = 0.5 ", "throat_ratio = 0.99"))
    assert main(["--quiet", "design", str(case)]) == EXIT_INPUT
    after = {p.name: p.read_bytes() for p in (case / "output").iterdir()}
    assert before == after


def test_search_command_writes_its_summary(tmp_path):
    text = (CASES / "A1" / "case.toml").read_text()
    start = text.index("[search.suction.ranges]")
    end = text.index("[flow]")
    small = text[:start] + '[search.suction.ranges]\nstart_angle = [3.8, 4.8, 5.8]\ny2 = [0.015, 0.02]\n\n' + text[end:]
    case = write_case(tmp_path, small)
    assert main(["--quiet", "search", str(case)]) == EXIT_OK
    summary = json.loads((case / "output" / "search_suction.json").read_text())
    assert summary["sets"] == 6
    assert len(summary["best"]) == min(summary["passed_all"], 10)


def test_search_without_ranges_is_a_clean_error(tmp_path, capsys):
    assert main(["search", str(CASES / "A2"), "--surface", "pressure"]) == EXIT_INPUT
    assert "[search.pressure]" in capsys.readouterr().err
