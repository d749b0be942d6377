"""The design session behind the live page: change, evaluate, undo, save, Euler jobs; no browser."""

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import fresh_case

from bladegen.analysis import analyse
from bladegen.app.case import load_case
from bladegen.app.live.state import MERGE_SECONDS, DesignError, DesignSession
from bladegen.app.run.pipeline import case_section, evaluate

EULER_SECONDS = 240.0
"""Bound on one coarse Euler solve in the background (some 10 s on an idle machine)."""


class Clock:
    """A clock the test moves by hand."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


@pytest.fixture
def a1(tmp_path):
    fresh_case("A1", tmp_path / "A1")
    return tmp_path / "A1"


@pytest.fixture
def session(a1):
    clock = Clock()
    session = DesignSession(a1, clock=clock)
    session.clock = clock
    yield session
    session.close()


def test_a_change_updates_the_design_and_every_view(session):
    before = session.evaluate()
    session.change("suction.start_angle", 5.5)
    after = session.evaluate()
    assert session.value("suction.start_angle") == 5.5 and session.modified
    assert session.design.case.blade.suction.start_angle == 5.5
    suction = (before.curvature["suction"], after.curvature["suction"])
    assert not np.allclose(suction[0].curvature, suction[1].curvature)
    assert np.array_equal(before.curvature["pressure"].curvature, after.curvature["pressure"].curvature)
    assert not np.allclose(before.flow.surfaces["suction"].mach, after.flow.surfaces["suction"].mach, equal_nan=True)
    assert [c.where for c in before.checks] != [c.where for c in after.checks]
    assert session.baseline_view().curvature["suction"].curvature.tolist() == suction[0].curvature.tolist()


def test_the_view_holds_the_cascade_the_checks_and_the_flagged_panel_mach(session):
    view = session.evaluate()
    assert len(view.cascade.blades) == 3
    pitch = session.design.section.pitch
    assert np.allclose(view.cascade.blades[2] - view.cascade.blades[1], [0.0, pitch])
    assert view.cascade.throat_node == 2 and view.cascade.throat_line.shape == (2, 2)
    radius = np.linalg.norm(view.cascade.throat_line[1] - view.cascade.throat_line[0])
    assert radius == pytest.approx(session.design.section.throat.radius, rel=1e-12)
    assert {c.name for c in view.checks} == _check_names(session)
    failed = [c for c in view.checks if not c.passed]
    assert failed and all(c.where for c in failed)  # A1 fails checks of the paper, each with its places
    flow = view.flow
    assert flow.solver == "panel" and not flow.within_range and flow.warnings
    assert all(not m.valid.all() and m.valid.any() for m in flow.surfaces.values())


def _check_names(session):
    return set(analyse(session.design.section).checks)


def test_the_panel_preview_is_the_pipeline_s_panel_solution(session):
    from bladegen.app.live.view import PREVIEW_LEVEL

    """Same points (the cache clusters exactly as the pipeline does), so the same numbers."""
    session.change("pressure.end_angle", -57.0)
    view = session.evaluate()
    solution = evaluate(session.design.case, "panel", PREVIEW_LEVEL).solution
    for name, surface in solution.surfaces.items():
        assert np.array_equal(view.flow.surfaces[name].x, surface.x)
        assert np.array_equal(view.flow.surfaces[name].mach, surface.mach_is, equal_nan=True)


@pytest.mark.parametrize("key, value, reason", [
    ("suction.start_angle", 95.0, "angles of an axial machine must lie strictly within"),
    ("suction.throat_node", 1.5, "expected an integer in 0..3"),
    ("suction.nodes[1][0]", 0.05, "node x must increase strictly"),
    ("cascade.throat_ratio", 0.99, "the blade cannot be built: no point on the throat circle"),
    ("cascade.lift_coefficient", "one", "expected a number"),
    ("suction.start_angel", 1.0, 'unknown key; did you mean "start_angle"?'),
    ("suction..start_angle", 1.0, "not a key path"),
])
def test_a_bad_value_is_refused_with_its_reason_and_changes_nothing(session, key, value, reason):
    text, data = session.text(), session.design.data
    with pytest.raises(DesignError, match=reason) as refused:
        session.change(key, value)
    assert refused.value.key == key
    assert session.text() == text and session.design.data == data and not session.can_undo


def test_undo_and_redo(session):
    session.change("suction.start_angle", 5.5)
    session.clock.now += MERGE_SECONDS + 0.1
    session.change("pressure.start_curvature", -1.3)
    assert session.undo() == "pressure.start_curvature"
    assert session.value("pressure.start_curvature") == -1.29 and session.value("suction.start_angle") == 5.5
    assert session.undo() == "suction.start_angle"
    assert session.value("suction.start_angle") == 4.8 and not session.modified and session.undo() is None
    assert session.redo() == "suction.start_angle" and session.value("suction.start_angle") == 5.5
    session.change("suction.end_angle", -64.0)
    assert not session.can_redo and session.redo() is None


def test_a_dragged_slider_is_one_undo_step(session):
    for step, value in enumerate((4.9, 5.0, 5.1, 5.2)):
        session.clock.now = 0.1 * step
        session.change("suction.start_angle", value)
    session.clock.now += MERGE_SECONDS + 0.1
    session.change("suction.start_angle", 6.0)
    assert session.undo() == "suction.start_angle" and session.value("suction.start_angle") == 5.2
    assert session.undo() == "suction.start_angle" and session.value("suction.start_angle") == 4.8
    assert not session.can_undo


def test_undo_of_a_key_the_file_did_not_hold_restores_the_file(tmp_path):
    case = tmp_path / "A1"
    fresh_case("A1", case)
    text = (case / "case.toml").read_text()
    flow = text.index("[flow]")
    text = text[:flow] + text[text.index("[mesh]"):]
    (case / "case.toml").write_text(text)
    session = DesignSession(case)
    session.change("flow.exit_mach", 0.6)
    assert session.design.case.flow.exit_mach == 0.6 and "[flow]\nexit_mach = 0.6" in session.text()
    session.undo()
    assert session.text() == text and not session.modified


def test_save_round_trip_keeps_comments_and_reloads_to_the_same_blade(session, a1):
    original = (a1 / "case.toml").read_text()
    session.change("suction.start_angle", 5.5)
    session.change("pressure.nodes[1]", [0.46, -0.25])
    assert session.save() == a1 / "case.toml"
    saved = (a1 / "case.toml").read_text()
    comments = [line for line in original.splitlines() if "#" in line]
    assert all(line.split("#", 1)[1] in saved for line in comments)
    assert len(saved.splitlines()) == len(original.splitlines())
    reloaded = case_section(load_case(a1))
    for mine, theirs in zip(session.design.section.surfaces(), reloaded.surfaces()):
        assert np.array_equal(mine.nodes, theirs.nodes)
        tau = mine.sample_parameters(50)
        assert np.array_equal(mine.point(tau), theirs.point(tau))
    assert not session.modified and session.baseline is session.design
    assert sorted(p.name for p in a1.iterdir()) == ["case.toml"]


def test_save_as_writes_a_new_case_and_goes_on_there(session, a1, tmp_path):
    session.change("suction.end_angle", -64.5)
    target = tmp_path / "A1_steeper"
    assert session.save_as(target) == target / "case.toml"
    assert load_case(target).blade.suction.end_angle == -64.5
    assert load_case(a1).blade.suction.end_angle == -65.0
    assert session.directory == target.resolve() and not session.modified
    with pytest.raises(DesignError, match="exists: choose a directory without a case file"):
        session.save_as(a1)


def test_a_coordinate_case_opens_and_saves_as_with_its_file(tmp_path):
    fresh_case("A2_coordinates", tmp_path / "coordinates")
    session = DesignSession(tmp_path / "coordinates")
    assert session.kind == "coordinates"
    assert not any(c.key.startswith(("suction", "pressure", "leading_edge")) for c in session.controls())
    view = session.evaluate()
    assert view.cascade.nodes == {} and view.flow is not None
    assert {c.name for c in view.checks} == {"flow_width_monotonic_decreasing", "surfaces_do_not_cross"}
    session.change("cascade.pitch", 1.2)
    session.save_as(tmp_path / "copy")
    assert sorted(p.name for p in (tmp_path / "copy").iterdir()) == ["blade.dat", "case.toml"]
    assert load_case(tmp_path / "copy").blade.pitch == 1.2


def wait_for(session, done, seconds=EULER_SECONDS):
    start = time.monotonic()
    while time.monotonic() - start < seconds:
        status = session.euler.poll()
        if done(status):
            return status
        time.sleep(0.2)
    session.close()
    raise AssertionError(f"no result within {seconds:.0f} s: {status}")


@pytest.mark.slow
def test_euler_runs_in_the_background_reports_progress_and_is_reused(session):
    status = session.run_euler("coarse")
    assert status.running
    seen = []
    status = wait_for(session, lambda s: seen.append(s) or not (s.running or s.drawing))
    assert status.state == "done", status
    iterations = [s.iteration for s in seen if s.iteration is not None]
    assert iterations and iterations == sorted(iterations)  # the solver's iterations, as data, in order
    assert all(isinstance(s.residual, float) and 0 < s.residual <= 1 for s in seen if s.iteration)
    result = session.euler_result("coarse")
    assert result.summary.solver == "euler" and result.summary.cells > 0
    assert result.contours_png.startswith(b"\x89PNG")
    assert set(result.surfaces) == {"suction", "pressure"}
    assert session.run_euler("coarse").state == "done"  # the same design: no new solve
    session.change("suction.start_angle", 5.5)
    assert session.euler_result("coarse") is None
    session.undo()
    assert session.euler_result("coarse") is result


@pytest.mark.slow
def test_the_warm_worker_solves_again_on_the_mesh_it_has(session):
    """A second solve goes to the same worker process; a change of the exit Mach number meshes
    the same passage, so the mesh is reused (the stage says so)."""
    status = session.run_euler("coarse")
    process = session.euler.process
    status = wait_for(session, lambda s: not (s.running or s.drawing))
    first = session.euler_result("coarse")
    session.change("flow.exit_mach", 0.7)
    stages = []
    status = session.run_euler("coarse")
    status = wait_for(session, lambda s: stages.append(s.stage) or not (s.running or s.drawing))
    assert status.state == "done" and session.euler.process is process  # the same, warm, worker
    assert "mesh reused, setting up the solver" in stages and "meshing" not in stages
    second = session.euler_result("coarse")
    assert second.summary.cells == first.summary.cells
    assert second.summary.exit_mach == pytest.approx(0.7, abs=0.01) and first.summary.exit_mach > 0.75
    print(f"Euler, coarse, answers after {status.elapsed:.1f} s (worker CPU {second.cpu_s:.1f} s)")


def test_a_running_euler_solve_is_cancelled(session):
    session.run_euler("medium")
    process = session.euler.process
    status = session.euler.cancel()
    assert status.state == "cancelled" and not process.is_alive()
    assert session.euler_result("medium") is None
    assert session.euler.process is not process and session.euler.process.is_alive()  # a fresh worker, warming
    session.close()
    assert session.euler.process is None


@pytest.mark.slow
def test_a_solve_cancelled_then_the_page_closed_leaks_no_semaphore(a1):
    """The worker's solver makes a tqdm bar (disabled); tqdm's default lock is a multiprocessing
    semaphore that a terminated worker never unlinks, and the resource tracker warns of it at the
    server's exit. The worker uses a thread lock instead: nothing is left to warn about."""
    code = f"""
import subprocess
import sys
import time
from pathlib import Path
from bladegen.app.live.state import DesignSession
session = DesignSession({str(a1)!r})
status = session.run_euler("medium")
deadline = time.monotonic() + {EULER_SECONDS}
while status.running and status.iteration is None and time.monotonic() < deadline:
    time.sleep(0.05)
    status = session.euler.poll()
assert status.iteration is not None, status
session.euler.cancel()
session.close()
"""
    repo = str(Path(__file__).resolve().parents[3])
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=2 * EULER_SECONDS,
                          cwd=repo, env={**os.environ, "PYTHONPATH": repo})
    assert done.returncode == 0, done.stderr
    assert "leaked semaphore" not in done.stderr, done.stderr
