"""Blades from coordinate files: reading, validation, interpolated surfaces, naming, analysis.

The round trip: cases/A2_coordinates/blade.dat is the Selig file bladegen wrote for cases/A2
(400 clustered points per surface, 10 decimals); its imported surfaces must reproduce the
parametric A2.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import CASES
from scipy.spatial import cKDTree

from bladegen.analysis import analyse, max_thickness
from bladegen.app.case import load_case
from bladegen.app.run.geometry_outputs import write_geometry
from bladegen.app.run.pipeline import case_section
from bladegen.app.run.writers import export_points, selig_points
from bladegen.area import blade_area
from bladegen.coordinate_blade import EXIT_FROM_METAL, InterpolatedSurface, LoopSpline
from bladegen.coordinates import read_coordinates
from bladegen.errors import CaseError
from bladegen.points import MAX_SPACING_RATIO, cluster

ROUNDING = math.sqrt(2.0) * 0.5e-10  # largest position error of a point printed with 10 decimals [b]
LEBESGUE = 3.0  # bound on the amplification of data errors by quintic spline interpolation (quasi-uniform knots)
# Curvature tolerance [1/b] over x in 0.05..0.98. The C4 quintic cannot follow the jumps of
# d^2C/ds^2 of the designed blade (at P1, x = 0.1, and at the interior spline knots): through the
# unrounded points its curvature is off by 3.4e-4 next to P1 and 1.6e-4 next to x = 0.2856
# (measured). The rounding adds at most about ROUNDING / h^2 = 1.8e-5 for the spacing h >= 2e-3
# there. 5e-4 = 1.4e-4 of |C(P1)| = 3.53.
CURVATURE_TOL = 5e-4
# The nose is excluded from the curvature comparison: at the nose tip the design's dC/ds jumps
# (131961 -> 34312 1/b^2), which the C4 quintic smooths over the neighbouring points.
X_RANGE = (0.02, 0.98)


@pytest.fixture(scope="module")
def a2(paper_blades):
    return paper_blades["A2"]


@pytest.fixture(scope="module")
def imported():
    return case_section(load_case(CASES / "A2_coordinates"))


@pytest.fixture(scope="module")
def report(imported):
    return analyse(imported).to_json()


def project(surface, points: np.ndarray, iterations: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Parameters and distances of the nearest points of `surface` (Newton on (r - p) . r' = 0)."""
    tau = surface.sample_parameters(2000)
    _, i = cKDTree(surface.point(tau)).query(points)
    t = tau[i]
    for _ in range(iterations):
        d0, d1, d2 = surface.derivatives(t, 2)
        r = d0 - points
        t = np.clip(t - np.sum(r * d1, -1) / (np.sum(d1 * d1, -1) + np.sum(r * d2, -1)), 0.0, surface.parts)
    return t, np.linalg.norm(surface.point(t) - points, axis=-1)


def distance_to_blade(blade, points: np.ndarray) -> np.ndarray:
    return np.min([project(s, points)[1] for s in blade.surfaces()], axis=0)


# --------------------------------------------------------------------------- A2 round trip


def test_file_is_the_exported_a2(a2, imported):
    assert np.abs(imported.file.points - selig_points(a2, export_points(a2))).max() <= 0.5e-10 * (1 + 1e-6)


def test_round_trip_position(a2, imported):
    # interpolation error alone: the same spline through the unrounded points, at the interval midpoints
    exact = LoopSpline(selig_points(a2, export_points(a2)))
    midpoints = exact.derivatives(0.5 * (exact.t[1:] + exact.t[:-1]), 0)[0]
    interpolation = distance_to_blade(a2, midpoints).max()
    tolerance = interpolation + LEBESGUE * ROUNDING
    for surface in imported.surfaces():
        tau = np.concatenate([np.arange(surface.parts) + 0.5, np.arange(surface.parts + 1.0)])
        assert distance_to_blade(a2, surface.point(tau)).max() < tolerance


def test_round_trip_curvature_and_names(a2, imported):
    assert imported.upper_and_lower()[0] is imported.suction and imported.turning == "clockwise"
    for surface in imported.surfaces():
        designed = getattr(a2, surface.name)
        g = surface.geometry(surface.sample_parameters(8))
        keep = (g["point"][:, 0] > X_RANGE[0]) & (g["point"][:, 0] < X_RANGE[1])
        t, distance = project(designed, g["point"][keep])
        assert distance.max() < 1e-9  # on the surface of the same name
        assert np.abs(g["curvature"][keep] - designed.geometry(t)["curvature"]).max() < CURVATURE_TOL
    # both trailing edges and the designed leading edge lie on the loop
    assert np.allclose(imported.suction.point(np.array([float(imported.suction.parts)])), [[1.0, -1.0]], atol=1e-15)
    assert np.allclose(imported.pressure.point(np.array([float(imported.pressure.parts)])), [[1.0, -1.0]], atol=1e-15)


