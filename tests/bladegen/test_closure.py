"""Closing a rounded trailing edge (bladegen.closure) on a blade whose exact geometry is known.

The test blade is two circles joined by their outer common tangents (helpers.two_circle_blade):
the rounding ends exactly at the tangent points of the small trailing-edge circle, and the blade
is symmetric about y = 0, so the wake direction is +x.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers import CASES
from helpers.two_circle_blade import (
    LINE_SPACING,
    TANGENT_LOW,
    TANGENT_UP,
    r,
    rotate,
    two_circle_blade,
)

from bladegen.analysis import analyse
from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section
from bladegen.closure import SEPARATION_FRACTION, close_trailing_edge
from bladegen.coordinate_blade import LoopSpline
from bladegen.errors import CaseError


@pytest.fixture(scope="module")
def closure():
    return close_trailing_edge(LoopSpline(two_circle_blade()), 2.5, "test")


def test_rounding_and_its_ends_are_found(closure):
    # the interpolating quintic rounds the curvature step 0 -> 1/r over about one input interval,
    # so C falls to 5 % of C_TE within one interval upstream of the exact tangent points
    assert closure.curvature_at_te == pytest.approx(1.0 / r, rel=1e-3)
    for found, exact in zip(closure.separation, (TANGENT_UP, TANGENT_LOW)):
        assert np.linalg.norm(found - exact) < LINE_SPACING
        assert found[0] <= exact[0]  # upstream of the tangent point, on the straight side
    exact_thickness = 2 * TANGENT_UP[1]
    assert closure.thickness == pytest.approx(exact_thickness, rel=0.01)


def test_tip_lies_on_the_wake_line_at_the_closure_length(closure):
    assert abs(closure.wake_angle_deg) < 1e-9  # symmetric blade: e = +x to round-off
    middle = closure.separation.mean(axis=0)
    assert np.allclose(closure.tip, middle + 2.5 * closure.thickness * np.array([1.0, 0.0]), atol=1e-12)
    assert np.array_equal(closure.points[0], closure.tip) and np.array_equal(closure.points[-1], closure.tip)
    # the wedge angle against the angle between the last chords of the two sides, which differ
    # from the tangents at the tip by half the turn between the last two chords of each side
    p = closure.points
    chords = [p[1] - p[0], p[2] - p[1], p[-2] - p[-1], p[-3] - p[-2]]
    angle = lambda a, b: np.degrees(np.arccos(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b))))
    slack = 0.5 * (angle(chords[0], chords[1]) + angle(chords[2], chords[3]))
    assert abs(closure.wedge_angle_deg - angle(chords[0], chords[2])) <= slack


def test_closure_sides_are_tangent_and_turn_one_way(closure):
    loop = LoopSpline(two_circle_blade())
    for side, start in ((closure.points[: np.argmin(np.linalg.norm(closure.points - closure.separation[0], axis=1)) + 1][::-1],
                         closure.separation[0]),
                        (closure.points[np.argmin(np.linalg.norm(closure.points - closure.separation[1], axis=1)):],
                         closure.separation[1])):
        assert np.array_equal(side[0], start)
        steps = np.diff(side, axis=0)
        turns = steps[:-1, 0] * steps[1:, 1] - steps[:-1, 1] * steps[1:, 0]
        assert np.all(turns > 0) or np.all(turns < 0)  # a parabola: no inflection
        # G1 at the separation point: the first chord leaves along the surface tangent to within
        # its own turning (a chord of a parabola bisects the tangents at its ends)
        t = np.linspace(0, loop.t[-1], 40001)
        nearest = t[np.argmin(np.linalg.norm(loop.derivatives(t, 0)[0] - start, axis=1))]
        tangent = loop.derivatives(np.array([nearest]), 1)[1][0]
        cosine = abs(np.dot(tangent, steps[0])) / (np.linalg.norm(tangent) * np.linalg.norm(steps[0]))
        second = np.arccos(np.clip(np.dot(steps[0], steps[1]) / np.linalg.norm(steps[0]) / np.linalg.norm(steps[1]), -1, 1))
        assert np.arccos(min(1.0, cosine)) <= second + 1e-6


def test_closure_turns_and_moves_with_the_blade(closure):
    shift = np.array([0.3, -0.2])
    moved = close_trailing_edge(LoopSpline(rotate(two_circle_blade(), -40.0) + shift), 2.5, "test")
    assert np.allclose(moved.tip, rotate(closure.tip[None], -40.0)[0] + shift, atol=1e-9)
    assert moved.wake_angle_deg == pytest.approx(closure.wake_angle_deg - 40.0, abs=1e-7)
    assert moved.thickness == pytest.approx(closure.thickness, rel=1e-9)
    assert moved.wedge_angle_deg == pytest.approx(closure.wedge_angle_deg, abs=1e-7)


def _case(tmp_path, points, closure_line, pitch=0.8, exit_angle=-5.0):
    tmp_path.mkdir(exist_ok=True)
    body = "\n".join(f"{x:.10f} {y:.10f}" for x, y in points)
    (tmp_path / "blade.dat").write_text(f"two circles\n{body}\n")
    (tmp_path / "case.toml").write_text(f'[blade]\ncoordinates = "blade.dat"\n{closure_line}'
                                        f"[cascade]\npitch = {pitch}\ninlet_angle = 0.0\nexit_angle = {exit_angle}\n")
    return load_case(tmp_path)


def test_case_with_a_closed_trailing_edge(tmp_path):
    rounded = case_section(_case(tmp_path / "as_given", two_circle_blade(), "trailing_edge_closure = false\n"))
    assert rounded.rounded_trailing_edge and rounded.closure is None
    blade = case_section(_case(tmp_path / "closed", two_circle_blade(), "trailing_edge_closure = 2.5\n"))
    assert not blade.rounded_trailing_edge and not blade.suction.loop.periodic
    for surface in blade.surfaces():
        end = surface.point(np.array([float(surface.parts)]))[0]
        assert np.allclose(end, blade.closure.tip, atol=1e-12)
    report = analyse(blade)
    assert report.details.trailing_edge_closure["length_ratio"] == 2.5
    assert report.details.trailing_edge_closure["separation_curvature_fraction"] == SEPARATION_FRACTION
    assert report.checks["surfaces_do_not_cross"].passed


def test_throat_of_a_closed_blade_is_measured_from_its_rounding(tmp_path):
    # a staggered turbine-like copy, so that the throat meets the suction surface mid-passage,
    # upstream of the closure; there the closed loop's spline, through the same points, differs
    # from the rounded one only by the decay of the changed end conditions (measured 3e-12 b)
    staggered = rotate(two_circle_blade(), -50.0)
    throats = [analyse(case_section(_case(tmp_path / name, staggered, line, 0.6, -50.0))).throat
               for name, line in (("rounded", "trailing_edge_closure = false\n"),
                                  ("closed", "trailing_edge_closure = 2.5\n"))]
    assert throats[1].centre == pytest.approx(throats[0].centre, abs=1e-12)
    assert throats[1].value == pytest.approx(throats[0].value, abs=1e-9)


@pytest.mark.parametrize("value, message", [(0.2, "in [0.5, 10]"), (11, "in [0.5, 10]"), ('"long"', "number"),
                                            ("true", "or false")])
def test_bad_closure_lengths(tmp_path, value, message):
    with pytest.raises(CaseError, match=r"\[blade\] trailing_edge_closure = .*" + re.escape(message)):
        _case(tmp_path, two_circle_blade(), f"trailing_edge_closure = {value}\n")


def test_closure_of_a_wedge_is_refused(tmp_path):
    points = case_section(load_case(CASES / "A2_coordinates")).file.points
    with pytest.raises(CaseError, match="wedge, not a rounding"):
        case_section(_case(tmp_path, points, "trailing_edge_closure = 2.5\n"))


def test_check_prints_the_closure(tmp_path, capsys):
    from bladegen.app.cli import main

    case = _case(tmp_path, rotate(two_circle_blade(), -50.0), "trailing_edge_closure = 2.5\n", 0.6, -50.0)
    main(["check", str(tmp_path)])
    thickness = case_section(case).closure.thickness  # in axial chords, the frame of every section
    assert f"rounded trailing edge closed: thickness {thickness:.4f}, wedge 2.5 thicknesses long" in capsys.readouterr().out
