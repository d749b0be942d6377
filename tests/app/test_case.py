"""Case files: the four paper cases load with the values of method.md; bad input is refused clearly."""

import copy
import dataclasses
import math
import tomllib

import numpy as np
import pytest
from helpers import CASES
from hypothesis import given, settings
from hypothesis import strategies as st

from bladegen.app.case import MeshSpec, load_case, parse_case
from bladegen.errors import CaseError
from solver.interface import FlowConditions

A1_SOURCE = "cases/A1/case.toml"
DELETE = object()

# method.md, "Table 1": pitch S/b and throat o/b from CL = 1, o/S = 0.5 and the flow angles.
PITCH_THROAT = {"A1": (1.154701, 0.577350), "A2": (1.154701, 0.577350),
                "B1": (0.777862, 0.388931), "B2": (0.777862, 0.388931)}


def a1_data() -> dict:
    """The A1 case file as a plain dict, to be edited into bad cases."""
    with (CASES / "A1" / "case.toml").open("rb") as file:
        return tomllib.load(file)


def edited(changes: dict) -> dict:
    """A1 with ``changes`` applied: {("table", ..., "key"): value or DELETE}."""
    data = copy.deepcopy(a1_data())
    for path, value in changes.items():
        table = data
        for key in path[:-1]:
            table = table.setdefault(key, {})
        if value is DELETE:
            del table[path[-1]]
        else:
            table[path[-1]] = value
    return data


def parse(data: dict):
    return parse_case(data, A1_SOURCE, CASES / "A1")


# ------------------------------------------------------------------------------ paper cases


@pytest.mark.parametrize("name", sorted(PITCH_THROAT))
def test_paper_case_pitch_and_throat(name):
    case = load_case(CASES / name)
    pitch, throat = PITCH_THROAT[name]
    assert case.name == name
    assert case.kind == "spline"
    # method.md prints 6 decimals; the formula is exact, so 1e-6 is the print's rounding.
    assert case.blade.cascade.resolved_pitch == pytest.approx(pitch, abs=1e-6)
    assert case.blade.cascade.resolved_throat == pytest.approx(throat, abs=1e-6)
    assert case.blade.suction.throat_node == 3
    assert case.blade.pressure.throat_node is None


@pytest.mark.parametrize("name, inlet, stagger, suction_end, pressure_start", [
    ("A1", 0.0, -45.0, -65.0, -16.1089), ("A2", 0.0, -45.0, -65.0, -16.4891),
    ("B1", 40.0, -30.0, -65.0, 5.93), ("B2", 40.0, -30.0, -66.0, 5.93)])
def test_paper_case_angles_and_signs(name, inlet, stagger, suction_end, pressure_start):
    case = load_case(CASES / name)
    assert (case.blade.cascade.inlet_angle, case.blade.cascade.exit_angle, case.blade.cascade.stagger) == (inlet, -60.0, stagger)
    assert case.blade.suction.end_angle == suction_end
    assert case.blade.pressure.start_angle == pressure_start
    # method.md item 1: all eight C(P1) negative.
    assert case.blade.suction.start_curvature < 0 and case.blade.pressure.start_curvature < 0
    expected_te = (1.0, math.tan(math.radians(stagger)))
    assert case.blade.suction.trailing_edge == case.blade.pressure.trailing_edge == case.blade.cascade.trailing_edge == expected_te
    # Table 1 prints P4 to 4 decimals.
    assert case.blade.cascade.trailing_edge[1] == pytest.approx({-45.0: -1.0, -30.0: -0.5774}[stagger], abs=5e-5)


def test_paper_printed_angles_normalise_to_the_case_file_values():
    """A1 with every angle as Table 1 prints it (0..360) gives the same case."""
    printed = parse(edited({("cascade", "exit_angle"): 300.0, ("cascade", "stagger"): 315.0,
                            ("suction", "end_angle"): 295.0, ("pressure", "start_angle"): 343.8911,
                            ("pressure", "end_angle"): 303.4967}))
    reference = load_case(CASES / "A1")
    assert printed.blade.cascade == reference.blade.cascade
    for surface in ("suction", "pressure"):
        for field in ("start_angle", "end_angle"):
            # 343.8911 - 360 is exact to within a few ulps of 360.
            assert getattr(getattr(printed.blade, surface), field) == pytest.approx(
                getattr(getattr(reference.blade, surface), field), abs=1e-12)