def test_round_trip_throat_area_thickness(a2, imported, report):
    assert abs(report["throat"]["value"] - 0.5 * a2.pitch) < 1e-4
    assert report["throat"]["perpendicularity_error_deg"] < 1e-6
    exact_area = blade_area(a2.suction, a2.pressure)
    assert abs(report["blade_area"] / exact_area - 1.0) < 1e-5
    # the polygon of the 799 points misses the segments' bulges: area error O(h^2 C), larger than the spline's
    assert abs(report["details"]["polygon_area"] - exact_area) > abs(report["blade_area"] - exact_area)
    assert abs(report["max_thickness"]["value"] - max_thickness(a2).value) < 1e-6
    assert report["checks"]["surfaces_do_not_cross"]["passed"]
    assert report["checks"]["flow_width_monotonic_decreasing"]["passed"]
    assert report["details"]["exit_angle_source"] == "case"
    json.dumps(report, allow_nan=False)


def test_sign_changes_match_the_design(report):
    # A2's suction surface is convex except just before the trailing edge (bladegen check fails there too)
    suction = report["surfaces"]["suction"]
    assert [round(c["x"], 2) for c in suction["curvature_sign_changes"]] == [0.98]
    assert suction["min_curvature"]["value"] < -16
    # the pressure surface (from x = 0.024 on the suction side round the nose) has one inflection
    assert len(report["surfaces"]["pressure"]["curvature_sign_changes"]) == 1


def test_clustering_on_imported_surfaces(imported):
    for surface in imported.surfaces():
        p = cluster(surface, 200)
        assert p.spacing_ratio <= MAX_SPACING_RATIO
        assert np.all(np.diff(p.s) > 0)
        assert np.allclose(p.xy[0], imported.leading_edge, atol=1e-15)
        assert np.allclose(p.xy[-1], surface.nodes[-1], atol=1e-15)
        assert abs(p.s[-1] - surface.length) < 1e-12


def test_arc_length_matches_the_design(a2, imported):
    # suction from the imported LE to the TE = designed suction length minus its arc up to that LE
    t_le, _ = project(a2.suction, imported.leading_edge[None, :])
    expected = a2.suction.length - a2.suction.arc_length(t_le)[0]
    assert abs(imported.suction.length - expected) < 1e-8


# --------------------------------------------------------------------------- naming by turning


def write_case(directory, points, exit_angle: float | None, name: str = "blade"):
    directory.mkdir()
    body = "\n".join(f"{x:.10f} {y:.10f}" for x, y in points)
    (directory / "blade.dat").write_text(f"{name}\n{body}\n")
    exit_line = "" if exit_angle is None else f"exit_angle = {exit_angle}\n"
    (directory / "case.toml").write_text(
        f'[blade]\ncoordinates = "blade.dat"\n[cascade]\npitch = 1.1547005383792515\n'
        f"inlet_angle = 0.0\n{exit_line}"
    )
    return load_case(directory)


def test_mirrored_blade_swaps_the_names(tmp_path, imported):
    # y -> -y reverses the loop's sense: reverse the order to keep Selig order (counter-clockwise)
    mirrored = imported.file.points[::-1] * np.array([1.0, -1.0])
    blade = case_section(write_case(tmp_path / "mirror", mirrored, 60.0))
    assert blade.upper_and_lower()[0] is blade.pressure and blade.turning == "counter-clockwise"
    for name in ("suction", "pressure"):
        original, flipped = getattr(imported, name), getattr(blade, name)
        assert flipped.parts == original.parts
        tau = original.sample_parameters(4)
        g, h = original.geometry(tau), flipped.geometry(tau)
        assert np.abs(h["point"] - g["point"] * [1.0, -1.0]).max() < 1e-12
        scale = np.abs(g["curvature"]).max()
        assert np.abs(h["curvature"] + g["curvature"]).max() < 1e-9 * scale  # mirror: C -> -C
    report = analyse(blade).to_json()
    assert abs(report["throat"]["value"] - 0.5 * blade.pitch) < 1e-4
    assert report["checks"]["flow_width_monotonic_decreasing"]["passed"]


