"""Design variables by key path: parsing, validation messages, candidates and writing them back."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
from helpers import CASES

from bladegen.app.case import parse_case, read_case_file
from bladegen.app.studies.variables import design_space, parse_key_path, write_values
from bladegen.errors import CaseError

A1 = CASES / "A1"


@pytest.fixture(scope="module")
def a1_data():
    return read_case_file(A1 / "case.toml")


def space(data, bounds, shape_only=True):
    return design_space(data, bounds, "A1/case.toml", A1, shape_only=shape_only)


def test_key_paths():
    assert parse_key_path("suction.nodes[0][1]") == ("suction", "nodes", 0, 1)
    assert parse_key_path("leading_edge.suction.construction_point[1]") == (
        "leading_edge", "suction", "construction_point", 1)
    with pytest.raises(CaseError, match="not a key path"):
        parse_key_path("suction..nodes")


@pytest.mark.parametrize("path, bounds, message", [
    ("suction.start_angel", (1, 2), 'did you mean "suction.start_angle"'),
    ("suction.nodes[5][1]", (0, 0.1), r"a list of 3; index \[5\] does not exist"),
    ("suction.nodes[0]", (0, 0.1), "must name a single number"),
    ("cascade.stagger", (-50, -40), "not a blade-shape table"),
    ("flow.exit_mach", (0.5, 0.7), "not a blade-shape table"),
    ("suction.end_angle", (-66, -64), "trailing-edge angle"),
    ("pressure.end_angle", (-57, -56), "trailing-edge angle"),
    ("suction.nodes[2][0]", (0.55, 0.57), "throat circle"),
    ("leading_edge.suction.root_thickness", (0.05, 1.2), r"bound 1.2 is outside the key's own range: .*root_thickness"),
    ("suction.nodes[1][0]", (0.05, 0.3), "bound 0.05 is outside the key's own range: .*increase strictly"),
    ("suction.start_angle", (3.0, 3.0), "lo < hi"),
])
def test_bad_variables_name_the_key(a1_data, path, bounds, message):
    with pytest.raises(CaseError, match=message) as error:
        space(a1_data, {path: bounds})
    assert path in str(error.value)


def test_sweep_space_takes_any_number_and_knows_integers(a1_data):
    s = space(a1_data, {"flow.exit_mach": (0.5, 0.8), "mesh.surface_points": (100, 300)}, shape_only=False)
    assert [v.integer for v in s.variables] == [False, True]
    assert s.values([0.61234567891, 150.4]) == {"flow.exit_mach": 0.612346, "mesh.surface_points": 150}


def test_apply_edits_a_copy_that_parses(a1_data):
    before = copy.deepcopy(a1_data)
    s = space(a1_data, {"suction.nodes[0][1]": (0.06, 0.08), "suction.start_angle": (2.0, 8.0)})
    data = s.apply([0.0654321, 6.5])
    assert a1_data == before
    case = parse_case(data, "candidate", A1)
    assert case.blade.suction.nodes[0][1] == pytest.approx(0.0654321)
    assert case.blade.suction.start_angle == 6.5


def test_written_values_keep_comments_and_layout():
    text = (A1 / "case.toml").read_text()
    out = write_values(text, {"suction.start_angle": 6.5, "suction.nodes[0][1]": 0.0654321,
                              "leading_edge.suction.construction_point[1]": 0.14})
    changed = [(a, b) for a, b in zip(text.splitlines(), out.splitlines()) if a != b]
    assert len(out.splitlines()) == len(text.splitlines())
    assert len(changed) == 3
    for old, new in changed:
        assert old.split("#")[1:] == new.split("#")[1:]  # the comment is kept
    assert "start_angle = 6.5" in out and "[0.1, 0.0654321]" in out and "[0.2, 0.14]" in out


def test_round_trip_through_the_parser(tmp_path: Path):
    text = write_values((A1 / "case.toml").read_text(), {"suction.start_curvature": -4.25})
    (tmp_path / "case.toml").write_text(text)
    data = read_case_file(tmp_path / "case.toml")
    assert parse_case(data, "x", tmp_path).blade.suction.start_curvature == -4.25