def test_b2_throat_node_starting_guess_is_on_the_throat_circle():
    """method.md item 3: B2 P3s is the circle point at the printed x (to the 4 decimals written)."""
    case = load_case(CASES / "B2")
    centre = np.array(case.blade.pressure.trailing_edge) + (0.0, case.blade.cascade.resolved_pitch)
    p3 = case.blade.suction.nodes[case.blade.suction.throat_node - 1]
    assert p3[0] == 0.7036
    assert np.hypot(*(p3 - centre)) == pytest.approx(case.blade.cascade.resolved_throat, abs=1e-4)


def test_a1_search_grid():
    case = load_case(CASES / "A1")
    search = case.blade.search["suction"]
    assert set(case.blade.search) == {"suction", "pressure"}
    assert search.combinations == 15_625
    assert {name: len(values) for name, values in search.ranges.items()} == dict.fromkeys(
        ("y1", "start_angle", "start_curvature", "x2", "y2", "end_angle"), 5)
    # Each grid is centred on (and contains exactly) the Table 1 value.
    table1 = {"y1": 0.07, "start_angle": 4.8, "start_curvature": -3.5994, "x2": 0.2856, "y2": 0.02,
              "end_angle": -65.0}
    for name, centre in table1.items():
        assert search.ranges[name][2] == centre
        assert search.ranges[name].mean() == pytest.approx(centre, abs=1e-12)
    pressure = case.blade.search["pressure"]
    assert pressure.combinations == 15_625
    table1 = {"y1": -0.0277, "start_angle": -16.1089, "start_curvature": -1.29, "y2": -0.247, "y3": -0.5545,
              "end_angle": -56.5033}
    for name, centre in table1.items():
        assert pressure.ranges[name][2] == centre
        assert pressure.ranges[name].mean() == pytest.approx(centre, abs=1e-12)
    assert search.keep == 10 and search.exponents == search.weights == (1.0, 1.0, 1.0)


def test_case_is_immutable():
    case = load_case(CASES / "A1")
    with pytest.raises(ValueError):
        case.blade.suction.nodes[0, 0] = 0.5
    with pytest.raises(ValueError):
        case.blade.search["suction"].ranges["y1"][0] = 0.5
    with pytest.raises(dataclasses.FrozenInstanceError):
        case.blade.cascade.stagger = 0.0
    with pytest.raises(TypeError):
        case.blade.search["pressure"] = case.blade.search["suction"]
    assert case.blade.suction.nodes.dtype == np.float64 and case.blade.suction.nodes.shape == (3, 2)


# ------------------------------------------------------------------------------ options


@pytest.mark.parametrize("given, normalised", [
    (300.0, -60.0), (-60.0, -60.0), (330, -30.0), (0, 0.0), (359.5, -0.5), (45.5, 45.5),
    (-89.5, -89.5), (270.5, -89.5)])
def test_angle_normalisation(given, normalised):
    case = parse(edited({("cascade", "exit_angle"): given, ("cascade", "lift_coefficient"): DELETE,
                         ("cascade", "pitch"): 1.0}))
    assert case.blade.cascade.exit_angle == normalised


@settings(max_examples=60, deadline=None)
@given(st.floats(min_value=-89.99, max_value=89.99))
def test_angle_on_0_360_equals_angle_on_minus_180_180(angle):
    """An angle and its 0..360 spelling give the same normalised value (to round-off of 360)."""
    cases = [parse(edited({("suction", "start_angle"): a})) for a in (angle, angle % 360.0)]
    assert cases[0].blade.suction.start_angle == angle
    assert cases[1].blade.suction.start_angle == pytest.approx(angle, abs=1e-12)


def test_pitch_and_throat_given_directly():
    case = parse(edited({("cascade", "lift_coefficient"): DELETE, ("cascade", "pitch"): 0.9,
                         ("cascade", "throat_ratio"): DELETE, ("cascade", "throat"): 0.4}))
    assert (case.blade.cascade.resolved_pitch, case.blade.cascade.resolved_throat) == (0.9, 0.4)
    assert case.blade.cascade.lift_coefficient is None and case.blade.cascade.throat_ratio is None