@pytest.mark.parametrize("mirror", [False, True])
def test_exit_angle_estimated_from_the_metal_angle(tmp_path, imported, mirror):
    points = imported.file.points[::-1] * np.array([1.0, -1.0]) if mirror else imported.file.points
    blade = case_section(write_case(tmp_path / "estimate", points, None))
    assert blade.exit_angle_source == EXIT_FROM_METAL
    sign = -1.0 if mirror else 1.0
    # the camber direction over the last 20 % lies within 1 deg of A2's design exit flow angle -60 deg
    assert abs(blade.exit_angle - sign * -60.0) < 1.0
    assert blade.upper_and_lower()[0].name == ("pressure" if mirror else "suction")


# --------------------------------------------------------------------------- roughness


def test_roughness_finds_a_bumped_point(tmp_path, imported):
    points = imported.file.points.copy()
    k = int(np.argmin(np.abs(points[:400, 0] - 0.5)))  # a suction point at x = 0.5
    normal = np.array([-(points[k + 1, 1] - points[k - 1, 1]), points[k + 1, 0] - points[k - 1, 0]])
    points[k] += 3e-5 * normal / np.linalg.norm(normal)  # a 3e-5 b bump
    blade = case_section(write_case(tmp_path / "bump", points, -60.0))
    rough = analyse(blade).to_json()["surfaces"]["suction"]["roughness"]
    clean = analyse(imported).to_json()["surfaces"]["suction"]["roughness"]
    for jump in rough["largest_curvature_jumps"]:
        assert abs(jump["from"]["x"] - 0.5) < 0.03
    # away from the nose the clean file's curvature jumps are small; the bump's are far larger
    assert abs(rough["largest_curvature_jumps"][0]["value"]) > 5 * abs(clean["largest_curvature_jumps"][0]["value"])
    assert abs(rough["max_abs_dcurvature_ds"]["x"] - 0.5) < 0.01


# --------------------------------------------------------------------------- bad files


def _a2_lines(imported) -> list[str]:
    return [f"{x:.10f} {y:.10f}" for x, y in imported.file.points]


def _bad_files(lines: list[str]) -> dict[str, tuple[str, list[str]]]:
    """name -> (file text, fragments the message must contain)."""
    crossed = lines.copy()
    crossed[100], crossed[700] = crossed[700], crossed[100]
    repeated = lines[:51] + [lines[50]] + lines[51:]
    return {
        "three_values": ("A2\n" + "\n".join(lines[:5] + ["0.5 0.1 0.2"] + lines[5:]), ["line 7", "'0.5 0.1 0.2'", "3 values"]),
        "not_a_number": ("A2\n" + "\n".join(lines[:3] + ["0.5 abc"] + lines[3:]), ["line 5", "y = 'abc'", "not a number"]),
        "nan": ("\n".join(lines[:9] + ["nan 0.1"] + lines[9:]), ["line 10", "x = 'nan'", "not finite"]),
        "inf": ("\n".join(lines[:9] + ["0.3 -inf"] + lines[9:]), ["line 10", "y = '-inf'", "not finite"]),
        "name_not_first": ("\n".join(lines[:3] + ["A2 blade"] + lines[3:]), ["line 4", "x = 'A2'", "not a number"]),
        "too_few": ("A2\n" + "\n".join(lines[::50]), ["16 points", "at least 20"]),
        "repeated": ("A2\n" + "\n".join(repeated), ["repeated point", "line 52", "line 53"]),
        "open_loop": ("A2\n" + "\n".join(lines[:600]), ["loop not closed", "line 601", "% of the chord", "at most 10%"]),
        "self_intersecting": ("A2\n" + "\n".join(crossed), ["self-intersecting", "line 102", "line 702"]),
    }


BAD_FILES = ("three_values", "not_a_number", "nan", "inf", "name_not_first", "too_few", "repeated",
             "open_loop", "self_intersecting")


@pytest.mark.parametrize("kind", BAD_FILES)
def test_bad_coordinate_files(tmp_path, imported, kind):
    text, fragments = _bad_files(_a2_lines(imported))[kind]
    path = tmp_path / f"{kind}.dat"
    path.write_text(text + "\n")
    with pytest.raises(CaseError) as error:
        read_coordinates(path)
    message = str(error.value)
    assert message.startswith(str(path))
    for fragment in fragments:
        assert fragment in message, (fragment, message)


