"""`bladegen stack`: the lofted solid against the designed sections, the STL, the interpolation,
and bad stack files.

Tolerances and why:
- volume of a straight stack (a linear cascade, no lean or sweep): the divergence theorem on the
  solid's lateral faces (meshing.cad.lateral_volume) against A b^2 H (the same section) and
  A H (b0^2 + b0 b1 + b1^2) / 3 (the chord tapering linearly between two sections, where the loft
  is linear in z): 1e-6 relative, as the issue asks (measured: 1e-13);
- a section cut from the solid at a given span (its lateral faces solved for z = const by Newton's
  method) lies on the designed section within 1e-7 axial chords: the loft interpolates the
  section curves, and the designed section is sampled 20000 times per part (the distance to that
  polyline, not to the curve, is what is measured);
- the STL's enclosed volume differs from the solid's by at most the sum over triangles of area
  times the distance of the triangle's centroid from the solid's surface (the chordal deviation
  of the surface mesh, measured by gmsh.model.getClosestPoint).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import CASES
from scipy.spatial import cKDTree

from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.stack.command import run_stack
from bladegen.app.stack.case import Interpolator, load_stack
from bladegen.area import blade_area
from bladegen.section_builder import build_section
from meshing.cad import spanwise_cut
from meshing.session import gmsh_session

BASE = CASES / "A2"
VOLUME_TOLERANCE = 1e-6
CUT_TOLERANCE = 1e-7  # axial chords


def write_stack(tmp_path, text: str, name: str = "stacked"):
    directory = tmp_path / name
    directory.mkdir()
    (directory / "stack.toml").write_text(f'base = "{BASE}"\n' + text)
    return directory


def sections(*rows: str) -> str:
    return "".join(f"\n[[section]]\n{row}\n" for row in rows)


STRAIGHT = '[linear]\nspan = 60.0\n' + sections("span = 0.0\naxial_chord = 40.0", "span = 0.5\naxial_chord = 40.0",
                                                 "span = 1.0\naxial_chord = 40.0")
TAPERED = '[linear]\nspan = 60.0\n' + sections("span = 0.0\naxial_chord = 30.0", "span = 1.0\naxial_chord = 50.0")
TWISTED = '[linear]\nspan = 60.0\n' + sections(
    'span = 0.0\naxial_chord = 40.0\n[section.set]\n"cascade.exit_angle" = -65.2087\n"cascade.throat_ratio" = 0.4193\n'
    '"cascade.stagger" = -48.0\n"suction.end_angle" = -70.2\n"pressure.end_angle" = -61.7',
    "span = 0.5\naxial_chord = 40.0\nsweep = 2.0\nlean = -1.0",
    'span = 1.0\naxial_chord = 40.0\n[section.set]\n"cascade.exit_angle" = -55.285\n"cascade.throat_ratio" = 0.5695\n'
    '"cascade.stagger" = -42.0\n"suction.end_angle" = -60.3\n"pressure.end_angle" = -51.8')


def a2_area() -> float:
    from bladegen.app.case import load_case

    case = load_case(BASE)
    section = build_section(case.blade, case.name, case.source)
    return blade_area(section.suction, section.pressure)


def test_straight_stack_volume_is_area_times_span(tmp_path):
    result = run_stack(load_stack(write_stack(tmp_path, STRAIGHT)), tmp_path / "out", plots=False)
    assert result.loft.closed and result.loft.volume_method == "divergence theorem"
    expected = a2_area() * 40.0**2 * 60.0
    assert abs(result.loft.volume / expected - 1.0) < VOLUME_TOLERANCE


def test_tapered_stack_volume_is_the_integral_of_the_section_areas(tmp_path):
    result = run_stack(load_stack(write_stack(tmp_path, TAPERED)), tmp_path / "out", plots=False)
    expected = a2_area() * 60.0 * (30.0**2 + 30.0 * 50.0 + 50.0**2) / 3.0
    assert abs(result.loft.volume / expected - 1.0) < VOLUME_TOLERANCE


def read_stl(path):
    """Triangles (T, 3, 3) of an ASCII STL file."""
    vertices = [list(map(float, line.split()[1:])) for line in path.read_text().splitlines()
                if line.strip().startswith("vertex")]
    return np.array(vertices).reshape(-1, 3, 3)


def min_distance(samples: np.ndarray, polylines: list[np.ndarray]) -> np.ndarray:
    """Distance of each sample from the nearest of the polylines' segments (next to its nearest vertex)."""
    best = np.full(samples.shape[0], np.inf)
    for line in polylines:
        i = cKDTree(line).query(samples)[1]
        for a, b in ((np.maximum(i - 1, 0), i), (i, np.minimum(i + 1, line.shape[0] - 1))):
            d = line[b] - line[a]
            t = np.clip(np.einsum("ij,ij->i", samples - line[a], d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-300),
                        0.0, 1.0)
            best = np.minimum(best, np.linalg.norm(samples - line[a] - t[:, None] * d, axis=1))
    return best