def test_defaults():
    case = parse(edited({("name",): DELETE, ("description",): DELETE, ("flow",): DELETE,
                         ("mesh",): DELETE, ("solver",): DELETE, ("search",): DELETE,
                         ("suction", "throat_node"): DELETE}))
    assert case.name == "A1" and case.description == ""
    assert (case.flow, case.mesh, case.solver.name, dict(case.solver.settings)) == (FlowConditions(), MeshSpec(), "euler", {})
    assert (case.flow.exit_mach, case.mesh.level, case.mesh.surface_points, case.solver.name) == (
        0.8, "medium", 200, "euler")
    assert case.blade.suction.throat_node == 3  # the last listed node
    assert dict(case.blade.search) == {}


def test_search_range_table_and_weights():
    case = parse(edited({("search", "suction", "ranges"): {"y1": {"min": 0.06, "max": 0.08, "count": 3},
                                                           "end_angle": [295.0, 296]},
                         ("search", "suction", "exponents"): [1, 2, 0.5],
                         ("search", "pressure", "ranges", "y3"): [-0.56, -0.55]}))
    suction = case.blade.search["suction"]
    np.testing.assert_array_equal(suction.ranges["y1"], [0.06, 0.07, 0.08])
    np.testing.assert_array_equal(suction.ranges["end_angle"], [-65.0, -64.0])
    assert suction.exponents == (1.0, 2.0, 0.5) and suction.combinations == 6
    assert case.blade.search["pressure"].combinations == 5**5 * 2  # y3 replaced in A1's 5^6 pressure grid


def test_throat_node_zero_allows_searching_its_coordinates():
    case = parse(edited({("suction", "throat_node"): 0, ("search", "suction", "ranges", "x3"): [0.55, 0.57]}))
    assert case.blade.suction.throat_node == 0
    assert case.blade.search["suction"].combinations == 15_625 * 2


# ------------------------------------------------------------------------------ bad cases