def test_unreadable_files(tmp_path):
    with pytest.raises(CaseError, match="missing.dat: cannot read the coordinate file"):
        read_coordinates(tmp_path / "missing.dat")
    with pytest.raises(CaseError, match="is a directory; expected a coordinate file"):
        read_coordinates(tmp_path)
    binary = tmp_path / "binary.dat"
    binary.write_bytes(b"\xff\xfe\x00 1 2\n")
    with pytest.raises(CaseError, match="binary.dat: not UTF-8 text"):
        read_coordinates(binary)


def test_comments_blank_lines_and_trailing_edge_gap(tmp_path, imported):
    lines = _a2_lines(imported)
    text = "# exported by bladegen\nA2  # name\n\n" + "\n".join(lines[:300]) + "\n\n# middle\n" + "\n".join(lines[300:])
    path = tmp_path / "commented.dat"
    path.write_text(text)
    assert np.array_equal(read_coordinates(path), imported.file.points)
    # a finite trailing edge: drop the closing point, gap 0.0012 / chord 1.43 < 1 %
    path.write_text("\n".join(lines[:-1]))
    assert read_coordinates(path).shape == (798, 2)


def test_interpolated_surface_derivatives_are_consistent(imported):
    """tau-derivatives against central differences of the next lower order, on both surfaces."""
    for surface in imported.surfaces():
        assert isinstance(surface, InterpolatedSurface)
        tau = np.arange(surface.parts) + 0.37
        step = 1e-5
        lo, hi = surface.derivatives(tau - step, 3), surface.derivatives(tau + step, 3)
        mid = surface.derivatives(tau, 3)
        for k in range(3):
            fd = (hi[k] - lo[k]) / (2 * step)
            assert np.abs(fd - mid[k + 1]).max() < 1e-5 * max(1.0, np.abs(mid[k + 1]).max())
        assert surface.arc_length(np.array([float(surface.parts)]))[0] == pytest.approx(surface.length, rel=1e-14)


def test_write_imported_design(tmp_path, imported, report):
    written = write_geometry(imported, analyse(imported), tmp_path / "out")
    assert [p.name for p in written] == ["blade.csv", "blade.dat", "geometry.json", "blade.step", "blade.iges",
                                         "cascade.png", "curvature.png"]
    assert all(p.exists() for p in written)
    assert json.loads((tmp_path / "out" / "geometry.json").read_text())["throat"]["value"] == report["throat"]["value"]
    again = read_coordinates(tmp_path / "out" / "blade.dat")  # re-clustered points lie on the imported loop
    assert distance_to_blade(imported, again).max() < 1e-10


def test_smoothing_recovers_curvature_from_noisy_points(tmp_path, a2):
    """Digitised points carry scatter. Interpolating them turns 1e-5 of noise into curvature
    errors of O(noise / h^2); a smoothing spline allowed that RMS distance keeps the curvature
    near the exact one (compared over 0.2 < x < 0.8 on the suction surface)."""
    clean = read_coordinates(CASES / "A2_coordinates" / "blade.dat")
    rng = np.random.default_rng(7)
    noisy = clean + rng.normal(scale=1e-5, size=clean.shape)
    noisy[-1] = noisy[0]  # keep the loop closed at the trailing edge
    errors = {}
    for smoothing in (0.0, 1e-5):
        case_dir = tmp_path / f"s{smoothing:g}"
        case_dir.mkdir()
        (case_dir / "blade.dat").write_text("noisy A2\n" + "\n".join(f"{x:.12f} {y:.12f}" for x, y in noisy) + "\n")
        (case_dir / "case.toml").write_text(
            f'[blade]\ncoordinates = "blade.dat"\nsmoothing = {smoothing}\n'
            "[cascade]\npitch = 1.1547005383792515\ninlet_angle = 0.0\nexit_angle = -60.0\n")
        blade = case_section(load_case(case_dir))
        tau = blade.suction.sample_parameters(4)
        g = blade.suction.geometry(tau)
        inside = (g["point"][:, 0] > 0.2) & (g["point"][:, 0] < 0.8)
        t_exact, _ = project(a2.suction, g["point"][inside])
        exact = a2.suction.geometry(t_exact)["curvature"]
        errors[smoothing] = np.abs(g["curvature"][inside] - exact).max()
    assert errors[1e-5] < 0.2 * errors[0.0]
    assert errors[1e-5] < 0.5
