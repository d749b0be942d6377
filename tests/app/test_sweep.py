"""bladegen sweep in this process: sampling, failed points recorded, resume after an interruption."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from helpers import CASES
from helpers.extras import needs

from bladegen.app.studies import sweep as sweep_module
from bladegen.app.case import load_case, read_case_file
from bladegen.app.cli import EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK, main
from bladegen.app.studies.variables import design_space
from bladegen.app.studies.sweep import sample, sweep_spec

A1 = CASES / "A1"


def test_factorial_and_latin_hypercube_points():
    case = load_case(A1)
    data = read_case_file(A1 / "case.toml")
    spec = sweep_spec(case, ["flow.exit_mach=0.6:0.8:3", "suction.start_angle=3:7:2"], "panel", "coarse")
    space = design_space(data, {k: (r.lower, r.upper) for k, r in spec.vary.items()}, "s", A1, shape_only=False)
    points = sample(space, spec)
    assert points.shape == (6, 2)
    assert sorted(set(points[:, 0])) == pytest.approx([0.6, 0.7, 0.8]) and sorted(set(points[:, 1])) == [3.0, 7.0]
    lhs = sweep_module.SweepSpec(spec.vary, "latin_hypercube", 8, 5, "panel", "coarse")
    a, b = sample(space, lhs), sample(space, lhs)
    assert a.shape == (8, 2) and np.array_equal(a, b)
    # one point in each eighth of every range
    for column, (lo, hi) in zip(a.T, [(0.6, 0.8), (3.0, 7.0)]):
        assert sorted(np.floor((column - lo) / (hi - lo) * 8).astype(int)) == list(range(8))


def read_table(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
@needs("optimise")
def test_sweep_records_failures_and_resumes(tmp_path, monkeypatch):
    # each bound is valid with the other node as in the case; P1s at x = 0.2 behind P2s at 0.15 is not,
    # and with P1s at x = 0.2 the leading-edge thickness would be negative
    args = ["--quiet", "sweep", str(A1), "--vary", "suction.nodes[0][0]=0.1:0.2:2", "--vary",
            "suction.nodes[1][0]=0.15:0.3:2", "--solver", "panel", "--level", "coarse", "--out", str(tmp_path),
            "--workers", "0"]
    calls = []
    real = sweep_module.record_point

    def interrupt_after_two(*a, **k):
        if len(calls) == 2:
            raise KeyboardInterrupt
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(sweep_module, "record_point", interrupt_after_two)
    assert main(args) == EXIT_INTERRUPTED
    root = tmp_path / "A1" / "sweep"
    assert not (root / "sweep.csv").exists() and len(list(root.glob("points/*/point.json"))) == 2
    monkeypatch.setattr(sweep_module, "record_point", real)
    solved = []
    real_solve = sweep_module.solve_point
    monkeypatch.setattr(sweep_module, "solve_point", lambda task: solved.append(task.index) or real_solve(task))
    assert main(args) == EXIT_OK
    assert solved == [2, 3]  # the first two points were reused
    rows = read_table(root / "sweep.csv")
    assert [r["index"] for r in rows] == ["0", "1", "2", "3"]
    # solved; the panel method at these exit Mach numbers is partly outside its range, and says so
    assert [r["status"] for r in rows] == ["outside range", "outside range", "failed", "failed"]
    assert [r["within_range"] for r in rows[:2]] == ["False", "False"]
    assert "increase strictly" in rows[2]["reason"]
    assert rows[3]["reason"].startswith("LeadingEdgeError: suction P1 lies on the wrong side")
    good = [r for r in rows if r["status"] != "failed"]
    assert all(r["solver"] == "panel" and float(r["throat"]) > 0.5 for r in good)
    assert {"peak_suction_mach", "diffusion_peak_to_te", "exit_flow_angle_deg", "loss", "lift_coefficient",
            "suction_bump"} <= set(rows[0])
    import pyarrow.parquet as pq

    table = pq.read_table(root / "sweep.parquet").to_pylist()
    assert [r["status"] for r in table] == [r["status"] for r in rows]
    for name in ("sweep_suction_nodes_0_0.png", "sweep_suction_nodes_1_0.png"):
        assert (root / name).is_file()
    point = json.loads((root / "points" / "0001" / "point.json").read_text())["row"]
    assert point["suction.nodes[0][0]"] == 0.1 and point["suction.nodes[1][0]"] == 0.3


@needs("optimise")
def test_sweep_input_errors(tmp_path, capsys):
    base = ["sweep", str(A1), "--out", str(tmp_path), "--workers", "0"]
    assert main(base) == EXIT_INPUT
    assert "nothing to sweep" in capsys.readouterr().err
    assert main(base + ["--vary", "flow.exit_mash=0.6:0.8:2"]) == EXIT_INPUT
    assert 'did you mean "flow.exit_mach"' in capsys.readouterr().err
    assert main(base + ["--vary", "flow.exit_mach=0.6:1.5:2"]) == EXIT_INPUT
    assert "bound 1.5 is outside the key's own range" in capsys.readouterr().err