BAD = {
    "string angle": ({("cascade", "inlet_angle"): "ten"},
                     ['cases/A1/case.toml: [cascade] inlet_angle = "ten": expected a number '
                      '(degrees, on -180..180 or 0..360)']),
    "missing key": ({("cascade", "exit_angle"): DELETE}, ["[cascade] exit_angle is missing"]),
    "typo": ({("cascade", "stagger"): DELETE, ("cascade", "stager"): -45.0},
             ['[cascade] stager = -45.0', 'did you mean "stagger"']),
    "bool number": ({("cascade", "lift_coefficient"): True}, ["[cascade] lift_coefficient = true",
                                                             "expected a number"]),
    "nan": ({("cascade", "throat_ratio"): math.nan}, ["[cascade] throat_ratio = nan", "not finite"]),
    "CL range": ({("cascade", "lift_coefficient"): 3.5}, ["[cascade] lift_coefficient = 3.5", "(0, 3]"]),
    "CL and pitch": ({("cascade", "pitch"): 1.2},
                     ["[cascade] lift_coefficient = 1.0 and pitch = 1.2", "exactly one"]),
    "neither CL nor pitch": ({("cascade", "lift_coefficient"): DELETE},
                             ["[cascade] lift_coefficient / pitch is missing"]),
    "turning sign": ({("cascade", "inlet_angle"): -70.0},
                     ["[cascade] lift_coefficient = 1.0", "tan(alpha1) - tan(alpha2) = -1.01", "<= 0"]),
    "throat ratio range": ({("cascade", "throat_ratio"): 1.0}, ["[cascade] throat_ratio = 1.0", "(0, 1)"]),
    "throat above pitch": ({("cascade", "throat_ratio"): DELETE, ("cascade", "throat"): 2.0},
                           ["[cascade] throat = 2.0", "(0, 1.1547)", "below the pitch"]),
    "throat and ratio": ({("cascade", "throat"): 0.5}, ["throat_ratio = 0.5 and throat = 0.5"]),
    "non-axial angle": ({("cascade", "stagger"): 270}, ["[cascade] stagger = 270", "normalised to -90"]),
    "angle beyond 360": ({("cascade", "exit_angle"): 400.0},
                         ["[cascade] exit_angle = 400.0", "-180..180 or 0..360"]),
    "construction angle": ({("leading_edge", "construction_angle"): 95.0},
                           ["[leading_edge] construction_angle = 95.0", "(-90, 90)"]),
    "root thickness": ({("leading_edge", "suction", "root_thickness"): 1.2},
                       ["[leading_edge.suction] root_thickness = 1.2", "(0, 1)"]),
    "construction point x": ({("leading_edge", "pressure", "construction_point"): [1.2, -0.05]},
                             ["[leading_edge.pressure] construction_point = [1.2, -0.05]", "x in (0, 1)"]),
    "construction point y": ({("leading_edge", "suction", "construction_point"): [0.2, -3.07e38]},
                             ["[leading_edge.suction] construction_point = [0.2, -3.07e+38]", "y in [-10, 10]"]),
    "missing table": ({("leading_edge",): DELETE}, ["[leading_edge] is missing"]),
    "unknown table": ({("cascad",): {"inlet_angle": 0.0}}, ["[cascad]", 'did you mean "cascade"']),
    "nodes order": ({("suction", "nodes"): [[0.1, 0.07], [0.2856, 0.02], [0.05, 0.1]]},
                    ["cases/A1/case.toml: [suction] nodes[2] = [0.05, 0.1]: node x must increase "
                     "strictly from P1 to the trailing edge (previous x = 0.2856)"]),
    "first node at LE": ({("suction", "nodes"): [[0.0, 0.0], [0.2856, 0.02]]},
                         ["[suction] nodes[0] = [0.0, 0.0]", "leading edge x = 0"]),
    "nodes empty": ({("suction", "nodes"): []}, ["[suction] nodes = []", "non-empty list"]),
    "node not a pair": ({("suction", "nodes"): [[0.1, 0.07], [0.3]]},
                        ["[suction] nodes[1] = [0.3]", "point [x, y]"]),
    "node string": ({("pressure", "nodes"): [["0.1", -0.0277]]},
                    ['[pressure] nodes[0] = ["0.1", -0.0277]', "point [x, y]"]),
    "node beyond TE": ({("pressure", "nodes"): [[0.1, -0.0277], [0.45, -0.247], [1.1, -0.5]]},
                       ["[pressure] nodes[2] = [1.1, -0.5]", "trailing-edge x = 1"]),
    "trailing edge x": ({("suction", "trailing_edge"): [0.0, -1.0]},
                        ["[suction] trailing_edge = [0.0, -1.0]", "x > 0"]),
    "infinite curvature": ({("suction", "start_curvature"): -math.inf},
                           ["[suction] start_curvature = -inf", "not finite"]),
    "throat node range": ({("suction", "throat_node"): 4}, ["[suction] throat_node = 4", "0..3"]),
    "throat node on pressure": ({("pressure", "throat_node"): 3},
                                ["[pressure] throat_node = 3", "only in [suction]"]),
    "search count": ({("search", "suction", "ranges", "y1"): {"min": 0.06, "max": 0.08, "count": 0}},
                     ["[search.suction.ranges.y1] count = 0", "integer in 1..1000000"]),
    "search count float": ({("search", "suction", "ranges", "y1"): {"min": 0.06, "max": 0.08, "count": 5.0}},
                           ["[search.suction.ranges.y1] count = 5.0", "integer in 1..1000000"]),
    "search min > max": ({("search", "suction", "ranges", "y1"): {"min": 0.07, "max": 0.06, "count": 3}},
                         ["[search.suction.ranges.y1] max = 0.06", "min = 0.07"]),
    "search range empty": ({("search", "suction", "ranges", "y1"): []},
                           ["[search.suction.ranges] y1 = []", "non-empty list"]),
    "search range no max": ({("search", "suction", "ranges", "y1"): {"min": 0.06, "count": 3}},
                            ["[search.suction.ranges.y1] max is missing"]),
    "search name typo": ({("search", "suction", "ranges", "start_angel"): [4.0]},
                         ["[search.suction.ranges] start_angel = [4.0]", 'did you mean "start_angle"']),
    "search node index": ({("search", "suction", "ranges", "x4"): [0.8]},
                          ["[search.suction.ranges] x4 = [0.8]", "nodes 1..3"]),
    "search throat node": ({("search", "suction", "ranges", "y3"): [-0.22]},
                           ["[search.suction.ranges] y3 = [-0.22]", "throat circle"]),
    "search x order": ({("search", "suction", "ranges", "x2"): [0.05, 0.3]},
                       ["[search.suction.ranges] x2 = [0.05, 0.3]", "x1 reaches 0.1"]),
    "search angle": ({("search", "suction", "ranges", "end_angle"): [-65.0, 250.0]},
                     ["[search.suction.ranges] end_angle[1] = 250.0", "normalised to -110"]),
    "exponents length": ({("search", "suction", "exponents"): [1.0, 1.0]},
                         ["[search.suction] exponents = [1.0, 1.0]", "3 numbers"]),
    "weights sign": ({("search", "suction", "weights"): [1.0, -1.0, 1.0]},
                     ["[search.suction] weights[1] = -1.0", "> 0"]),
    "keep": ({("search", "suction", "keep"): 0}, ["[search.suction] keep = 0", ">= 1"]),
    "search surface": ({("search", "suctoin"): {"keep": 3}}, ["[search.suctoin]", 'did you mean "suction"']),
    "exit mach": ({("flow", "exit_mach"): 1.5}, ["[flow] exit_mach = 1.5", "0 < exit_mach <= 1.3"]),
    "gamma": ({("flow", "gamma"): 2.5}, ["[flow] gamma = 2.5", "1 < gamma <= 1.66667"]),
    "gamma above the monatomic gas": ({("flow", "gamma"): 1.8}, ["[flow] gamma = 1.8", "1 < gamma <= 1.66667"]),
    "pressure": ({("flow", "total_pressure"): -1.0}, ["[flow] total_pressure = -1.0", "> 0"]),
    "mesh level": ({("mesh", "level"): "finests"}, ['[mesh] level = "finests"', 'did you mean "finest"',
                                                     'expected one of "coarse", "medium", "fine", "finer", "finest"']),
    "mesh level not a name": ({("mesh", "level"): 3}, ["[mesh] level = 3", '"coarse", "medium", "fine", "finer", "finest"']),
    "mesh elements": ({("mesh", "elements"): "hex"}, ['[mesh] elements = "hex"', '"tri", "quad"']),
    "surface points": ({("mesh", "surface_points"): 10}, ["[mesh] surface_points = 10", "70..4000"]),
    "solver": ({("solver", "name"): "rans"}, ['[solver] name = "rans"', '"euler", "panel"']),
    "table as value": ({("flow",): 0.8}, ["flow = 0.8", "expected a table"]),
    "euler flux": ({("solver", "euler", "flux"): "ausm"}, ['[solver.euler] flux = "ausm"', '"hllc", "roe"']),
    "euler limiter typo": ({("solver", "euler", "limiter"): "venkatakrishan"}, ['[solver.euler] limiter = "venkatakrishan"',
                                                                        'did you mean "venkatakrishnan"']),
    "euler unknown key": ({("solver", "euler", "cfl"): 5.0}, ["[solver.euler] cfl = 5.0", "unknown key"]),
    "euler iterations": ({("solver", "euler", "max_iterations"): 0}, ["[solver.euler] max_iterations = 0", ">= 1"]),
    "euler cfl order": ({("solver", "euler", "cfl_start"): 10.0, ("solver", "euler", "cfl_max"): 5.0},
                        ["[solver.euler] cfl_max = 5.0", "cfl_max >= cfl_start"]),
    "euler progress": ({("solver", "euler", "progress"): False}, ["[solver.euler] progress = false", "unknown key"]),
    "panel settings": ({("solver", "panel", "panels"): 300}, ["[solver.panel] panels = 300", "unknown key"]),
    "unknown solver table": ({("solver", "rans"): {}}, ["[solver.rans]", "unknown table"]),
}


