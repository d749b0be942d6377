"""bladegen optimise: candidates scored or rejected with reasons, a deterministic search, and the
new case directory (in this process, without a cluster; test_distributed runs the cluster)."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import pytest
from helpers import CASES
from helpers.extras import needs

from bladegen.analysis import analyse
from bladegen.app.studies import optimise
from bladegen.app.case import load_case, read_case_file
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.studies.candidate import case_files, payload
from bladegen.app.studies.executor import Executor
from bladegen.app.studies.optimise import (
    CandidateTask,
    SearchSettings,
    evaluate_candidate,
    prepare,
    search,
    search_settings,
)
from bladegen.app.run.pipeline import case_section

SMALL = """
[optimise]
seed = 3
population = 5
generations = 1
relax = ["suction_convex", "suction_slope_of_curvature_at_most_one_sign_change",
         "pressure_slope_of_curvature_at_most_one_sign_change"]

[optimise.variables]
"suction.start_angle" = [3.0, 8.0]   # beta_s1
"suction.nodes[0][1]" = [0.065, 0.075]

[optimise.objective]
suction_bump = 1.0
peak_mach = 0.5
"""


def small_case(tmp_path: Path, extra: str = SMALL) -> Path:
    directory = tmp_path / "A1"
    directory.mkdir()
    text = (CASES / "A1" / "case.toml").read_text()
    text = text[:text.index("[optimise]")] if "[optimise]" in text else text
    (directory / "case.toml").write_text(text + extra)
    return directory


def settings_of(case):
    return search_settings(case, case.optimise, analyse(case_section(case)))


def test_candidates_are_scored_or_rejected_with_reasons(tmp_path):
    case = load_case(small_case(tmp_path))
    spec, space, _ = prepare(case)
    settings, files = settings_of(case), case_files(case.directory)
    good = evaluate_candidate(CandidateTask(0, 0, {}, payload(case, space.apply(space.initial), files), settings))
    assert good.accepted and good.reason == "" and set(good.terms) == {"suction_bump", "peak_mach"}
    assert good.objective == pytest.approx(good.terms["suction_bump"] + 0.5 * good.terms["peak_mach"])
    data = space.apply(space.initial)
    data["suction"]["nodes"][1][0] = 0.05  # behind P1s: cannot be built
    unbuilt = evaluate_candidate(CandidateTask(1, 0, {}, payload(case, data, files), settings))
    assert not unbuilt.accepted and "increase strictly" in unbuilt.reason
    assert unbuilt.objective > optimise.REJECTION_PENALTY
    strict = SearchSettings(settings.solver, settings.level, settings.quantity, settings.weights,
                            frozenset(good.checks))  # nothing relaxed: A1 fails suction_convex
    failed = evaluate_candidate(CandidateTask(2, 0, {}, payload(case, space.apply(space.initial), files), strict))
    assert not failed.accepted and failed.reason.startswith("failed check: suction_convex")
    assert failed.terms == {} and failed.checks["suction_convex"] is False


@pytest.mark.slow
def test_search_is_deterministic_for_a_seed(tmp_path):
    case = load_case(small_case(tmp_path))
    spec, space, _ = prepare(case)
    settings, files = settings_of(case), case_files(case.directory)
    runs = [search(case, spec, space, files, settings, Executor()) for _ in range(2)]
    rows = [[(c.values, c.objective, c.accepted) for c in h.candidates] for h in runs]
    assert rows[0] == rows[1]
    assert len(rows[0]) == spec.population * (spec.generations + 1)
    first = runs[0].candidates[0].values
    assert first == {"suction.start_angle": 4.8, "suction.nodes[0][1]": 0.07}  # the case's own design starts
    assert runs[0].best().objective <= runs[0].candidates[0].objective


@needs("optimise")
def test_optimise_writes_the_new_case(tmp_path, monkeypatch):
    # the command confirms with Euler on the medium mesh; here the panel method stands in (speed)
    monkeypatch.setattr(optimise, "CONFIRM_SOLVER", "panel")
    monkeypatch.setattr(optimise, "CONFIRM_LEVEL", "coarse")
    case_dir = small_case(tmp_path)
    out = tmp_path / "A1_better"
    assert main(["--quiet", "optimise", str(case_dir), "--out", str(out), "--workers", "0"]) == EXIT_OK
    text = (out / "case.toml").read_text()
    assert text.startswith("# Written by `bladegen optimise")
    assert '"suction.start_angle" = [3.0, 8.0]   # beta_s1' in text  # the [optimise] table and comments kept
    assert 'name = "A1_better"' in text
    result = json.loads((out / "optimise" / "result.json").read_text())
    best = result["best"]["values"]
    new = load_case(out)
    assert new.blade.suction.start_angle == best["suction.start_angle"]
    assert new.blade.suction.nodes[0][1] == best["suction.nodes[0][1]"]
    original = read_case_file(case_dir / "case.toml")
    written = read_case_file(out / "case.toml")
    for table in ("cascade", "pressure", "flow", "mesh"):
        assert written[table] == original[table]
    with open(out / "optimise" / "history.csv") as f:
        history = list(csv.DictReader(f))
    assert len(history) == 10
    assert {"suction.start_angle", "objective", "suction_bump", "check_suction_convex", "reason"} <= set(history[0])
    compare = json.loads((out / "optimise" / "compare.json").read_text())["cases"]
    assert [r["case"] for r in compare] == ["A1", "A1_better"] and all(r["solver"] == "panel" for r in compare)
    for name in ("convergence.png", "compare.png", "compare.csv", "before/surface.csv", "after/blade.csv"):
        assert (out / "optimise" / name).is_file(), name
    assert result["confirmation"]["after"]["suction_bump"] >= 0.0


@needs("optimise")
@pytest.mark.parametrize("extra, message", [
    ("", "no [optimise] table"),
    (SMALL.replace('"suction.start_angle" = [3.0, 8.0]', '"cascade.stagger" = [-46.0, -44.0]'),
     "not a blade-shape table"),
    (SMALL.replace('"suction.start_angle" = [3.0, 8.0]', '"suction.start_angle" = [5.0, 8.0]'),
     "the case's own value 4.8 lies outside the bounds"),
    (SMALL.replace('relax = ["suction_convex",', 'relax = ["suction_convx",'), "no check named 'suction_convx'"),
])
def test_bad_optimise_input_exits_2(tmp_path, capsys, extra, message):
    case_dir = small_case(tmp_path, extra)
    assert main(["optimise", str(case_dir), "--out", str(tmp_path / "new"), "--workers", "0"]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "new").exists()


@needs("optimise")
def test_out_must_be_new(tmp_path, capsys):
    case_dir = small_case(tmp_path)
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "keep.txt").write_text("mine")
    assert main(["optimise", str(case_dir), "--out", str(tmp_path / "taken"), "--workers", "0"]) == EXIT_INPUT
    assert "exists and is not empty" in capsys.readouterr().err
    assert (tmp_path / "taken" / "keep.txt").read_text() == "mine"


def test_missing_extra_names_it(tmp_path, capsys, monkeypatch):
    import importlib

    real = importlib.import_module

    def without_dask(name, *args):
        if name == "distributed":
            raise ImportError(name)
        return real(name, *args)

    monkeypatch.setattr(importlib, "import_module", without_dask)
    assert main(["sweep", str(small_case(tmp_path)), "--vary", "flow.exit_mach=0.6:0.8:2"]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "'optimise' extra" in err and "pip install 'bladegen[optimise]'" in err


@needs("optimise")
def test_interrupted_optimise_leaves_nothing(tmp_path, monkeypatch):
    case_dir = small_case(tmp_path)

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(optimise, "confirm", interrupt)
    assert main(["--quiet", "optimise", str(case_dir), "--out", str(tmp_path / "new"), "--workers", "0"]) == 130
    assert not (tmp_path / "new").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["A1"]
    shutil.rmtree(case_dir)
