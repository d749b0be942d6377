"""Every command on a designed rounded trailing edge (cases/A2_round_te, issue 24): the CAD file holds
the arcs, the mesh and the Euler solution of the closed section, the boundary layers' base region,
optimisation variables, live controls and stacked sections."""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import CASES, cad_files

from bladegen.app.case import load_case, read_case_file
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.errors import CaseError
from bladegen.section_builder import build_section
from meshing.quality import MAX_ASPECT_FLOOR, MIN_ANGLE_FLOOR

ROUND = CASES / "A2_round_te"
ROUNDED = ["A2_round_te", "B1_round_te", "B2_round_te"]
"""A2's surfaces end G2 on the arc by the matched end scale; B1's and B2's pressure surfaces, concave to
their ends, through a curvature ramp (bladegen.trailing_edge.CurvatureRamp)."""
SAMPLES = 400


def section(name: str = "A2_round_te"):
    case = load_case(CASES / name)
    return build_section(case.blade, case.name, case.source)


def step_curves(path):
    """(parameter range, points at SAMPLES parameters) of every curve of a STEP file, by gmsh (OCC)."""
    curves, _ = cad_files.read_curves(path, SAMPLES)
    return [(bounds, points) for _, bounds, _, points, _ in curves]


@pytest.mark.parametrize("name", ROUNDED)
def test_step_holds_the_designed_arcs(tmp_path, name):
    """blade.step: six curves (each surface's leading edge, spline and half arc), each trailing-edge arc
    within 1e-9 b of bladegen's at the same parameter (the fit is within 1e-11, STEP keeps 12 digits)."""
    assert main(["--quiet", "design", str(CASES / name), "--out", str(tmp_path), "--no-plots"]) == EXIT_OK
    blade = section(name)
    curves = step_curves(tmp_path / name / "blade.step")
    assert len(curves) == 6
    u = np.linspace(0.0, 1.0, SAMPLES)
    for surface in blade.designed:
        arc = surface.trailing_edge.derivatives(u, 0)[0]
        errors = [np.max(np.linalg.norm(points - arc, axis=1)) for (lo, hi), points in curves if (lo, hi) == (0.0, 1.0)]
        assert min(errors) < 1e-9
    report = json.loads((tmp_path / name / "geometry.json").read_text())
    for name in ("suction", "pressure"):
        join = report["surfaces"][name]["continuity"]["trailing_edge_join"]
        assert join["position"] < 1e-14 and join["curvature"] < 1e-9 * abs(join["curvature_value"])


@pytest.mark.slow
@pytest.mark.parametrize("name", ROUNDED)
def test_mesh_and_euler_on_the_round_trailing_edge(tmp_path, name):
    """The closed section meshes within the quality floors and the Euler solution converges by default
    (coarse mesh), with the throat still the input (measured on 2 shared cores: A2_round_te 21 iterations,
    B1_round_te 21, B2_round_te 20; te-g2's S-bend on B1 had 2.2 orders in 200)."""
    assert main(["--quiet", "run", str(CASES / name), "--out", str(tmp_path), "--level", "coarse",
                 "--no-plots"]) == EXIT_OK
    out = tmp_path / name
    quality = json.loads((out / "mesh_quality.json").read_text())
    assert quality["min_angle_deg"] > MIN_ANGLE_FLOOR and quality["max_aspect_ratio"] < MAX_ASPECT_FLOOR
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is True
    geometry = json.loads((out / "geometry.json").read_text())
    assert abs(geometry["throat"]["value"] - geometry["throat"]["design"]) < 1e-12