def test_solver_settings_from_the_case():
    """[solver.euler] sets the Euler solver's numerical settings; the rest keep their defaults."""
    case = parse(edited({("solver", "euler", "flux"): "hllc", ("solver", "euler", "max_iterations"): 50,
                         ("solver", "euler", "second_order"): False}))
    settings = case.solver.settings_for("euler")
    assert (settings.flux, settings.max_iterations, settings.second_order) == ("hllc", 50, False)
    assert settings.cfl_start == type(settings)().cfl_start
    assert case.solver.settings_for("panel") == type(case.solver.settings_for("panel"))()


@pytest.mark.parametrize("changes, fragments", BAD.values(), ids=BAD.keys())
def test_bad_case(changes, fragments):
    with pytest.raises(CaseError) as error:
        parse(edited(changes))
    for fragment in fragments:
        assert fragment in str(error.value)


def test_missing_case_file(tmp_path):
    with pytest.raises(CaseError, match=r"nowhere/case\.toml: case file not found"):
        load_case(tmp_path / "nowhere")


def test_toml_syntax_error(tmp_path):
    (tmp_path / "case.toml").write_text('name = "x"\n[cascade]\ninlet_angle = = 3\n')
    with pytest.raises(CaseError) as error:
        load_case(tmp_path)
    assert f"{tmp_path / 'case.toml'}: TOML syntax error" in str(error.value)
    assert "line 3" in str(error.value)


