"""Every input a user brings (issue 10): each gets its right answer or one clear message.

Flow answers are compared on the coarse mesh: the same blade in three units must give the same
surface Mach number to the solver's round-off (the sections are equal to the last bit, so the
meshes are too); a mirrored cascade gives the mirrored answer to the difference of two meshes of
mirrored geometry (gmsh is not symmetric), bounded like the coordinate round trip, 0.01 in Mach.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from helpers import CASES, fresh_case
from helpers.blades import A2_PITCH, a2_points, naca_four_digit, write_coordinate_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_INTERRUPTED, EXIT_OK, main
from bladegen.app.run.pipeline import evaluate
from meshing.errors import MeshingError
from meshing.quality import MeshQuality, check_quality


def copy_case(tmp_path, name, new_name=None):
    target = tmp_path / (new_name or name)
    fresh_case(name, target)
    return target


def edit(case_dir, old, new):
    path = case_dir / "case.toml"
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return case_dir


def error_of(capsys, *argv) -> str:
    assert main(list(argv)) == EXIT_INPUT
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


# --------------------------------------------------------------------------- blade files


@pytest.mark.slow
def test_any_length_unit_gives_the_same_flow(tmp_path):
    points = a2_points()
    answers = {}
    for name, scale in (("chords", 1.0), ("metres", 0.01), ("millimetres", 10.0)):
        case = load_case(write_coordinate_case(tmp_path / name, points * scale, A2_PITCH * scale))
        answers[name] = evaluate(case, "euler", "coarse").solution
    reference = answers["chords"]
    assert reference.summary.converged
    for name in ("metres", "millimetres"):
        solution = answers[name]
        assert solution.summary.cells == reference.summary.cells
        for surface in ("suction", "pressure"):
            assert np.abs(solution.surfaces[surface].mach_is - reference.surfaces[surface].mach_is).max() < 1e-10
        assert solution.summary.exit_flow_angle_deg == pytest.approx(reference.summary.exit_flow_angle_deg, abs=1e-9)


@pytest.mark.slow
def test_a_blunt_trailing_edge_converges_with_the_defaults(tmp_path):
    points = a2_points()
    case = load_case(write_coordinate_case(tmp_path / "blunt", points[points[:, 0] < 0.97], A2_PITCH))
    run = evaluate(case, "euler", "coarse")
    assert run.section.closure.kind == "blunt" and run.section.closure_automatic
    s = run.solution.summary
    assert s.converged and abs(s.mass_flow_error) < 1e-6 and s.loss < 5e-3


@pytest.mark.slow
def test_a_mirrored_cascade_gives_the_mirrored_answer(tmp_path):
    points = a2_points()
    mirrored = points[::-1] * [1.0, -1.0]  # y -> -y, then Selig order again
    cases = {"as_given": write_coordinate_case(tmp_path / "a", points, A2_PITCH, exit_angle=-60.0),
             "mirrored": write_coordinate_case(tmp_path / "m", mirrored, A2_PITCH, exit_angle=60.0)}
    for solver in ("panel", "euler"):
        a, m = (evaluate(load_case(cases[k]), solver, "coarse").solution for k in ("as_given", "mirrored"))
        assert m.summary.converged
        assert m.summary.exit_flow_angle_deg == pytest.approx(-a.summary.exit_flow_angle_deg,
                                                              abs=1e-9 if solver == "panel" else 0.05)
        for surface in ("suction", "pressure"):
            fa, fm = a.surfaces[surface], m.surfaces[surface]
            assert np.allclose(fm.y, -np.interp(fm.s, fa.s, fa.y), atol=1e-3)  # the same surface, mirrored
            inside = (fa.x > 0.05) & (fa.x < 0.95)
            difference = np.abs(np.interp(fa.s, fm.s, fm.mach_is) - fa.mach_is)[inside]
            assert np.nanmax(difference) < (1e-9 if solver == "panel" else 0.01), (solver, surface)


@pytest.mark.slow
def test_a_symmetric_section_at_incidence_solves(tmp_path):
    """NACA 0012 at -2 deg: turning follows the incidence (counter-clockwise), every solver solves.
    At exit Mach 0.5: with no acceleration through the cascade, 0.8 would be transonic over the
    whole section."""
    case = load_case(write_coordinate_case(tmp_path / "naca", naca_four_digit(), 1.0, inlet_angle=-2.0,
                                           exit_angle=None, tables="[flow]\nexit_mach = 0.5\n"))
    for solver in ("panel", "euler"):
        run = evaluate(case, solver, "coarse")
        assert run.section.turning == "counter-clockwise" and not run.section.suction_is_upper
        assert run.solution.summary.converged, solver
        assert -2.0 < run.solution.summary.exit_flow_angle_deg < 0.5, solver


@pytest.mark.parametrize("surface, value, fragment", [
    ("pressure", "1e12", "[pressure] start_curvature = 1000000000000.0: out of range"),
    ("suction", "1e12", "[suction] start_curvature = 1000000000000.0: out of range"),
    ("pressure", "-14.7", "[pressure] start_angle = -16.4891, start_curvature = -14.7"),
])
def test_extreme_start_curvatures(tmp_path, capsys, surface, value, fragment):
    case = copy_case(tmp_path, "A2")
    text = (case / "case.toml").read_text()
    start = text.index(f"[{surface}]")
    line = next(line for line in text[start:].splitlines() if line.startswith("start_curvature"))
    (case / "case.toml").write_text(text[:start] + text[start:].replace(line, f"start_curvature = {value}", 1))
    assert fragment in error_of(capsys, "check", str(case))


def test_a_throat_node_past_the_trailing_edge_is_refused(tmp_path, capsys):
    case = edit(copy_case(tmp_path, "A2"), "stagger = -45.0", "stagger = 1e-12")
    err = error_of(capsys, "design", str(case))
    assert "throat node P3 lands at" in err and "node x must increase" in err
    assert not (case / "output").exists()


def test_one_node_per_surface(tmp_path, capsys):
    case = edit(copy_case(tmp_path, "A1"), "nodes = [[0.1, 0.07], [0.2856, 0.02], [0.5617, -0.2211]]",
                "nodes = [[0.1, 0.07]]")
    text = (case / "case.toml").read_text()
    (case / "case.toml").write_text(text.replace("throat_node = 3", "throat_node = 1").split("[search.suction]")[0]
                                    + "[flow]" + text.split("[flow]")[1])
    assert "throat_node = 1: expected 0 (no throat node) or an interior node none with one listed node" \
        in error_of(capsys, "check", str(case))


def test_a_byte_order_mark_is_allowed(tmp_path):
    case = copy_case(tmp_path, "A1")
    (case / "case.toml").write_bytes(b"\xef\xbb\xbf" + (case / "case.toml").read_bytes())
    assert load_case(case).name == "A1"


@pytest.mark.parametrize("key, value", [("upstream", "1e-12"), ("downstream", "1e12")])
def test_domain_lengths_have_ranges(tmp_path, capsys, key, value):
    case = copy_case(tmp_path, "A1")
    default = {"upstream": "upstream = 1.0", "downstream": "downstream = 1.5"}[key]
    edit(case, default, f"{key} = {value}")
    assert f"[mesh] {key} = " in error_of(capsys, "mesh", str(case)) and not (case / "output" / "mesh.msh").exists()


def test_a_degenerate_mesh_is_an_error():
    bad = MeshQuality(n_nodes=3, n_cells=1, n_triangles=1, n_quads=0, min_angle_deg=0.01, max_angle_deg=179.9,
                      max_aspect_ratio=2e8, max_size_ratio=1.0, min_cell_area=1e-20, n_periodic_pairs=0, time_s=0.0)
    with pytest.raises(MeshingError, match="corner angle of 0.01 deg, below the floor 10 deg"):
        check_quality(bad)
    with pytest.raises(MeshingError, match="aspect ratio 2e\\+08, above the floor 20"):
        check_quality(dataclasses.replace(bad, min_angle_deg=30.0))


def test_a_huge_search_grid_is_refused_before_it_is_built(tmp_path, capsys):
    case = edit(copy_case(tmp_path, "A1"), "y1 = [0.066, 0.068, 0.07, 0.072, 0.074]",
                "y1 = {min = 0.06, max = 0.08, count = 1000000000000}")
    assert "count = 1000000000000: out of range" in error_of(capsys, "search", str(case))
    case = edit(case, "y1 = {min = 0.06, max = 0.08, count = 1000000000000}", "y1 = {min = 0.06, max = 0.08, count = 100000}")
    assert "parameter sets; at most 1,000,000" in error_of(capsys, "search", str(case))


@pytest.mark.slow
def test_search_records_unbuildable_sets_and_goes_on(tmp_path):
    case = edit(copy_case(tmp_path, "A1"), "start_curvature = [-1.69, -1.49, -1.29, -1.09, -0.89]",
                "start_curvature = [-14.7, -1.29]")
    assert main(["--quiet", "search", str(case), "--surface", "pressure"]) == EXIT_OK
    summary = json.loads((case / "output" / "search_pressure.json").read_text())
    assert summary["passed_each_check"]["spline_built"] < summary["sets"]  # the -14.7 sets were not built
    assert all(row["start_curvature"] == -1.29 for row in summary["best"])


# --------------------------------------------------------------------------- outputs


@pytest.mark.slow
def test_out_is_a_root_for_every_command(tmp_path):
    root = tmp_path / "out"
    for command in (["design"], ["mesh", "--level", "coarse"], ["solve", "--solver", "panel", "--level", "coarse"]):
        assert main(["--quiet", command[0], str(CASES / "A1"), "--out", str(root), *command[1:]]) == EXIT_OK
    assert sorted(p.name for p in root.iterdir()) == ["A1"]
    assert {"geometry.json", "mesh.msh", "surface.csv"} <= {p.name for p in (root / "A1").iterdir()}


@pytest.mark.slow
def test_a_case_name_is_never_a_path(tmp_path):
    escaped = edit(copy_case(tmp_path, "A1", "first"), 'name = "A1"', 'name = "../escaped"')
    twin = edit(copy_case(tmp_path, "A2", "second"), 'name = "A2"', 'name = "../escaped"')
    root = tmp_path / "runs" / "out"
    assert main(["--quiet", "run", str(escaped), str(twin), "--solver", "panel", "--level", "coarse",
                 "--out", str(root)]) == EXIT_OK
    assert sorted(p.name for p in root.iterdir() if p.is_dir()) == ["first", "second"]
    assert not (tmp_path / "runs" / "escaped").exists()
    rows = json.loads((root / "compare.json").read_text())["cases"]
    assert [r["case"] for r in rows] == ["../escaped (first)", "../escaped (second)"]  # told apart


def test_two_case_directories_of_one_name_are_refused_together(tmp_path, capsys):
    a = copy_case(tmp_path / "x", "A1")
    b = copy_case(tmp_path / "y", "A1")
    err = error_of(capsys, "run", str(a), str(b), "--solver", "panel", "--out", str(tmp_path / "out"))
    assert "would both write to" in err


def test_out_that_cannot_be_written(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    assert "cannot write the outputs there" in error_of(capsys, "design", str(CASES / "A1"), "--out", str(blocker / "x"))
    (tmp_path / "root").mkdir()
    (tmp_path / "root" / "A1").write_text("a file where the case folder would go")
    assert "it is a file" in error_of(capsys, "design", str(CASES / "A1"), "--out", str(tmp_path / "root"))


def test_run_validates_every_case_before_solving_the_first(tmp_path, capsys):
    good = copy_case(tmp_path, "A1")
    bad = edit(copy_case(tmp_path, "A2"), "throat_ratio = 0.5", "throat_ratio = 0.99")
    error_of(capsys, "run", str(good), str(bad), "--solver", "panel", "--level", "coarse")
    assert not (good / "output").exists()


def test_panel_results_outside_the_method_are_said_on_the_console(tmp_path, capsys):
    assert main(["run", str(CASES / "A2"), "--solver", "panel", "--level", "coarse", "--out", str(tmp_path)]) == EXIT_OK
    captured = capsys.readouterr()
    assert "warning: A2: suction surface: Karman-Tsien estimate outside its range" in captured.err
    assert "partly outside the method's range" in captured.out


@pytest.mark.slow
def test_stale_outputs_are_refused_and_another_solver_replaces_the_files(tmp_path, capsys):
    case, other = copy_case(tmp_path, "A1"), copy_case(tmp_path, "A2")
    assert main(["--quiet", "solve", str(other), "--solver", "panel", "--level", "coarse"]) == EXIT_OK
    assert main(["--quiet", "solve", str(case), "--solver", "euler", "--level", "coarse"]) == EXIT_OK
    out = case / "output"
    assert (out / "flow.vtu").exists() and (out / "mach_contours.png").exists()
    assert main(["--quiet", "solve", str(case), "--solver", "panel", "--level", "coarse"]) == EXIT_OK
    assert not (out / "flow.vtu").exists() and not (out / "mach_contours.png").exists()
    assert main(["--quiet", "report", str(case)]) == EXIT_OK
    edit(case, "end_angle = -65.0", "end_angle = -64.5")
    assert "out of date" in error_of(capsys, "report", str(case))
    assert "out of date" in error_of(capsys, "compare", str(case), str(other))


@pytest.mark.parametrize("damage", ["truncated csv", "broken json"])
def test_damaged_outputs_are_refused(tmp_path, capsys, damage):
    case, other = copy_case(tmp_path, "A1"), copy_case(tmp_path, "A2")
    for solved in (case, other):
        assert main(["--quiet", "solve", str(solved), "--solver", "panel", "--level", "coarse"]) == EXIT_OK
    if damage == "truncated csv":
        text = (case / "output" / "surface.csv").read_text()
        (case / "output" / "surface.csv").write_text(text[: len(text) // 2].rsplit(",", 1)[0])
        assert "damaged or incomplete" in error_of(capsys, "compare", str(case), str(other))
    else:
        (case / "output" / "summary.json").write_text('{"solver": "pan')
        assert "summary.json: missing, or damaged or incomplete" in error_of(capsys, "report", str(case))


def test_report_with_an_out_root_that_holds_nothing(tmp_path, capsys):
    assert "no outputs yet" in error_of(capsys, "report", str(CASES / "A1"), "--out", str(tmp_path / "new"))


def test_search_on_a_coordinate_case_says_why_not(capsys):
    assert "nothing to search" in error_of(capsys, "search", str(CASES / "A2_coordinates"))


BLOCKED_SOLVE = """
import sys, threading
from pathlib import Path
import bladegen.app.run.pipeline as pipeline
from bladegen.app.cli import main

