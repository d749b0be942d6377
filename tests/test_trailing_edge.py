"""Designed trailing edges with thickness (bladegen.trailing_edge, issue 24): the throat, the G2 joins,
the flow's closure, the CAD arcs, the case file's [trailing_edge] table and the unchanged wedge."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from bladegen.analysis import analyse, throat_report
from bladegen.app.case import parse_case, read_case_file
from bladegen.blade import separation_parameter
from bladegen.bspline import LEADING_EDGE_TOLERANCE
from bladegen.closure import SEPARATION_FRACTION
from bladegen.errors import CaseError
from bladegen.polycurve import PiecewiseCurve
from bladegen.section_builder import build_section
from bladegen.spline_figures import geometric_jumps
from bladegen.trailing_edge import RAMP_LENGTH

CASES = Path(__file__).resolve().parents[1] / "cases"


def case_data(name: str = "A2") -> dict:
    return read_case_file(CASES / name / "case.toml")


def blade(data: dict, name: str = "te"):
    case = parse_case(data, "case.toml", CASES / "A2")
    return build_section(case.blade, name)


def rounded(shape: str = "circle", thickness: float = 0.02, **more) -> dict:
    data = copy.deepcopy(case_data("A2"))
    data["trailing_edge"] = {"shape": shape, "thickness": thickness, **more}
    return data


SHAPES = [("circle", {}), ("ellipse", {"ratio": 2.0}), ("circle", {"closure": False})]


@pytest.mark.parametrize(("shape", "more"), SHAPES)
def test_throat_is_the_input_to_1e12(shape, more):
    """The throat node lies at o from the foot Q on the blade above's arc, along the arc's normal at Q,
    with the suction spline perpendicular there: o is the shortest distance (the analysis agrees)."""
    section = blade(rounded(shape, **more))
    throat = section.throat
    ellipse = section.trailing_edge_ellipse
    o = 0.5 * 1.1547005383792515  # A2: o/S = 0.5, S = 1.154701 (CL = 1)
    assert throat.radius == pytest.approx(o, rel=1e-12)
    radial = throat.point - throat.centre
    assert abs(np.linalg.norm(radial) - throat.radius) < 1e-12
    # Q is on the arc of the blade above, and the throat line is its normal there
    shifted = (throat.centre - np.array([0.0, section.pitch]) - ellipse.centre)
    u, v = shifted @ ellipse.axis / ellipse.semi_major, shifted @ ellipse.normal / ellipse.semi_minor
    assert abs(u**2 + v**2 - 1.0) < 1e-12
    phi = np.arctan2(v, u)
    _, normal = ellipse.offset_frame(np.array([phi]))
    direction = radial / np.linalg.norm(radial)
    assert abs(normal[0][0] * direction[1] - normal[0][1] * direction[0]) < 1e-12
    designed = section.designed_surface("suction")
    report = throat_report(section)
    assert abs(report.value - throat.radius) < 1e-12
    assert report.perpendicularity_error_deg < 1e-9
    assert designed.nodes[section.throat.node_index].tolist() == throat.point.tolist()


def g2_join_jumps(surface) -> dict:
    """The measured jumps where a surface's spline meets its trailing-edge arc, asserted G2:
    position to 1e-14 b, tangent to 1e-10 deg, curvature to 1e-9 of its value."""
    end = [surface.spline.derivative(np.array(float(surface.spline.segments)), k) for k in range(4)]
    jumps = geometric_jumps(end, surface.trailing_edge.derivatives(np.array(0.0), 3))
    assert jumps["position"] < 1e-14
    assert jumps["tangent_angle_deg"] < 1e-10
    assert jumps["curvature"] < 1e-9 * abs(jumps["curvature_value"])
    return jumps


@pytest.mark.parametrize(("shape", "more"), SHAPES)
def test_joins_are_g2(shape, more):
    """Position, tangent and curvature continuous where each spline meets the arc (the measured jumps);
    the arc's curvature there is the ellipse's, -+ a r / (a^2 sin^2 phi + r^2 cos^2 phi)^1.5."""
    section = blade(rounded(shape, **more))
    for name in ("suction", "pressure"):
        surface = section.designed_surface(name)
        m = surface.spline.segments
        jumps = g2_join_jumps(surface)
        arc = surface.trailing_edge
        expected = arc.ellipse.curvature(arc.join_phi, name)
        assert jumps["curvature_value"] == pytest.approx(expected, rel=1e-12)
        if shape == "circle":
            assert expected == pytest.approx(-100.0 if name == "suction" else 100.0, rel=1e-12)  # 2 / t
        # the curvature seen just either side of the join, on the surface itself
        c = surface.geometry(np.array([m + 1.0 - 1e-9, m + 1.0 + 1e-9]))["curvature"]
        assert abs(c[1] - c[0]) < 1e-3 * abs(c[1])
        # the end angle is the input's: the arc is tangent to the surface's given direction
        assert surface.end_angle_deg() == pytest.approx(
            {"suction": -65.0, "pressure": -56.5033}[name], abs=1e-10)
    reported = analyse(section).surfaces["suction"].details["continuity"]["trailing_edge_join"]
    assert reported["curvature"] < 1e-9 * abs(reported["curvature_value"])


def test_circle_geometry():
    """A circle of diameter t = 0.02 with its tip at (1, tan(stagger)) = (1, -1): both surfaces end
    there, and every arc point lies r = t/2 from the centre P - r e."""
    section = blade(rounded("circle", closure=False))
    ellipse = section.trailing_edge_ellipse
    assert ellipse.semi_minor == ellipse.semi_major == pytest.approx(0.01)
    for surface in section.surfaces():
        tip = surface.point(np.array([float(surface.parts)]))[0]
        assert np.allclose(tip, [1.0, -1.0], atol=1e-15)
        arc = surface.trailing_edge.derivatives(np.linspace(0.0, 1.0, 50), 0)[0]
        assert np.allclose(np.linalg.norm(arc - ellipse.centre, axis=-1), 0.01, rtol=0, atol=1e-15)
    assert section.rounded_trailing_edge and section.closure is None


def test_flow_closure_starts_where_the_rounding_begins():
    """By default the flow sees bladegen.closure's wedge: from where |C| has climbed to 5 % of the
    arc's join curvature (the coordinate blades' rule), tangent there, over 2.5 thicknesses."""
    section = blade(rounded("circle"))
    closure = section.closure
    assert closure is not None and closure.length_ratio == 2.5 and not section.rounded_trailing_edge
    for surface, start in zip(section.surfaces(), closure.separation):
        designed = section.designed_surface(surface.name)
        level = SEPARATION_FRACTION * abs(designed.trailing_edge.join_curvature)
        at = surface.geometry(np.array([surface.checked_to]))
        assert abs(abs(at["curvature"][0]) - level) < 1e-9 * level
        assert np.allclose(at["point"][0], start, atol=1e-15)
        assert np.allclose(surface.point(np.array([float(surface.parts)]))[0], closure.tip, atol=1e-15)
        # the cut spline is the designed one up to the separation point; its last segment re-expressed
        # on [0, 1], tau = m + v there is the designed m + u_sep v
        m = designed.spline.segments
        tau = np.linspace(1.0, m, 200)
        assert np.max(np.abs(surface.point(tau) - designed.point(tau))) == 0.0
        u_sep, v = separation_parameter(designed), np.linspace(0.0, 1.0, 50)
        assert np.max(np.abs(surface.point(m + v) - designed.point(m + u_sep * v))) < 1e-15
    assert 0.019 < closure.thickness < 0.021


@pytest.mark.parametrize(("shape", "more"), SHAPES[:2])
def test_cad_curves_hold_the_arc(shape, more):
    """CAD: the designed profile with each half arc fitted within 1e-11 (C3 Hermite pieces, as the
    leading edge), never the flow's closure; the curves join end to end into a closed profile."""
    section = blade(rounded(shape, **more))
    curves = section.cad_curves()
    names = [c.name for c in curves]
    assert names == ["suction_leading_edge", "suction", "suction_trailing_edge",
                     "pressure_leading_edge", "pressure", "pressure_trailing_edge"]
    for curve in curves:
        if curve.name.endswith("trailing_edge"):
            assert curve.max_deviation < LEADING_EDGE_TOLERANCE
            surface = section.designed_surface(curve.name.split("_")[0])
            end = curve.curve.control_points[-1]
            assert np.allclose(end, surface.point(np.array([float(surface.parts)]))[0], atol=1e-14)