@pytest.mark.slow
@pytest.mark.parametrize("name", ROUNDED)
def test_boundary_layers_end_at_the_separation_points(tmp_path, name):
    """With [viscous] the layers, coupled to the Euler solution, end where the closure starts, and the
    base region enters Denton's loss: t = |S_s - S_p| (about the 0.02 b diameter) in a non-zero base term
    -Cpb t / w."""
    case_dir = tmp_path / "case"
    case_dir.mkdir()
    text = (CASES / name / "case.toml").read_text()
    (case_dir / "case.toml").write_text(text + "\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\n")
    assert main(["--quiet", "run", str(case_dir), "--out", str(tmp_path / "out"), "--level", "coarse",
                 "--no-plots"]) == EXIT_OK
    summary = json.loads((tmp_path / "out" / "case" / "summary.json").read_text())
    layer = summary["boundary_layer"]
    assert summary["converged"] is True
    assert layer["interaction_method"] == "coupled (euler)" and layer["interaction"]["converged"] is True
    assert 0.019 < layer["trailing_edge_thickness"] < 0.021
    loss = layer["loss"]
    cpb, t = layer["base_pressure_coefficient"], layer["trailing_edge_thickness"]
    assert loss["base"] == pytest.approx(-cpb * t / loss["mixing_width"], rel=1e-12) and loss["base"] > 0.0
    assert summary["profile_loss"] > 0.0


def test_thickness_is_an_optimisation_variable():
    from bladegen.app.studies.variables import design_space

    data = read_case_file(ROUND / "case.toml")
    space = design_space(data, {"trailing_edge.thickness": [0.01, 0.03]}, "case.toml", ROUND, shape_only=True)
    assert [v.path for v in space.variables] == ["trailing_edge.thickness"]
    with pytest.raises(CaseError, match=r"trailing_edge.thickness"):
        design_space(data, {"trailing_edge.thickness": [0.01, 0.3]}, "case.toml", ROUND, shape_only=True)


def test_live_has_the_trailing_edge_controls():
    from bladegen.app.live.controls import controls

    data = read_case_file(ROUND / "case.toml")
    found = {c.key: c for c in controls(data, load_case(ROUND).blade)}
    thickness = found["trailing_edge.thickness"]
    assert thickness.value == 0.02 and thickness.start > 0.0 and thickness.end <= 0.1


def test_bad_trailing_edge_exits_2(tmp_path, capsys):
    case_dir = tmp_path / "bad"
    case_dir.mkdir()
    text = (ROUND / "case.toml").read_text().replace("thickness = 0.02", "thickness = 0.2")
    (case_dir / "case.toml").write_text(text)
    assert main(["check", str(case_dir)]) == EXIT_INPUT
    assert "[trailing_edge] thickness = 0.2" in capsys.readouterr().err


@pytest.mark.slow
def test_stack_of_sections_with_trailing_edge_thickness(tmp_path):
    """Two sections of A2_round_te with t = 0.03 and 0.01 (and one interpolated between) loft into a
    closed solid, written as STEP and STL."""
    stack = tmp_path / "S"
    stack.mkdir()
    (stack / "stack.toml").write_text(
        f'name = "round_te_stack"\nbase = "{ROUND.as_posix()}"\nunit = "mm"\nstacking = "centroid"\n'
        '[linear]\nspan = 60.0\n'
        '[[section]]\nspan = 0.0\naxial_chord = 40.0\n[section.set]\n"trailing_edge.thickness" = 0.03\n'
        '[[section]]\nspan = 1.0\naxial_chord = 40.0\n[section.set]\n"trailing_edge.thickness" = 0.01\n')
    assert main(["--quiet", "stack", str(stack), "--out", str(tmp_path / "out"), "--sections", "3"]) == EXIT_OK
    for name in ("blade3d.step", "blade3d.stl", "stack.json"):
        assert (tmp_path / "out" / "S" / name).stat().st_size > 0