def solve(*args, **kwargs):
    Path(sys.argv[1]).touch()  # the solve stage has started, after the design and the mesh stages
    threading.Event().wait()   # and runs until a signal ends it
    raise AssertionError("the wait ended without a signal")

pipeline.solve = solve
sys.exit(main(sys.argv[2:]))
"""


@pytest.mark.slow
def test_sigterm_leaves_no_staging_folder(tmp_path):
    """SIGTERM during the solve stage: exit 130, nothing half-written. The child's solve blocks
    until the signal (BLOCKED_SOLVE), so a fast solve cannot finish before it arrives."""
    case, started = copy_case(tmp_path, "A2"), tmp_path / "solve_started"
    proc = subprocess.Popen([sys.executable, "-c", BLOCKED_SOLVE, str(started), "--quiet", "run", str(case),
                             "--level", "coarse"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not started.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert started.exists(), f"the solve stage never started: {proc.poll()=}"
    assert (case / "output" / "passage_mesh.npz").exists()  # the mesh stage's outputs are in place
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == EXIT_INTERRUPTED, err
    assert "interrupted" in err
    assert not [p for p in (case / "output").iterdir() if p.name.startswith(".staging")]
    assert not (case / "output" / "surface.csv").exists()
    assert (case / "output" / "passage_mesh.npz").exists()  # the earlier outputs are left as they were


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into any directory")
def test_an_unwritable_out(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    assert "cannot write the outputs there" in error_of(capsys, "design", str(CASES / "A1"), "--out", str(locked))
