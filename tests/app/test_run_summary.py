"""summary.json read and written typed: RunSummary and the key figures of a comparison keep the
file's content and key order, and a reused solve reads the same summary back."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bladegen.app.case import load_case
from bladegen.app.review.compare import KeyFigures, key_figures
from bladegen.app.run.pipeline import run_case
from bladegen.app.run.pictures import NO_PLOTS
from bladegen.app.run.summary import ClosureNote, RunSummary
from bladegen.app.viscous.inputs import SUMMARY_KEYS
from bladegen.app.viscous.summary import ViscousSummary
from bladegen.errors import CaseError
from solver.interface import FlowSummary

ROOT = Path(__file__).resolve().parents[2]


def flow_summary() -> FlowSummary:
    return FlowSummary("panel", False, "stopped", 3, None, 0.5, 200, -60.1, 0.61, 1e-4, 0.0, False,
                       ("a flow warning",), {"circulation": 1.2})


def test_the_json_holds_the_flow_then_the_run_then_the_boundary_layer():
    sides = lambda value: {"suction": value, "pressure": value}
    layers = ViscousSummary(sides(0.3), sides("natural"), sides("en"), sides(None), sides(0.005), sides(0.008), 0.02,
                            {"warnings": ["a layer warning"], "converged": True})
    run = RunSummary(flow_summary(), "X", "coarse", ClosureNote("rounded", 2.5, 0.01, True), "close it", layers)
    data = run.to_json()
    assert list(data) == [*flow_summary().to_json(), "case", "level", "trailing_edge_closure", "hint",
                          *SUMMARY_KEYS]
    assert data["trailing_edge_closure"] == {"kind": "rounded", "length_ratio": 2.5, "thickness": 0.01,
                                             "automatic": True}
    back = RunSummary.from_json(json.loads(json.dumps(data)))
    assert back == run and json.dumps(back.to_json()) == json.dumps(data)
    assert back.warnings == ["a flow warning", "a layer warning"]


def test_without_closure_hint_or_layers_the_keys_are_absent():
    data = RunSummary(flow_summary(), "X", "coarse").to_json()
    assert {"trailing_edge_closure", "hint", "profile_loss"}.isdisjoint(data)
    assert RunSummary.from_json(data).viscous is None


def test_a_run_without_boundary_layers_says_why_typed():
    run = RunSummary(flow_summary(), "X", "coarse", viscous_skipped="no boundary layers: the panel solution ...")
    data = run.to_json()
    assert data["boundary_layer_skipped"] == "no boundary layers: the panel solution ..." and "profile_loss" not in data
    back = RunSummary.from_json(json.loads(json.dumps(data)))
    assert back == run and back.viscous is None and back.warnings[-1].startswith("no boundary layers")


@pytest.fixture(scope="module")
def panel_run(tmp_path_factory):
    case_dir = tmp_path_factory.mktemp("run") / "A2_coordinates"
    shutil.copytree(ROOT / "cases" / "A2_coordinates", case_dir, ignore=shutil.ignore_patterns("output"))
    case = load_case(case_dir)
    out = case_dir / "output"
    return case, out, run_case(case, out, "panel", "coarse", plots=NO_PLOTS)


def test_a_run_returns_what_summary_json_holds_and_a_reuse_reads_it_back(panel_run):
    case, out, (summary, done) = panel_run
    text = (out / "summary.json").read_text()
    assert json.loads(text) == summary.to_json() and summary.case == case.name and summary.level == "coarse"
    closed = json.loads((out / "geometry.json").read_text())["details"]["trailing_edge_closure"]
    assert (summary.trailing_edge_closure is None) == (closed is None)  # A2's file ends in a wedge: no closure
    again, stages = run_case(case, out, "panel", "coarse", plots=NO_PLOTS)
    assert all(stage.reused for stage in stages) and again == summary
    assert (out / "summary.json").read_text() == text


def test_the_key_figures_are_read_typed_from_the_outputs(panel_run):
    case, out, (summary, _) = panel_run
    figures = key_figures(case.name, out)
    assert isinstance(figures, KeyFigures)
    assert (figures.solver, figures.converged, figures.loss) == ("panel", summary.flow.converged, summary.flow.loss)
    assert figures.profile_loss is None and figures.theta_te_suction is None
    geometry = json.loads((out / "geometry.json").read_text())
    assert figures.throat == geometry["throat"]["value"]
    assert list(figures.to_json())[:4] == ["case", "solver", "converged", "within_range"]


def test_a_summary_missing_a_field_is_named(panel_run, tmp_path):
    case, out, _ = panel_run
    broken = tmp_path / "broken"
    shutil.copytree(out, broken)
    data = json.loads((broken / "summary.json").read_text())
    del data["loss"]
    (broken / "summary.json").write_text(json.dumps(data))
    with pytest.raises(CaseError, match="summary.json: damaged or incomplete.*loss"):
        key_figures(case.name, broken)