@pytest.mark.slow
def test_the_closed_arc_couples_on_the_panel_method(tmp_path):
    """The coupled panel solution on the closed section (solver.interaction with a base): the layers
    end at the separation points (to 1e-4 b: the re-panelling spline through the surface points), the wake leaves the closure's tip, the
    base region is Denton's base terms, and it converges (exit Mach 0.3, Re 8e5, Tu 1 %). Its Y is
    the march's on the same closed section to 5 % (measured 0.0204 against 0.0207: on this section
    the panel speeds at the separation points are not singular, so the march is a fair comparison;
    on A2's wedge, where it is, the march is refused on the panel method)."""
    text = (ROUND / "case.toml").read_text().replace("exit_mach = 0.8", "exit_mach = 0.3")
    arc = text.replace("thickness = 0.02 ", "thickness = 0.02\nclosure = false\n", 1)
    runs = {}
    for name, source, extra in (("coupled", text, ""), ("march", text, "interaction = false\n"), ("arc", arc, "")):
        case_dir = tmp_path / name
        case_dir.mkdir()
        (case_dir / "case.toml").write_text(source + f"\n[viscous]\nreynolds = 8e5\nturbulence_intensity = 1.0\n{extra}")
        assert main(["--quiet", "run", str(case_dir), "--out", str(tmp_path / f"out_{name}"), "--solver", "panel",
                     "--level", "coarse", "--no-plots"]) == EXIT_OK
        out = tmp_path / f"out_{name}" / name
        rows = (out / "boundary_layer.csv").read_text().splitlines()
        runs[name] = (json.loads((out / "summary.json").read_text()), [r.split(",") for r in rows[1:]])
    summary, rows = runs["coupled"]
    layer = summary["boundary_layer"]
    assert layer["interaction_method"] == "coupled (panel)" and layer["interaction"]["converged"] is True
    assert not any("does not model" in w for w in layer["warnings"])
    march_summary, _ = runs["march"]
    blade = section()
    for surface, point in zip(blade.upper_and_lower(), blade.closure.separation):
        last = [float(r[2]) for r in rows if r[0] == surface.name][-1]
        assert last == pytest.approx((point[0] - blade.leading_edge[0]) / blade.axial_chord, abs=1e-4)
    wake_x = [float(r[2]) for r in rows if r[0] == "wake"]
    tip_x = (blade.closure.tip[0] - blade.leading_edge[0]) / blade.axial_chord
    assert wake_x[0] == pytest.approx(tip_x, abs=1e-9)  # the wake starts at the wedge's tip
    loss = layer["loss"]
    cpb, t = layer["base_pressure_coefficient"], layer["trailing_edge_thickness"]
    assert 0.019 < t < 0.021 and loss["base"] == pytest.approx(-cpb * t / loss["mixing_width"], rel=1e-12)
    assert summary["profile_loss"] == pytest.approx(march_summary["profile_loss"], rel=0.05)
    # closure = false: the flow solves the arc, the coupled layers leave it at the same separation
    # points and their base region is closed by the default wedge (bladegen.app.viscous.coupled), so
    # Y is the closed section's, the point sets apart (measured 0.0203 against 0.0204)
    arc_summary, arc_rows = runs["arc"]
    arc_layer = arc_summary["boundary_layer"]
    assert arc_layer["interaction_method"] == "coupled (panel)" and arc_layer["interaction"]["converged"] is True
    assert any("closes its base region by bladegen's default wedge" in w for w in arc_layer["warnings"])
    assert not any("rounded and not closed" in w for w in arc_layer["warnings"])
    # t/b: the closure's thickness over the arc's axial chord, 1 (the closed section's b is the tip's, 1.0198)
    assert arc_layer["trailing_edge_thickness"] == pytest.approx(blade.closure.thickness, rel=1e-9)
    assert arc_summary["profile_loss"] == pytest.approx(summary["profile_loss"], rel=0.02)
    # and mixes out at the closed section's exit angle (measured -59.712 against -59.719 deg), not the
    # arc's inviscid one (-59.591)
    assert arc_layer["exit_flow_angle_deg"] == pytest.approx(layer["exit_flow_angle_deg"], abs=0.03)
    assert abs(arc_summary["exit_flow_angle_deg"] - layer["exit_flow_angle_deg"]) > 0.1