def test_wedge_is_unchanged():
    """No table, an empty one and shape = "wedge" give the same blade to the last bit."""
    base = blade(case_data("A2"))
    for table in ({}, {"shape": "wedge"}):
        data = copy.deepcopy(case_data("A2"))
        data["trailing_edge"] = table
        other = blade(data)
        for a, b in zip(base.surfaces(), other.surfaces()):
            assert a.spline.a.tobytes() == b.spline.a.tobytes()
            assert a.trailing_edge is None and b.trailing_edge is None
        assert other.closure is None and other.trailing_edge_ellipse is None


@pytest.mark.parametrize(("table", "words"), [
    ({"shape": "wedge", "thickness": 0.02}, ["[trailing_edge] thickness", "wedge"]),
    ({"shape": "circle", "thickness": 0.02, "ratio": 2.0}, ["[trailing_edge] ratio", "ellipse"]),
    ({"shape": "circle", "thickness": 0.5}, ["[trailing_edge] thickness", "0.5", "(0, 0.1]"]),
    ({"shape": "circle", "thickness": 0.0}, ["[trailing_edge] thickness", "(0, 0.1]"]),
    ({"shape": "circle"}, ["[trailing_edge] thickness"]),
    ({"shape": "round", "thickness": 0.02}, ["[trailing_edge] shape", "round", "circle"]),
    ({"shape": "ellipse", "thickness": 0.02, "ratio": 9.0}, ["[trailing_edge] ratio", "[1, 5]"]),
    ({"shape": "circle", "thickness": 0.02, "closure": 0.1}, ["[trailing_edge] closure", "false"]),
    ({"shape": "circle", "thickness": 0.02, "radius": 0.01}, ["trailing_edge", "radius"]),
])
def test_bad_tables_name_the_key(table, words):
    data = copy.deepcopy(case_data("A2"))
    data["trailing_edge"] = table
    with pytest.raises(CaseError) as error:
        blade(data)
    for word in words:
        assert word in str(error.value)