# ------------------------------------------------------------------------------ coordinate cases

COORDINATE_CASE = """
[blade]
coordinates = "blade.dat"
[cascade]
pitch = 0.71
inlet_angle = 30.0
exit_angle = 300.0
[flow]
exit_mach = 0.78
"""


def test_coordinate_case(tmp_path):
    (tmp_path / "blade.dat").write_text("not parsed here\n")
    (tmp_path / "case.toml").write_text(COORDINATE_CASE)
    case = load_case(tmp_path)
    assert case.kind == "coordinates"
    assert case.blade.coordinates == (tmp_path / "blade.dat").resolve() and case.blade.coordinates.is_absolute()
    assert (case.blade.cascade.pitch, case.blade.cascade.inlet_angle, case.blade.cascade.exit_angle) == (0.71, 30.0, -60.0)
    assert case.flow.exit_mach == 0.78 and case.name == tmp_path.name
    assert case.blade.kind == "coordinates" and case.blade.smoothing == 0.0 and case.blade.trailing_edge_closure == "auto"


def test_coordinate_case_exit_angle_optional(tmp_path):
    (tmp_path / "blade.dat").write_text("")
    (tmp_path / "case.toml").write_text(COORDINATE_CASE.replace("exit_angle = 300.0\n", ""))
    assert load_case(tmp_path).blade.cascade.exit_angle is None


@pytest.mark.parametrize("replace, fragments", [
    (("pitch = 0.71", "lift_coefficient = 1.0"), ["[cascade] lift_coefficient = 1.0", "not allowed in a coordinate case"]),
    (("pitch = 0.71", "pitch = 0.71\nstagger = -30.0"), ["[cascade] stagger = -30.0", "not allowed in a coordinate case"]),
    (("[flow]", "[suction]\nstart_angle = 3.0\n[flow]"), ["[suction]", "not allowed in a coordinate case"]),
    (("pitch = 0.71\n", ""), ["[cascade] pitch is missing"]),
    (('"blade.dat"', '"other.dat"'), ['[blade] coordinates = "other.dat"', "file not found", "other.dat"]),
])
def test_bad_coordinate_case(tmp_path, replace, fragments):
    (tmp_path / "blade.dat").write_text("")
    (tmp_path / "case.toml").write_text(COORDINATE_CASE.replace(*replace))
    with pytest.raises(CaseError) as error:
        load_case(tmp_path)
    for fragment in fragments:
        assert fragment in str(error.value)


# ------------------------------------------------------------------------------ [viscous]

VISCOUS = {"reynolds": 8e5, "turbulence_intensity": 1.0}


