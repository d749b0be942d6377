"""Coordinate files as users bring them: layouts, separators, line endings, orientation, units,
blunt trailing edges. Each variant of the A2 file must read to the same points (the Selig loop)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.blades import A2_PITCH, a2_points, write_coordinate_case

from bladegen.analysis import analyse
from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section
from bladegen.coordinates import parse_coordinates, read_coordinates
from bladegen.errors import CaseError


@pytest.fixture(scope="module")
def points():
    return a2_points()


def _lines(points, separator=" "):
    return [f"{x:.10f}{separator}{y:.10f}" for x, y in points]


def _read(tmp_path, text: str, newline="\n", encoding_prefix=b""):
    path = tmp_path / "blade.dat"
    path.write_bytes(encoding_prefix + text.replace("\n", newline).encode())
    return parse_coordinates(path)


@pytest.mark.parametrize("separator", [" ", ",", ", ", "\t", ";"])
def test_separators(tmp_path, points, separator):
    assert np.array_equal(_read(tmp_path, "\n".join(_lines(points, separator))).points, points)


def test_header_lines_windows_line_endings_and_a_byte_order_mark(tmp_path, points):
    text = "A2 turbine blade\nx/b, y/b\n" + "\n".join(_lines(points, ","))
    file = _read(tmp_path, text, newline="\r\n", encoding_prefix=b"\xef\xbb\xbf")
    assert np.array_equal(file.points, points) and file.name == "A2 turbine blade"


def test_clockwise_points_are_reversed_and_reported(tmp_path, points):
    file = _read(tmp_path, "A2\n" + "\n".join(_lines(points[::-1])))
    assert file.reversed and np.array_equal(file.points, points)
    assert not _read(tmp_path, "A2\n" + "\n".join(_lines(points))).reversed


def test_a_point_count_line(tmp_path, points):
    file = _read(tmp_path, f"A2\n{len(points)}\n" + "\n".join(_lines(points)))
    assert np.array_equal(file.points, points) and file.layout == "selig"


def test_lednicer_layout(tmp_path, points):
    le = int(np.argmin(points[:, 0]))
    upper, lower = points[: le + 1][::-1], points[le:]  # each from the leading edge to the trailing edge
    text = f"A2 (Lednicer)\n{len(upper)}.  {len(lower)}.\n\n" + "\n".join(_lines(upper)) + "\n\n" + "\n".join(_lines(lower))
    file = _read(tmp_path, text)
    assert file.layout == "lednicer" and np.array_equal(file.points, points)


def test_a_directory_is_not_a_coordinate_file(tmp_path):
    with pytest.raises(CaseError, match="is a directory"):
        read_coordinates(tmp_path)


@pytest.mark.parametrize("scale", [0.01, 10.0, 1.0])
def test_any_length_unit_gives_the_same_section(tmp_path, points, scale):
    """The blade in metres (a 10 mm axial chord), millimetres and axial chords: one section in
    axial chords (points equal to the last bit), the frame recording the unit."""
    reference = case_section(load_case(write_coordinate_case(tmp_path / "chords", points, A2_PITCH)))
    scaled = case_section(load_case(write_coordinate_case(tmp_path / "scaled", points * scale, A2_PITCH * scale)))
    assert np.array_equal(scaled.points, reference.points)
    assert scaled.pitch == pytest.approx(reference.pitch, rel=1e-15)
    assert scaled.frame.axial_chord == pytest.approx(scale, rel=1e-14)
    a, b = analyse(reference), analyse(scaled)
    assert b.throat.value == pytest.approx(a.throat.value, rel=1e-12)
    assert b.blade_area == pytest.approx(a.blade_area, rel=1e-12)
    assert b.checks.keys() == a.checks.keys() and all(b.checks[k].passed == a.checks[k].passed for k in a.checks)


def test_a_shifted_blade_passes_the_same_checks(tmp_path, points):
    """A2 moved by (5, 3): the geometric checks must not depend on where the blade sits."""
    moved = case_section(load_case(write_coordinate_case(tmp_path / "moved", points + [5.0, 3.0], A2_PITCH)))
    here = case_section(load_case(write_coordinate_case(tmp_path / "here", points, A2_PITCH)))
    a, b = analyse(here), analyse(moved)
    assert all(b.checks[k].passed == a.checks[k].passed for k in a.checks), b.failed_checks()
    assert b.checks["surfaces_do_not_cross"].passed
    assert moved.frame.origin == pytest.approx((5.0, 3.0), abs=1e-12)


def _blunt(points, cut=0.97):
    """A2 with its trailing edge cut square at x = cut (the points beyond dropped): an open loop."""
    keep = points[:, 0] < cut
    return points[keep]


def test_a_blunt_trailing_edge_is_closed_by_default(tmp_path, points):
    blunt = _blunt(points)
    assert np.linalg.norm(blunt[0] - blunt[-1]) > 1e-3
    section = case_section(load_case(write_coordinate_case(tmp_path / "blunt", blunt, A2_PITCH)))
    closure = section.closure
    assert closure is not None and closure.kind == "blunt" and section.closure_automatic
    assert closure.separation[0] == pytest.approx(section.points[0], abs=1e-12)  # the base's corners
    assert closure.separation[1] == pytest.approx(section.points[-1], abs=1e-12)
    assert closure.thickness == pytest.approx(np.linalg.norm(section.points[0] - section.points[-1]), rel=1e-12)
    for surface in section.surfaces():  # both surfaces end at the closure's tip
        assert surface.point(np.array([float(surface.parts)]))[0] == pytest.approx(closure.tip, abs=1e-12)
    report = analyse(section)
    assert report.details.trailing_edge_closure["kind"] == "blunt"
    assert report.checks["surfaces_do_not_cross"].passed


def test_closure_off_keeps_the_blunt_base(tmp_path, points):
    section = case_section(load_case(write_coordinate_case(tmp_path / "blunt", _blunt(points), A2_PITCH,
                                                           extra="trailing_edge_closure = false\n")))
    assert section.closure is None and not section.closure_automatic
    assert not np.allclose(section.trailing_edge(section.suction), section.trailing_edge(section.pressure))


def test_a_wedge_gets_no_default_closure(tmp_path, points):
    section = case_section(load_case(write_coordinate_case(tmp_path / "wedge", points, A2_PITCH)))
    assert section.closure is None


def test_a_blade_too_open_to_be_blunt_is_refused(tmp_path, points):
    with pytest.raises(CaseError, match="a blunt trailing edge may be at most 10% of the chord"):
        case_section(load_case(write_coordinate_case(tmp_path / "open", points[:600], A2_PITCH)))
