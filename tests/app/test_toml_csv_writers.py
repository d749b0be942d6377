"""The TOML and CSV writers read back to what they were given, with awkward keys and strings:
``bladegen.tables.toml_repr`` (any TOML value, by hypothesis), the fitted case of ``bladegen fit``
(``FitResult.case_document`` and the original's tables it carries, comments and all), and
``bladegen.app.run.writers.write_csv`` (fields with commas, quotes and line breaks)."""

from __future__ import annotations

import csv
import math
import tomllib

import pytest
from helpers import fresh_case
from hypothesis import given
from hypothesis import strategies as st

from bladegen.app.case import CASE_FILE, load_case
from bladegen.app.fitting import fit_case
from bladegen.app.run.writers import write_csv
from bladegen.tables import toml_repr

AWKWARD = ["a b", "x.y", 'say "hi"', "back\\slash", "tab\there", "line\nbreak", "", "é ü 漢", "# not a comment",
           "[not a table]", "= sign", "'single'", "\x01 control", "trailing space "]

scalars = st.one_of(st.booleans(), st.integers(-2**63, 2**63 - 1), st.floats(allow_nan=False), st.text())
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(), inner, max_size=4)),
                      max_leaves=12)


@given(values)
def test_toml_repr_reads_back(value):
    """Whatever TOML can hold, toml_repr writes so that tomllib reads the same value back (floats
    exactly, -0.0 and inf included; keys of any text quoted as needed)."""
    read = tomllib.loads(f"v = {toml_repr(value)}\n")["v"]
    assert read == value
    assert repr(read) == repr(value)  # exact: 0.1 stays 0.1, -0.0 keeps its sign, ints stay ints


@pytest.mark.parametrize("value", AWKWARD + [{k: k for k in AWKWARD}, [AWKWARD, {"": [1.5, -0.0]}]])
def test_toml_repr_awkward(value):
    assert tomllib.loads(f"v = {toml_repr(value)}\n")["v"] == value


def test_toml_repr_nan_and_what_toml_cannot_hold():
    assert math.isnan(tomllib.loads(f"v = {toml_repr(float('nan'))}")["v"])
    assert toml_repr(None) == "None"  # no TOML form: said as Python says it (messages only)


AWKWARD_CASE = '''# an original with comments, quoted keys, a dotted key and tables out of order
name = 'A2 "odd" \\ name, é'
description = """two
lines"""
flow.exit_mach = 0.8          # dotted, at the top

[blade]
coordinates = "blade.dat"

[cascade]
"pitch" = 1.1547005383792515
inlet_angle = 0.0
exit_angle = -60.0

[solver]
name = 'euler'                # literal string

[mesh]
level = "coarse"              # the mesh level

[solver.euler]
flux = "hllc"                 # after [mesh]: out of order
'''


@pytest.fixture(scope="module")
def awkward_fit(tmp_path_factory):
    """A2_coordinates with AWKWARD_CASE as its case.toml, fitted with 4 nodes per surface."""
    directory = fresh_case("A2_coordinates", tmp_path_factory.mktemp("awkward") / "case")
    (directory / CASE_FILE).write_text(AWKWARD_CASE, encoding="utf-8")
    case = load_case(directory)
    out = directory.parent / "fitted"
    outcome = fit_case(case, out, 1e-4, 4)
    return case, outcome.result, (out / CASE_FILE).read_text(encoding="utf-8")


@pytest.mark.slow
def test_fitted_case_carries_the_tables(awkward_fit):
    case, _, text = awkward_fit
    fitted, original = tomllib.loads(text), tomllib.loads(AWKWARD_CASE)
    assert fitted["name"] == 'A2 "odd" \\ name, é_fitted'
    assert fitted["description"] == f"{case.name} (blade.dat) re-expressed as quartic splines by bladegen fit"
    for table in ("flow", "mesh", "solver"):
        assert fitted[table] == original[table]
    assert "viscous" not in fitted and "blade" not in fitted  # only the named tables are carried
    assert "# the mesh level" in text and "# literal string" in text  # their comments too
    assert load_case(case.directory.parent / "fitted").name == fitted["name"]  # a valid case as a whole


@pytest.mark.slow
def test_fitted_blade_reads_back_exactly(awkward_fit):
    """Every number of the fitted blade reads back to the same float (repr), so the case builds
    the fitted blade to round-off."""
    _, result, _ = awkward_fit
    data = tomllib.loads(result.case_toml("X", 'a "b"\nc'))
    assert (data["name"], data["description"]) == ("X", 'a "b"\nc')
    cascade = data["cascade"]
    assert (cascade["inlet_angle"], cascade["exit_angle"], cascade["pitch"], cascade["throat"], cascade["stagger"]) \
        == (result.inlet_angle, result.exit_angle, result.pitch, result.throat, result.stagger)
    assert data["leading_edge"]["construction_angle"] == result.construction_angle
    for surface in (result.suction, result.pressure):
        table = data[surface.name]
        assert table["nodes"] == surface.nodes[:-1].tolist()
        assert (table["start_angle"], table["end_angle"], table["start_curvature"]) == \
            (surface.start_angle, surface.end_angle, surface.start_curvature)
        assert data["leading_edge"][surface.name]["construction_point"] == list(surface.construction_point)
        assert data["leading_edge"][surface.name]["root_thickness"] == result.root_thickness
    assert data["suction"]["throat_node"] == result.suction.throat_node


def test_write_csv_quotes_what_needs_it(tmp_path):
    path = tmp_path / "t.csv"
    rows = [[text, "1.5"] for text in AWKWARD if "\x01" not in text]
    write_csv(path, ("name, with comma", 'quoted "q"'), rows)
    with open(path, newline="", encoding="utf-8") as f:
        read = list(csv.reader(f))
    assert read == [["name, with comma", 'quoted "q"']] + rows
    assert path.read_bytes().count(b"\r") == 0  # "\n" line ends, as before