def with_viscous(**changes) -> dict:
    """A1 with a [viscous] table: VISCOUS with ``changes`` (DELETE removes a key)."""
    data = a1_data()
    table = {**VISCOUS, **changes}
    data["viscous"] = {k: v for k, v in table.items() if v is not DELETE}
    return data


def test_viscous_table_is_optional_and_read_with_its_defaults():
    from solver.boundary_layer import BoundaryLayerSettings, ViscousConditions

    data = a1_data()
    data.pop("viscous")
    assert parse(data).viscous is None
    viscous = parse(with_viscous()).viscous
    assert (viscous.reynolds, viscous.turbulence_intensity) == (8e5, 1.0)
    assert viscous.settings == BoundaryLayerSettings()
    assert viscous.base_pressure_coefficient == ViscousConditions.base_pressure_coefficient


def test_viscous_methods_from_the_case():
    viscous = parse(with_viscous(laminar="thwaites", transition="en", n_crit=7.5,
                                 base_pressure_coefficient=-0.2)).viscous
    assert (viscous.settings.laminar, viscous.settings.transition, viscous.settings.n_crit) == ("thwaites", "en", 7.5)
    assert viscous.settings.turbulent == "lag_entrainment" and viscous.base_pressure_coefficient == -0.2


BAD_VISCOUS = {
    "reynolds low": ({"reynolds": 100.0},
                     "[viscous] reynolds = 100.0: is outside the allowed range [1000.0, 1000000000.0]"),
    "reynolds string": ({"reynolds": "8e5"}, '[viscous] reynolds = "8e5": expected a number'),
    "reynolds missing": ({"reynolds": DELETE}, "[viscous] reynolds is missing: expected a number"),
    "tu high": ({"turbulence_intensity": 25.0},
                "[viscous] turbulence_intensity = 25.0: is outside the allowed range [0.01, 20.0]"),
    "tu nan": ({"turbulence_intensity": math.nan}, "[viscous] turbulence_intensity = nan: not finite"),
    "tu missing": ({"turbulence_intensity": DELETE}, "[viscous] turbulence_intensity is missing: expected a number"),
    "laminar typo": ({"laminar": "thwaits"},
                     '[viscous] laminar = "thwaits": expected one of "thwaites", "two_equation"; '
                     'did you mean "thwaites"?'),
    "transition typo": ({"transition": "mayel"},
                        '[viscous] transition = "mayel": expected one of "abu_ghannam_shaw", "en", "mayle"; '
                        'did you mean "mayle"?'),
    "turbulent unknown": ({"turbulent": "k_omega"},
                          '[viscous] turbulent = "k_omega": expected one of "lag_entrainment"'),
    "n_crit without en": ({"n_crit": 9.0}, '[viscous] n_crit = 9.0: only the e^N criterion reads it: set '
                                           'transition = "en" or remove n_crit (transition = "abu_ghannam_shaw")'),
    "n_crit range": ({"transition": "en", "n_crit": 30.0},
                     "[viscous] n_crit = 30.0: is outside the allowed range (0.0, 20.0]"),
    "base pressure": ({"base_pressure_coefficient": -3.0},
                      "[viscous] base_pressure_coefficient = -3.0: is outside the allowed range [-2.0, 1.0]"),
    "unknown key": ({"reynold": 8e5}, '[viscous] reynold = 800000.0: unknown key; did you mean "reynolds"?'),
}


@pytest.mark.parametrize("changes, message", BAD_VISCOUS.values(), ids=BAD_VISCOUS.keys())
def test_bad_viscous_table(changes, message):
    with pytest.raises(CaseError) as error:
        parse(with_viscous(**changes))
    assert str(error.value).startswith(f"{A1_SOURCE}: {message}")


def test_flow_outside_the_boundary_layer_range():
    data = with_viscous()
    data["flow"]["total_temperature"] = 0.5
    with pytest.raises(CaseError, match=r"\[flow\] total_temperature=0.5 is outside the allowed range \[1.0, 5000.0\], "
                                        r"which the boundary layer \(\[viscous\]\) needs"):
        parse(data)


def test_viscous_not_a_table():
    data = a1_data()
    data["viscous"] = 8e5
    with pytest.raises(CaseError, match=r"viscous = 800000.0: expected a table"):
        parse(data)