@pytest.mark.slow
def test_solid_closed_sections_cut_back_and_stl_watertight(tmp_path):
    directory = write_stack(tmp_path, TWISTED)
    spec = load_stack(directory)
    result = run_stack(spec, tmp_path / "out", plots=False)
    out = tmp_path / "out"
    with gmsh_session("check") as gmsh:
        occ = gmsh.model.occ
        shapes = occ.importShapes(str(out / "blade3d.step"))
        occ.synchronize()
        volumes = [tag for dim, tag in shapes if dim == 3]
        assert len(volumes) == 1  # one solid read back
        faces = gmsh.model.getBoundary([(3, volumes[0])], oriented=False)
        edges = [abs(e) for _, f in faces for _, e in gmsh.model.getBoundary([(2, f)], oriented=False)]
        assert all(edges.count(e) == 2 for e in set(edges))  # closed: every edge bounds two faces

        triangles = read_stl(out / "blade3d.stl")
        centroids = triangles.mean(axis=1)
        distance = np.full(centroids.shape[0], np.inf)
        for _, face in faces:
            closest = np.reshape(gmsh.model.getClosestPoint(2, face, centroids.ravel())[0], (-1, 3))
            distance = np.minimum(distance, np.linalg.norm(closest - centroids, axis=1))

        for stacked in result.sections:  # each given section cut from the solid at its height
            if stacked.span in (0.0, 1.0):
                continue  # the caps are the end sections themselves
            samples = np.vstack([spanwise_cut(gmsh, face, stacked.placement.height, False, count=400)
                                 for _, face in faces if gmsh.model.getType(2, face) != "Plane"])
            gap = min_distance(samples, [stacked.placement.spatial(s.point(s.sample_parameters(20000)))
                                         for s in stacked.section.surfaces()]) / stacked.placement.axial_chord
            assert gap.max() < CUT_TOLERANCE

    keys = np.round(triangles.reshape(-1, 3) / 1e-9).astype(np.int64)
    _, index = np.unique(keys, axis=0, return_inverse=True)
    corners = index.reshape(-1, 3)
    edges = np.sort(np.vstack([corners[:, [0, 1]], corners[:, [1, 2]], corners[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # watertight: every edge shared by exactly two triangles
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    stl_volume = abs(np.sum(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0)
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    assert abs(stl_volume - result.loft.volume) <= np.sum(areas * distance)


def test_given_sections_are_their_cases_exactly(tmp_path):
    from bladegen.app.case import parse_case, read_case_file
    from bladegen.app.studies.variables import assign, parse_key_path

    spec = load_stack(write_stack(tmp_path, TWISTED))
    inputs = Interpolator(spec)
    data = read_case_file(BASE / "case.toml")
    for key, value in {"cascade.exit_angle": -65.2087, "cascade.throat_ratio": 0.4193, "cascade.stagger": -48.0,
                       "suction.end_angle": -70.2, "pressure.end_angle": -61.7}.items():
        assign(data, parse_key_path(key), value)
    direct = parse_case(data, "direct", BASE)
    stacked = inputs.case(0.0, "hub")
    a = build_section(direct.blade, "a", "a")
    b = build_section(stacked.blade, "b", "b")
    for s, t in zip(a.surfaces(), b.surfaces()):
        assert np.array_equal(s.spline.a, t.spline.a)
    between = inputs.blade_data(0.25)["cascade"]["exit_angle"]
    assert -65.2087 < between < -60.0  # monotone between its neighbours (PCHIP)


@pytest.mark.slow
def test_annular_stack_example(tmp_path):
    assert main(["--quiet", "stack", str(CASES / "A2_stacked"), "--out", str(tmp_path), "--sections", "5"]) == EXIT_OK
    out = tmp_path / "A2_stacked"
    report = json.loads((out / "stack.json").read_text())
    assert report["solid"]["closed"] and len(report["sections"]) == 5
    for row in report["sections"]:
        radius = 200.0 + row["span"] * 100.0
        assert row["pitch"] == pytest.approx(2 * np.pi * radius / 34 / 40.0, rel=1e-12)
        assert row["placement_deviation"] < 1e-9 * 40.0
    lines = (out / "sections.csv").read_text().splitlines()
    assert lines[0] == "section,span,surface,x,r,theta"
    r = np.array([float(line.split(",")[4]) for line in lines[1:]])
    spans = np.array([float(line.split(",")[1]) for line in lines[1:]])
    assert np.max(np.abs(r - (200.0 + 100.0 * spans))) < 1e-9  # every point on its cylinder
    for name in ("blade3d.step", "blade3d.stl", "blade3d.png", "spanwise.png"):
        assert (out / name).stat().st_size > 0


@pytest.mark.parametrize("text, words", [
    ('[linear]\nspan = 60.0\n' + sections("span = 0.0\naxial_chord = 40.0", "span = 1.0\naxial_chord = 40.0",
                                          "span = 0.5\naxial_chord = 40.0"), ["rise strictly", "0.5"]),
    ('[annulus]\nhub_radius = 300.0\ntip_radius = 200.0\nblade_count = 34\n'
     + sections("span = 0.0\naxial_chord = 40.0", "span = 1.0\naxial_chord = 40.0"), ["tip_radius", "hub_radius"]),
    ('[linear]\nspan = 60.0\n' + sections("span = 0.0\naxial_chord = 40.0",
                                          'span = 1.0\naxial_chord = 40.0\n[section.set]\n"cascade.throat_ratio" = 0.95'),
     ["span 1", "cannot be built", "throat"]),
    ('[linear]\nspan = 60.0\n' + sections("span = 0.0\naxial_chord = 40.0",
                                          'span = 1.0\naxial_chord = 40.0\n[section.set]\n"cascade.stager" = -40.0'),
     ["stager", "stagger"]),
])
def test_bad_stack_is_one_message(tmp_path, capsys, text, words):
    directory = write_stack(tmp_path, text)
    assert main(["stack", str(directory), "--out", str(tmp_path / "out")]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert err.count("error:") == 1 and "Traceback" not in err
    for word in words:
        assert word in err
    assert not (tmp_path / "out" / "stacked" / "blade3d.step").exists()


def test_a_loft_that_pinches_is_refused(tmp_path):
    """A2 at the hub and A2 turned by 150 degrees about its centroid 2 mm above: each control point
    is blended from one section to the other, so halfway the cut is the section under
    (I + R) / 2, a map that shrinks it to cos(75 deg) = 0.26 across: a pinch, refused before the
    surface mesh (gmsh does not finish meshing it)."""
    from bladegen.app.case import load_case
    from bladegen.stacking import Placement, stacking_point
    from meshing.cad import write_loft
    from meshing.errors import MeshingError

    case = load_case(BASE)
    section = build_section(case.blade, case.name, case.source)
    area = blade_area(section.suction, section.pressure) * 40.0**2
    origin = tuple(stacking_point(section, "centroid"))
    turn = np.radians(150.0)
    rotation = np.array([[np.cos(turn), -np.sin(turn), 0.0], [np.sin(turn), np.cos(turn), 0.0], [0.0, 0.0, 1.0]])
    hub = [Placement(0.0, 40.0, 0.0, 0.0, origin, False).place(c.curve)[0] for c in section.cad_curves()]
    tip = [c.transformed(c.control_points @ rotation.T) for c in
           (Placement(2.0, 40.0, 0.0, 0.0, origin, False).place(c.curve)[0] for c in section.cad_curves())]
    with pytest.raises(MeshingError, match="pinches"):
        write_loft([hub, tip], tmp_path / "b.step", tmp_path / "b.stl", levels=[1.0], areas=[(area, area)])
    straight = [hub, [c.transformed(c.control_points + [0.0, 0.0, 2.0]) for c in hub]]
    assert write_loft(straight, tmp_path / "c.step", tmp_path / "c.stl", levels=[1.0], areas=[(area, area)]).closed


def test_crossing_segments_finds_a_figure_of_eight():
    from meshing.cad import crossing_segments

    t = np.linspace(0.0, 2.0 * np.pi, 201)
    circle = np.column_stack([np.cos(t), np.sin(t)])
    s = t + 0.3  # the crossing at the origin falls inside segments, not on a vertex
    eight = np.column_stack([np.sin(s), np.sin(s) * np.cos(s)])
    assert crossing_segments([circle[:101], circle[100:]]) is None
    where = crossing_segments([eight[:60], eight[59:]])
    assert where is not None and np.linalg.norm(where) < 0.05  # it crosses itself at the origin


def test_annular_mid_section_cut_back_from_the_solid(tmp_path):
    """A2_stacked's mid section (A2 at r = 250 mm), cut from the solid on its cylinder (the lateral
    faces solved for r = 250 by Newton's method), lies on the wrapped designed section within
    1e-7 axial chords (its B-spline is within 1e-9 chords of it)."""
    from bladegen.app.stack.case import load_stack
    from meshing.cad import _straddles

    result = run_stack(load_stack(CASES / "A2_stacked"), tmp_path, plots=False)
    mid = next(s for s in result.sections if s.span == 0.5)
    radius = mid.placement.height
    with gmsh_session("check") as gmsh:
        shapes = gmsh.model.occ.importShapes(str(tmp_path / "blade3d.step"))
        gmsh.model.occ.synchronize()
        volume = next(tag for dim, tag in shapes if dim == 3)
        faces = [f for _, f in gmsh.model.getBoundary([(3, volume)], oriented=False)
                 if _straddles(gmsh, f, radius, True)]
        samples = np.vstack([spanwise_cut(gmsh, face, radius, True, count=400) for face in faces])
    assert np.max(np.abs(np.hypot(samples[:, 1], samples[:, 2]) - radius)) < 1e-9 * radius
    gap = min_distance(samples, [mid.placement.spatial(s.point(s.sample_parameters(20000)))
                                 for s in mid.section.surfaces()]) / mid.placement.axial_chord
    assert gap.max() < CUT_TOLERANCE
