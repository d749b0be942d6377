"""geometry.json read back: GeometryReport.from_json is the inverse of to_json, and a check
names the points where it fails from typed or plain figures alike."""

from __future__ import annotations

import json

import pytest
from helpers import CASES, PAPER_BLADES

from bladegen.analysis import analyse
from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section
from bladegen.geometry_report import Check, DesignFigures, FileFigures, GeometryReport


def as_text(data) -> str:
    return json.dumps(data, sort_keys=True)


@pytest.mark.parametrize("name", [*PAPER_BLADES, "A2_coordinates"])
def test_a_report_comes_back_from_its_json(name, paper_blades):
    section = paper_blades.get(name) or case_section(load_case(CASES / name))
    report = analyse(section)
    data = json.loads(json.dumps(report.to_json()))  # as geometry.json holds it
    back = GeometryReport.from_json(data)
    assert as_text(back.to_json()) == as_text(data)
    assert back.failed_checks() == report.failed_checks() and back.throat.value == report.throat.value
    assert back.max_thickness.at.x == report.max_thickness.at.x
    assert back.surfaces["suction"].min_curvature.value == report.surfaces["suction"].min_curvature.value
    for name_, check in report.checks.items():
        assert back.checks[name_].points() == check.points()  # plain figures name the same points


def test_a_check_names_its_points():
    check = Check(False, {"sign_changes": [{"x": 0.25, "y": 0.5, "s": 0.6}, {"x": 0.75, "y": -0.5, "s": 1.2}],
                          "crossings": [[0.1, 0.2]], "count": 3})
    assert check.points() == [(0.25, 0.5), (0.75, -0.5), (0.1, 0.2)]


@pytest.mark.parametrize("name, figures", [("A1", DesignFigures), ("A2_coordinates", FileFigures)])
def test_the_figures_of_each_kind_come_back_typed_in_their_order(name, figures):
    """The section contributes its own figures (bladegen.section); geometry.json keeps its key order."""
    report = analyse(case_section(load_case(CASES / name)))
    assert isinstance(report.details, figures)
    data = json.loads(json.dumps(report.to_json()))
    back = GeometryReport.from_json(data)
    assert isinstance(back.details, figures) and back.details.description == figures.description
    assert json.dumps(back.to_json()) == json.dumps(data)  # key order included
    assert back.details.summary_lines() == report.details.summary_lines()