def test_rounded_edge_needs_one_trailing_edge_point():
    data = rounded("circle")
    data["suction"]["trailing_edge"] = [1.0, -0.99]
    with pytest.raises(CaseError, match=r"\[trailing_edge\] shape.*one point"):
        blade(data)


def test_thickness_defaults_to_a_circle():
    data = copy.deepcopy(case_data("A2"))
    data["trailing_edge"] = {"thickness": 0.01}
    section = blade(data)
    assert section.trailing_edge_ellipse.semi_major == section.trailing_edge_ellipse.semi_minor == 0.005


def test_example_case_is_the_issue_s_blade():
    """cases/A2_round_te: A2 with a 2 % circle. The checks run from P1 to the joins on the designed
    surfaces: A2's own failures, except that the suction surface, which turned slightly concave before
    A2's wedge, is convex to its join; the wedge angle is the end angles' (8.4967 deg)."""
    section = blade(case_data("A2_round_te"), "A2_round_te")
    assert section.trailing_edge_ellipse.semi_minor == 0.01
    report, wedge = analyse(section), analyse(blade(case_data("A2"), "A2"))
    failed = {name for name, check in report.checks.items() if not check.passed}
    assert failed == {name for name, check in wedge.checks.items() if not check.passed} - {"suction_convex"}
    assert report.trailing_edge_wedge_deg == pytest.approx(-56.5033 + 65.0, abs=1e-9)
    assert abs(report.throat.value - section.throat.radius) < 1e-12


def test_search_refuses_a_rounded_trailing_edge():
    from bladegen.search import search

    data = rounded("circle")
    data["search"] = {"suction": {"ranges": {"start_angle": [4.0, 5.0]}}}
    case = parse_case(data, "case.toml", CASES / "A2")
    with pytest.raises(CaseError, match=r"\[search.suction\].*wedge only"):
        search(case.blade, "suction", progress=False)


def sign_changes(values: np.ndarray) -> int:
    values = values[values != 0.0]
    return int(np.sum(np.diff(np.sign(values)) != 0))


@pytest.mark.parametrize("name", ["B1", "B2"])
@pytest.mark.parametrize("thickness", [0.01, 0.02, 0.03])
def test_b_blades_take_a_circle_through_a_curvature_ramp(name, thickness):
    """B1's and B2's pressure surfaces are concave up to the wedge (no matched end scale exists): the
    spline ends at B with the ramp's angle and curvature, then the ramp (bladegen.trailing_edge.
    CurvatureRamp) runs to the join. Measured: G2 at both joins (the same bounds as A2) and, the arc
    being a circle and the smoothstep's slope zero at J, dC/ds continuous there too; G2 at B; the throat
    still o to 1e-12; the pressure surface moves downstream throughout, its curvature changes sign once
    (the inflection a concave surface needs to meet a convex arc), its slope of curvature once more than
    the wedge's (at B: the spline grows more concave to its end, the ramp climbs); the ramp turns the
    surface by at most 1.1 deg (L |C_j| / 2 = 0.0175 rad, and the spline's end curvature)."""
    data = copy.deepcopy(case_data(name))
    data["trailing_edge"] = {"shape": "circle", "thickness": thickness, "closure": False}
    section = blade(data, name)
    for side in ("suction", "pressure"):
        surface = section.designed_surface(side)
        jumps = g2_join_jumps(surface)
        assert abs(jumps["curvature_value"]) == pytest.approx(2.0 / thickness, rel=1e-12)
    report = throat_report(section)
    assert abs(report.value - section.throat.radius) < 1e-12
    wedge = blade(case_data(name), name).designed_surface("pressure")
    pressure = section.designed_surface("pressure")
    assert len(pressure.nodes) == len(wedge.nodes) + 1  # B, where the ramp starts
    m = pressure.spline.segments
    length = RAMP_LENGTH / abs(pressure.trailing_edge.join_curvature)
    scale = abs(pressure.trailing_edge.join_curvature) / length  # of dC/ds on the ramp [1/b^2]
    assert jumps["dcurvature_ds"] < 1e-9 * scale  # the pressure join's (the loop's last side)
    head = [PiecewiseCurve(pressure.spline.a[:-1]).derivative(np.array(m - 1.0), k) for k in range(4)]
    ramp = [PiecewiseCurve(pressure.spline.a[-1:]).derivative(np.array(0.0), k) for k in range(4)]
    at_b = geometric_jumps(head, ramp)
    assert at_b["position"] < 1e-15 and at_b["tangent_angle_deg"] < 1e-10
    assert at_b["curvature"] < 1e-9 * abs(at_b["curvature_value"])
    tau = np.linspace(0.0, m, 40001)[:-1]  # dC/ds at J is 0 to round-off, whose sign is noise
    geometry, reference = pressure.spline.geometry(tau), wedge.spline.geometry(
        np.linspace(0.0, wedge.spline.segments, 40001))
    assert np.all(np.diff(geometry["point"][:, 0]) > 0.0)
    assert sign_changes(reference["curvature"]) == 0 and sign_changes(geometry["curvature"]) == 1
    assert sign_changes(geometry["dcurvature_ds"]) == sign_changes(reference["dcurvature_ds"]) + 1
    on_ramp = tau >= m - 1.0
    angle = np.degrees(np.arctan2(geometry["tangent"][on_ramp, 1], geometry["tangent"][on_ramp, 0]))
    assert 0.0 < data["pressure"]["end_angle"] - angle.min() < 1.1


@pytest.mark.parametrize("name", ["B1", "B2"])
def test_b_blades_closure_and_cad(name):
    """The default flow closure cuts the transition where |C| reaches 5 % of the arc's, and the CAD
    curve of the surface (degree 5, knots of multiplicity 5) holds the transition exactly."""
    data = copy.deepcopy(case_data(name))
    data["trailing_edge"] = {"shape": "circle", "thickness": 0.02}
    section = blade(data, name)
    assert 0.019 < section.closure.thickness < 0.022
    designed = section.designed_surface("pressure")
    curve = next(c for c in section.cad_curves() if c.name == "pressure")
    tau = np.linspace(1.0, 1.0 + designed.spline.segments, 400)
    points = curve.curve.derivatives(tau, 0)[0]
    assert np.max(np.abs(points - designed.point(tau))) < 1e-13
