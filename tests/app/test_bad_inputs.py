"""The bad inputs of issue 23, each kept to its clear message or its right answer.

Every case runs through the command line (``main``) as a user would, with the panel method and
the coarse level where a flow is solved, so the suite stays fast. A clear message is one line on
stderr, exit code 2, no traceback, naming the field and the value. The live server's addresses
and Host checks are in tests/app/live (test_live_cli.py, test_live_hosts.py), the panel method's
refused trailing-edge speed under [viscous] in test_viscous.py and test_pipeline_viscous.py.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import CASES, fresh_case
from helpers.blades import A2_PITCH, a2_points, write_coordinate_case

from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main

ROOT = Path(__file__).resolve().parents[2]
PANEL = ("--solver", "panel", "--level", "coarse", "--no-plots")


def case_copy(tmp_path: Path, name: str = "A1", replace: tuple[tuple[str, str], ...] = (), append: str = "",
              target: str | None = None) -> Path:
    """cases/<name> in tmp_path with text replaced (each ``old`` must occur) and ``append`` added."""
    directory = fresh_case(name, tmp_path / (target or name))
    path = directory / "case.toml"
    text = path.read_text()
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new, 1)
    path.write_text(text + append)
    return directory


def clear_error(capsys, *argv) -> str:
    """The one-line message of a command that must refuse its input (exit 2)."""
    capsys.readouterr()
    status = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert status == EXIT_INPUT, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


# --------------------------------------------------------------------------- blades without a passage

def flat_plate(tmp_path):
    x = np.linspace(0.0, 1.0, 41)
    points = np.vstack([np.column_stack([x[::-1], 0.0 * x]), np.column_stack([x[1:], 0.0 * x[1:]])])
    return write_coordinate_case(tmp_path / "plate", points, 1.0)


BLADES = {
    # item 4: the panel method solved A1 with crossing surfaces without a word
    "crossing surfaces": (lambda t: case_copy(t, replace=(("start_angle = 4.8 ", "start_angle = 89.99 "),)),
                          "the blade's suction and pressure surfaces cross (2 crossings, x = 0.000..0.106"),
    # traceback: brentq NaN in bladegen.points (no curvature at all)
    "flat plate": (flat_plate, "the blade encloses no area (a flat plate or a line)"),
    # a file in mm with the pitch in chords: blades ten times the pitch, solved (exit angle +70)
    "pitch in another unit": (lambda t: write_coordinate_case(t / "mm", a2_points() * 10.0, A2_PITCH),
                              "the blade overlaps its neighbour one pitch above"),
}


@pytest.mark.parametrize("name", BLADES)
@pytest.mark.parametrize("solver", ["panel", "euler"])
def test_a_blade_without_a_passage_is_refused_before_the_flow(tmp_path, capsys, name, solver):
    make, message = BLADES[name]
    case = make(tmp_path)
    err = clear_error(capsys, "solve", case, "--solver", solver, "--level", "coarse", "--no-plots")
    assert message in err
    assert not (case / "output" / "summary.json").exists()


def test_crossing_surfaces_still_fail_check_with_exit_4(tmp_path, capsys):
    case = BLADES["crossing surfaces"][0](tmp_path)
    assert main(["check", str(case)]) == 4
    assert "FAIL  surfaces do not cross" in capsys.readouterr().out


def test_two_trailing_edge_points_are_refused(tmp_path, capsys):
    """Item 5: a 0.5-chord gap at the trailing edge passed `check` and solved."""
    case = case_copy(tmp_path, replace=(("throat_node = 3\n", "throat_node = 3\ntrailing_edge = [1.0, -0.5]\n"),))
    err = clear_error(capsys, "check", case)
    assert "[suction] trailing_edge = [1, -0.5], [pressure] trailing_edge = [1, -1]: the surfaces end 0.5 b apart, " \
           "an open blade" in err


def test_the_same_trailing_edge_point_given_twice_is_accepted(tmp_path, capsys):
    case = case_copy(tmp_path, replace=(("throat_node = 3\n", "throat_node = 3\ntrailing_edge = [1.0, -1.0]\n"),
                                        ("start_curvature = -1.29 ", "trailing_edge = [1.0, -1.0]\nstart_curvature = -1.29 ")))
    def verdicts(directory):
        capsys.readouterr()
        status = main(["check", str(directory)])
        lines = capsys.readouterr().out.splitlines()
        return status, [line for line in lines if "perpendicularity error" not in line][1:]  # round-off 1e-14

    assert verdicts(case) == verdicts(CASES / "A1")


@pytest.mark.parametrize("points", [20, 30, 60, 69])
def test_surface_points_below_what_the_clustering_can_space_are_refused(tmp_path, capsys, points):
    """20, 30 and 60 were inside the documented 20..4000 and raised in brentq (coarse: 10..30 points
    per surface, fewer than the spacing limits allow: bladegen.points.fewest_points, 35)."""
    case = case_copy(tmp_path, replace=(("surface_points = 200", f"surface_points = {points}"),))
    err = clear_error(capsys, "check", case)
    assert f"[mesh] surface_points = {points}: out of range; expected an integer in 70..4000" in err


def test_the_fewest_surface_points_solve_on_the_coarse_level(tmp_path):
    case = case_copy(tmp_path, replace=(("surface_points = 200", "surface_points = 70"),))
    assert main(["--quiet", "solve", str(case), *PANEL]) == EXIT_OK


# --------------------------------------------------------------------------- options

@pytest.mark.parametrize("argv", [["design", "CASE", "--out", ""], ["run", "CASE", "--out", " "],
                                  ["compare", "CASE", "CASE", "--out", ""], ["fit", "CASE", "--out", ""]])
def test_an_empty_out_is_refused(capsys, argv):
    """Item 10: --out "" wrote into the current directory."""
    with pytest.raises(SystemExit) as stop:
        main([str(CASES / "A1") if a == "CASE" else a for a in argv])
    assert stop.value.code == EXIT_INPUT
    assert "argument --out: " in capsys.readouterr().err


def test_a_table_that_takes_no_keys_says_so(tmp_path, capsys):
    case = case_copy(tmp_path, append="\n[solver.panel]\npanels = 5\n")
    assert "[solver.panel] panels = 5: unknown key (this table takes no keys)" in clear_error(capsys, "check", case)


def test_an_optimise_target_without_its_term_is_refused(tmp_path, capsys):
    """Item 8: [optimise] target was ignored when the objective had no target weight."""
    text = (CASES / "A1" / "case.toml").read_text()
    assert "[optimise]" in text and "\ntarget" not in text
    case = case_copy(tmp_path, replace=(("[optimise]\n", '[optimise]\ntarget = "target.csv"\n'),))
    err = clear_error(capsys, "check", case)
    assert '[optimise] target = "target.csv": the objective has no target term' in err


# --------------------------------------------------------------------------- sweeps and clusters

@pytest.fixture
def sweep_extras():
    pytest.importorskip("distributed", reason="the optimise extra (dask) is not installed")
    pytest.importorskip("pyarrow", reason="the optimise extra (pyarrow) is not installed")


@pytest.mark.parametrize("vary, message", [
    (["flow.exit_mach=0.6:0.8:1000000"], "1,000,000 points; at most 10,000 in one sweep"),
    (["flow.exit_mach=0.6:0.8:200", "suction.start_angle=4:5:200"], "40,000 points; at most 10,000"),
    (["flow.exit_mach=0.6:0.8:3", "flow.exit_mach=0.5:0.7:2"], "--vary flow.exit_mach is given more than once"),
])
def test_sweeps_that_cannot_be_meant_are_refused(tmp_path, capsys, sweep_extras, vary, message):
    """A hang (no cap), and a repeated key that silently dropped the first."""
    argv = [a for v in vary for a in ("--vary", v)]
    assert message in clear_error(capsys, "sweep", CASES / "A1", *argv, "--workers", "0", "--out", tmp_path)


def test_a_sweep_table_of_too_many_points_is_refused_by_every_command(tmp_path, capsys):
    case = case_copy(tmp_path, append='\n[sweep.vary]\n"flow.exit_mach" = [0.6, 0.8, 20000]\n')
    assert "20,000 points; at most 10,000 in one sweep" in clear_error(capsys, "check", case)


def test_a_smaller_sweep_removes_the_points_of_the_larger_one(tmp_path, sweep_extras):
    """Item 8: stale sweep/points/NNNN folders stayed after a smaller sweep."""
    for count in (3, 2):
        assert main(["--quiet", "sweep", str(CASES / "A1"), "--vary", f"flow.exit_mach=0.5:0.6:{count}",
                     "--solver", "panel", "--level", "coarse", "--no-plots", "--workers", "0",
                     "--out", str(tmp_path)]) == EXIT_OK
    points = tmp_path / "A1" / "sweep" / "points"
    assert sorted(p.name for p in points.iterdir()) == ["0000", "0001"]
    lines = (tmp_path / "A1" / "sweep" / "sweep.csv").read_text().splitlines()
    assert len(lines) == 3


def test_a_second_sweep_into_the_same_folder_is_refused_while_the_first_runs(tmp_path, capsys, sweep_extras):
    """Item 8: two concurrent sweeps in one folder removed and overwrote each other's points. A
    first sweep (here a process holding its lock, as run_sweep does) keeps the folder; once it
    ends, even killed, the next sweep runs."""
    root = tmp_path / "A1" / "sweep"
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time\n"
                               "from pathlib import Path\n"
                               "from bladegen.app.studies.sweep import sweep_lock\n"
                               f"with sweep_lock(Path({str(root)!r})):\n"
                               "    print('held', flush=True)\n"
                               "    time.sleep(120)\n"], stdout=subprocess.PIPE, text=True,
                              env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        assert holder.stdout.readline().strip() == "held"
        argv = ["sweep", CASES / "A1", "--vary", "flow.exit_mach=0.5:0.6:2", *PANEL, "--workers", "0",
                "--out", tmp_path]
        err = clear_error(capsys, *argv)
        assert f"another sweep (process {holder.pid}, started " in err and "give this one its own --out" in err
        assert not (root / "points").exists()
    finally:
        holder.kill()
        holder.wait()
    assert main(["--quiet", *map(str, argv)]) == EXIT_OK
    assert sorted(p.name for p in (root / "points").iterdir()) == ["0000", "0001"]


class JunkServer:
    """A loopback TCP server that answers every connection with HTTP, not Dask's protocol."""

    def __init__(self):
        self.socket = socket.create_server(("127.0.0.1", 0))
        self.socket.settimeout(0.2)
        self.port = self.socket.getsockname()[1]
        self.running = True
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self):
        deadline = time.monotonic() + 60.0
        while self.running and time.monotonic() < deadline:
            try:
                connection, _ = self.socket.accept()
            except OSError:
                continue
            with connection:
                connection.sendall(b"HTTP/1.1 200 OK\r\nContent-Length: 2\r\n\r\nhi" * 8)
                time.sleep(0.2)

    def close(self):
        self.running = False
        self.thread.join(5.0)
        self.socket.close()


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.mark.parametrize("address, message", [
    ("garbage", "--scheduler garbage: expected a Dask scheduler's address, e.g. tcp://host:8786"),
    ("http://127.0.0.1:8786", "expected a Dask scheduler's address"),
    ("tcp://127.0.0.1:99999", "(the port is 1..65535)"),
    ("tcp://127.0.0.1:FREE", "cannot reach a Dask scheduler there (Connection refused)"),
    ("tcp://127.0.0.1:JUNK", "something answers there, but not a Dask scheduler"),
])
def test_a_scheduler_address_that_is_not_one_fails_at_once(tmp_path, capsys, sweep_extras, address, message):
    """Tracebacks (ValueError, a 3 EiB allocation) and a 30 s wait for a port where nothing listens."""
    junk = JunkServer() if "JUNK" in address else None
    try:
        address = address.replace("FREE", str(free_port())).replace("JUNK", str(junk.port) if junk else "")
        start = time.monotonic()
        err = clear_error(capsys, "sweep", CASES / "A1", "--vary", "flow.exit_mach=0.5:0.6:2", "--scheduler", address,
                          "--out", tmp_path)
        assert time.monotonic() - start < 8.0
    finally:
        if junk:
            junk.close()
    assert message in err


@pytest.mark.slow
def test_ctrl_c_of_a_sweep_on_local_workers_ends_it_quietly(tmp_path, sweep_extras):
    """Tracebacks: Ctrl-C of a `--workers 2` sweep (SIGINT to the terminal's whole process group,
    the Dask workers included) printed each worker's KeyboardInterrupt traceback and the
    cluster's teardown notes. Now one line, exit 130, and the points finished so far are kept."""
    command = [sys.executable, "-c", "import sys; from bladegen.app.cli import main; sys.exit(main())", "sweep",
               str(CASES / "A1"), "--vary", "flow.exit_mach=0.5:0.7:400", *PANEL, "--workers", "2",
               "--out", str(tmp_path)]
    run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        while (line := run.stdout.readline()) and "s per point per worker" not in line:
            pass
        assert line, "the sweep ended before its estimate"
        os.killpg(run.pid, signal.SIGINT)  # as the terminal's Ctrl-C does
        _, err = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
            run.wait()
    assert run.returncode == 130, err
    assert err == "bladegen: error: interrupted; earlier outputs are left as they were\n", err
    assert len(list((tmp_path / "A1" / "sweep" / "points").glob("*/point.json"))) >= 4


def test_more_local_workers_than_cores_can_serve_are_refused(tmp_path, capsys, sweep_extras):
    err = clear_error(capsys, "sweep", CASES / "A1", "--vary", "flow.exit_mach=0.5:0.6:2", "--workers", "1000",
                      "--out", tmp_path)
    assert "--workers 1000: at most" in err and "per core" in err


# --------------------------------------------------------------------------- damaged outputs

@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """A1 and A2 solved by the panel method into one root; each test damages a copy."""
    root = tmp_path_factory.mktemp("solved")
    for name in ("A1", "A2"):
        fresh_case(name, root / name)
    assert main(["--quiet", "run", str(root / "A1"), str(root / "A2"), *PANEL]) == EXIT_OK
    return root


@pytest.fixture
def damaged(solved, tmp_path):
    import shutil

    shutil.copytree(solved, tmp_path / "cases")
    return tmp_path / "cases"


DAMAGE = {"empty object": "{}", "a list": "[1, 2, 3]", "truncated": '{"solver": "pan'}


@pytest.mark.parametrize("content", DAMAGE.values(), ids=DAMAGE.keys())
@pytest.mark.parametrize("name", ["summary.json", "geometry.json"])
def test_a_damaged_output_is_refused_by_report_and_compare_and_rewritten_by_solve(damaged, capsys, content, name):
    out = damaged / "A1" / "output"
    (out / name).write_text(content)
    for argv in (["report", damaged / "A1"], ["compare", damaged / "A1", damaged / "A2", "--out", damaged / "cmp"]):
        assert f"{out}: {name}: missing, or damaged or incomplete; run `bladegen run" in clear_error(capsys, *argv)
    assert main(["--quiet", "solve", str(damaged / "A1"), *PANEL]) == EXIT_OK
    data = json.loads((out / name).read_text())
    assert isinstance(data, dict) and ("solver" in data if name == "summary.json" else "throat" in data)
    assert main(["--quiet", "report", str(damaged / "A1")]) == EXIT_OK


@pytest.mark.parametrize("name", ["surface.csv", "blade.csv"])
def test_a_deleted_output_is_refused_by_report(damaged, capsys, name):
    (damaged / "A1" / "output" / name).unlink()
    assert f"{name}: missing, or damaged or incomplete" in clear_error(capsys, "report", damaged / "A1")


@pytest.mark.parametrize("record", ['{"design": 5}', "[1]", "{"])
def test_a_damaged_stage_record_reruns_the_stages_and_stops_report(damaged, capsys, record):
    out = damaged / "A1" / "output"
    (out / "stages.json").write_text(record)
    assert "stages.json is missing or damaged" in clear_error(capsys, "report", damaged / "A1")
    assert main(["--quiet", "solve", str(damaged / "A1"), *PANEL]) == EXIT_OK
    assert set(json.loads((out / "stages.json").read_text())) == {"design", "solve_panel"}


def test_a_report_does_not_outlive_a_new_solve(damaged):
    """Item 3: a report.html of one solve survived a re-solve with another solver."""
    case = damaged / "A1"
    assert main(["--quiet", "report", str(case)]) == EXIT_OK
    assert (case / "output" / "report.html").exists()
    path = case / "case.toml"
    path.write_text(path.read_text().replace("exit_mach = 0.8", "exit_mach = 0.7", 1))
    assert main(["--quiet", "solve", str(case), *PANEL]) == EXIT_OK
    assert not (case / "output" / "report.html").exists()


def test_a_report_leaves_out_a_comparison_with_a_case_run_again_since(tmp_path, capsys):
    """Item 3: `report A2` embedded the comparison with an A1 that had since been edited and run
    again. compare.json records what each compared case's outputs were made from; the report
    leaves out a comparison that no longer shows them, and says why."""
    a1, a2 = case_copy(tmp_path, "A1"), case_copy(tmp_path, "A2")
    assert main(["--quiet", "run", str(a1), str(a2), *PANEL]) == EXIT_OK
    capsys.readouterr()
    assert main(["report", str(a2)]) == EXIT_OK
    assert "compare.png" not in capsys.readouterr().err
    page = (a2 / "output" / "report.html").read_text()
    assert "<figcaption>Comparison</figcaption>" in page and "is left out" not in page
    text = (a1 / "case.toml").read_text()
    (a1 / "case.toml").write_text(text.replace("start_angle = 4.8 ", "start_angle = 5.3 ", 1))
    assert main(["--quiet", "run", str(a1), *PANEL]) == EXIT_OK
    capsys.readouterr()
    assert main(["report", str(a2)]) == EXIT_OK
    err = capsys.readouterr().err
    assert "the report leaves out compare.png: A1 was run again since the comparison was made" in err
    page = (a2 / "output" / "report.html").read_text()
    assert "<figcaption>Comparison</figcaption>" not in page
    assert "The comparison (compare.png) is left out: A1 was run again since the comparison was made" in page
    assert main(["--quiet", "compare", str(a1), str(a2)]) == EXIT_OK  # compared again: current again
    assert main(["--quiet", "report", str(a2)]) == EXIT_OK
    assert "<figcaption>Comparison</figcaption>" in (a2 / "output" / "report.html").read_text()


# --------------------------------------------------------------------------- flags kept downstream

def test_compare_marks_figures_outside_the_methods_range(solved, capsys):
    """Item 2: panel A2 at exit Mach 0.8 showed "M peak 3.336" unmarked."""
    capsys.readouterr()
    assert main(["compare", str(solved / "A1"), str(solved / "A2"), "--out", str(solved / "cmp")]) == EXIT_OK
    out = capsys.readouterr().out
    a2 = next(line for line in out.splitlines() if line.startswith("A2 "))
    assert a2.split()[2].endswith("*") and "* partly outside the method's range" in out
    rows = {r["case"]: r for r in json.loads((solved / "cmp" / "compare.json").read_text())["cases"]}
    assert rows["A2"]["within_range"] is False


def test_a_sweep_point_outside_the_methods_range_is_not_listed_as_solved(tmp_path, sweep_extras):
    """Item 2: a sweep listed a peak of 5.44 as "solved"; sweep.csv had no such column."""
    import csv

    assert main(["--quiet", "sweep", str(CASES / "A2"), "--vary", "flow.exit_mach=0.3:0.8:2", "--solver", "panel",
                 "--level", "coarse", "--no-plots", "--workers", "0", "--out", str(tmp_path)]) == EXIT_OK
    with open(tmp_path / "A2" / "sweep" / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["status"], r["within_range"]) for r in rows] == [("solved", "True"), ("outside range", "False")]


# --------------------------------------------------------------------------- misleading messages

def test_an_integer_key_swept_over_whole_numbers_is_accepted(tmp_path, sweep_extras):
    """--vary suction.throat_node=0:3:4 said "0 is outside 0..3" (0.0, a float, was tried)."""
    assert main(["--quiet", "sweep", str(CASES / "A1"), "--vary", "suction.throat_node=0:3:4", "--solver", "panel",
                 "--level", "coarse", "--no-plots", "--workers", "0", "--out", str(tmp_path)]) == EXIT_OK
    lines = (tmp_path / "A1" / "sweep" / "sweep.csv").read_text().splitlines()
    assert [line.split(",")[1] for line in lines[1:]] == ["0", "1", "2", "3"]


def test_lo_hi_is_a_latin_hypercube_as_the_help_says(tmp_path, capsys, sweep_extras):
    case = case_copy(tmp_path, append="\n[sweep]\nsamples = 5\n")
    assert main(["--quiet", "sweep", str(case), "--vary", "flow.exit_mach=0.3:0.4", "--solver", "panel",
                 "--level", "coarse", "--no-plots", "--workers", "0", "--out", str(tmp_path / "out")]) == EXIT_OK
    lines = (tmp_path / "out" / "A1" / "sweep" / "sweep.csv").read_text().splitlines()
    assert len(lines) == 1 + 5  # [sweep] samples
    values = sorted(float(line.split(",")[1]) for line in lines[1:])
    assert 0.3 <= values[0] < values[-1] <= 0.4 and len(set(values)) == 5  # sampled, not a 0.3/0.4 grid
    err = clear_error(capsys, "sweep", CASES / "A1", "--vary", "flow.exit_mach=0.3:0.4", "--vary",
                      "flow.gamma=1.3:1.4:2", "--workers", "0", "--out", tmp_path)
    assert "not both" in err


@pytest.mark.parametrize("argv, message", [
    (["check", CASES / "A1" / "case.toml"], f"{CASES / 'A1' / 'case.toml'}: a file; give the case directory that holds "
                                            f"case.toml ({CASES / 'A1'})"),
    (["run", CASES / "A1", CASES / "A1"], "given twice"),
    (["compare", CASES / "A1", CASES / "A1" / ".." / "A1"], "given twice"),
])
def test_misleading_messages_of_the_command_line(capsys, argv, message):
    """"DIR/case.toml/case.toml not found"; `run X X` / `compare D D` talked about --out."""
    err = clear_error(capsys, *argv)
    assert message in err and "--out" not in err


def test_a_case_file_that_is_a_directory_says_so(tmp_path, capsys):
    (tmp_path / "case.toml").mkdir()
    assert f"{tmp_path / 'case.toml'}: a directory, not a case file" in clear_error(capsys, "check", tmp_path)


def test_an_edited_blade_file_is_named_when_outputs_are_out_of_date(tmp_path, capsys):
    """Only blade.dat changed was reported as "case.toml changed"."""
    case = write_coordinate_case(tmp_path / "coords", a2_points(), A2_PITCH)
    assert main(["--quiet", "solve", str(case), *PANEL]) == EXIT_OK
    path = case / "blade.dat"
    path.write_text(path.read_text().replace("\n", "\n", 1) + "\n")
    lines = path.read_text().splitlines()
    lines[5] = " ".join(f"{float(v) * 1.0001:.12g}" for v in lines[5].split())
    path.write_text("\n".join(lines) + "\n")
    err = clear_error(capsys, "report", case)
    assert "are out of date with" in err and "case.toml or " in err and "blade.dat" in err


def rotated(points: np.ndarray, degrees: float) -> np.ndarray:
    t = np.radians(degrees)
    return points @ np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]).T


@pytest.mark.parametrize("name, points, fragment", [
    ("mirrored", a2_points()[::-1] * [1.0, -1.0], "at 60.06 deg, +120.1 deg from the section's exit angle -60 deg: "
                                                   "the blade turns the flow the other way than the case says"),
    ("rotated", rotated(a2_points(), 90.0), "at 32.45 deg, +92.4 deg from the section's exit angle -60 deg"),
])
def test_a_flow_turned_against_the_case_is_warned_of(tmp_path, capsys, name, points, fragment):
    """Item 6: a y-mirrored file with exit_angle = -60 gave +60.06, a rotated one +32.45, silently."""
    case = write_coordinate_case(tmp_path / name, points, A2_PITCH, exit_angle=-60.0)
    capsys.readouterr()
    assert main(["solve", str(case), *PANEL]) == EXIT_OK
    err = capsys.readouterr().err
    assert fragment in err and "mirrored (y -> -y) or rotated" in err
    assert fragment in " ".join(json.loads((case / "output" / "summary.json").read_text())["warnings"])


def test_a_flow_that_turns_as_the_case_says_is_not_warned_of(tmp_path, capsys):
    case = write_coordinate_case(tmp_path / "a2", a2_points(), A2_PITCH, exit_angle=-60.0)
    capsys.readouterr()
    assert main(["solve", str(case), *PANEL]) == EXIT_OK
    assert "turns the flow" not in capsys.readouterr().err


def test_an_automatic_closure_that_crosses_the_surfaces_is_not_solved(tmp_path, capsys):
    """Item 7: a file left open by 3 points was closed into crossing surfaces ("TE wedge -4.94 deg") and
    solved; `check` now fails it (exit 4), solve refuses it naming the default closure as the cause,
    and the way out it gives (the edge as given) solves."""
    case = write_coordinate_case(tmp_path / "open", a2_points()[:-3], A2_PITCH)
    capsys.readouterr()
    assert main(["check", str(case)]) == 4
    assert "FAIL  surfaces do not cross" in capsys.readouterr().out
    err = clear_error(capsys, "solve", case, *PANEL)
    assert "the blade's suction and pressure surfaces cross (1 crossing, x = 0.997..0.997" in err
    assert ("where bladegen's default closure of the blunt trailing edge (thickness 0.0030 b) folds back over "
            "them") in err and "set [blade] trailing_edge_closure = false" in err
    path = case / "case.toml"
    path.write_text(path.read_text().replace('coordinates = "blade.dat"\n',
                                             'coordinates = "blade.dat"\ntrailing_edge_closure = false\n'))
    assert main(["--quiet", "solve", str(case), *PANEL]) == EXIT_OK


def test_crossing_surfaces_of_a_closed_file_do_not_blame_the_closure(tmp_path, capsys):
    """The closure's cause is named only where the default closure made the crossing."""
    err = clear_error(capsys, "solve", BLADES["crossing surfaces"][0](tmp_path), *PANEL)
    assert "the blade's suction and pressure surfaces cross" in err and "closure" not in err


def test_a_node_far_off_the_blade_is_refused_by_its_key(tmp_path, capsys):
    """A node at y = 1e300 gave a throat error."""
    case = case_copy(tmp_path, replace=(("[0.2856, 0.02]", "[0.2856, 1e300]"),))
    err = clear_error(capsys, "check", case)
    assert "[suction] nodes[1] = [0.2856, 1e+300]: node y must lie within 100 axial chords" in err


def test_fortran_exponents_are_read(tmp_path, capsys):
    """1.0D+00 was read as a header line: "0 points"."""
    fortran = write_coordinate_case(tmp_path / "fortran", a2_points(), A2_PITCH, fmt="{:.15E} {:.15E}")
    path = fortran / "blade.dat"
    path.write_text(path.read_text().replace("E", "D"))
    assert "D+00" in path.read_text() or "D-0" in path.read_text()
    plain = write_coordinate_case(tmp_path / "plain", a2_points(), A2_PITCH, fmt="{:.15E} {:.15E}")
    outputs = []
    for case in (fortran, plain):
        capsys.readouterr()
        assert main(["check", str(case)]) == EXIT_OK
        outputs.append(capsys.readouterr().out.splitlines()[1:])
    assert outputs[0] == outputs[1]


def test_lednicer_counts_that_do_not_match_are_named(tmp_path, capsys):
    """A count line that did not match the points was read as a point."""
    case = write_coordinate_case(tmp_path / "lednicer", a2_points(), A2_PITCH, header="blade\n61. 61.")
    err = clear_error(capsys, "check", case)
    assert "line 2: '61. 61.' reads as Lednicer's point counts (upper, lower), but they add up to 122 while" in err


@pytest.mark.parametrize("table, fragment", [
    ("[optimise.variables]\n", "design variable 'suction.start_angel': no key 'start_angel' in suction"),
    (None, "design variable 'suction.start_angel': no key 'start_angel' in suction"),
])
def test_a_typo_in_a_study_key_path_is_seen_by_every_command(tmp_path, capsys, table, fragment):
    """A typo in [optimise.variables] was seen only by `bladegen optimise`."""
    if table:
        case = case_copy(tmp_path, replace=((table, f'{table}"suction.start_angel" = [3.0, 6.0]\n'),))
    else:
        case = case_copy(tmp_path, append='\n[sweep.vary]\n"suction.start_angel" = [3.0, 6.0, 3]\n')
    err = clear_error(capsys, "check", case)
    assert fragment in err and 'did you mean "suction.start_angle"?' in err


def test_points_out_of_order_are_said_to_be(tmp_path, capsys):
    """A shuffled file was reported as "loop not closed"."""
    points = a2_points()
    case = write_coordinate_case(tmp_path / "shuffled", points[np.random.default_rng(1).permutation(len(points))],
                                 A2_PITCH)
    err = clear_error(capsys, "check", case)
    assert "the points are not in order along the outline" in err and "loop not closed" not in err


def test_a_sweep_says_its_size_and_estimates_its_time(tmp_path, capsys, sweep_extras):
    """A long sweep ran without a count or an estimate."""
    capsys.readouterr()
    assert main(["sweep", str(CASES / "A1"), "--vary", "flow.exit_mach=0.3:0.4:6", "--solver", "panel",
                 "--level", "coarse", "--no-plots", "--workers", "0", "--out", str(tmp_path)]) == EXIT_OK
    out = capsys.readouterr().out
    assert "A1: 6 points (0 already solved), panel coarse" in out
    assert "s per point per worker: about" in out and "min for the 2 points left" in out


def test_fit_of_a_mirrored_cascade_says_what_it_takes(tmp_path, capsys):
    """fit on a mirrored file said "need more data points" (it has 799)."""
    case = write_coordinate_case(tmp_path / "mirrored", a2_points()[::-1] * [1.0, -1.0], A2_PITCH, exit_angle=60.0)
    err = clear_error(capsys, "fit", case, "--out", tmp_path / "fitted")
    assert "takes a cascade that turns the flow clockwise" in err and "mirror the file" in err


def test_fit_of_a_nose_too_large_for_the_leading_edge_model_says_so(tmp_path, capsys):
    """The Mark II vane (cases/MARKII: a nose circle of 0.187 axial chords) ended in an
    OverflowError traceback inside the fit's start: the nose fit put P1 at x = 6.57 b. Its points'
    nose circle is now held instead (tests/bladegen/fit/test_fit_big_nose.py); with the circle's
    points moved +-0.004 cm radially in turn (5.8e-4 b, ten times the points' scatter) there is no
    circle to hold, and the fit says so."""
    shutil.copytree(CASES / "MARKII", tmp_path / "MARKII")
    dat = tmp_path / "MARKII" / "blade.dat"
    title, *rows = dat.read_text().splitlines()
    xy = np.array([[float(v) for v in row.split()] for row in rows])
    centre = np.array([1.28, xy[np.argmin(xy[:, 0]), 1]])  # R_LE downstream of the leading-edge point [cm]
    on = np.nonzero(np.abs(np.linalg.norm(xy - centre, axis=1) - 1.28) < 3e-3)[0]
    xy[on] = centre + (xy[on] - centre) * (1.0 + 0.004 / 1.28 * (-1.0) ** np.arange(on.size))[:, None]
    dat.write_text(title + "\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in xy) + "\n")
    err = clear_error(capsys, "fit", tmp_path / "MARKII", "--out", tmp_path / "fitted")
    assert "P1 would lie at x = 6.55 b" in err and "beyond the throat at x = 0.436 b" in err
    assert "the points show no nose circle to hold instead" in err
    assert "outside the leading-edge model" in err and not (tmp_path / "fitted").exists()


def test_a_designed_blade_turning_against_its_angles_is_warned_of(tmp_path, capsys):
    """Item 6: A1's shape with inlet_angle = -60, exit_angle = 0, pitch = 1 (area -0.102) solved silently."""
    case = case_copy(tmp_path, replace=(("inlet_angle = 0.0 ", "inlet_angle = -60.0 "),
                                        ("exit_angle = -60.0 ", "exit_angle = 0.0 "),
                                        ("lift_coefficient = 1.0 ", "pitch = 1.0 ")))
    capsys.readouterr()
    assert main(["solve", str(case), *PANEL]) == EXIT_OK
    assert "from the section's exit angle 0 deg: the blade turns the flow the other way than the case says" in \
        capsys.readouterr().err


@pytest.mark.slow
def test_fit_says_that_it_keeps_the_points_throat_not_the_smoothed_blades(tmp_path, capsys):
    """Item 9: with [blade] smoothing = 0.001 the fitted case's throat was the points' (the README
    said the case's was kept). The fit takes the file's points (its fairing does the smoothing),
    so it keeps their throat, and says that the case's smoothed blade has another."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section

    case = write_coordinate_case(tmp_path / "smoothed", a2_points(), A2_PITCH, extra="smoothing = 0.001\n")
    raw = write_coordinate_case(tmp_path / "raw", a2_points(), A2_PITCH)
    smoothed_throat = case_section(load_case(case)).throat.radius
    raw_throat = case_section(load_case(raw)).throat.radius
    assert abs(smoothed_throat - raw_throat) > 1e-4  # the smoothing moves it: the note has something to say
    capsys.readouterr()
    assert main(["fit", str(case), "--out", str(tmp_path / "fitted")]) == EXIT_OK
    err = capsys.readouterr().err
    fitted = load_case(tmp_path / "fitted")
    assert fitted.blade.cascade.throat == pytest.approx(raw_throat, abs=1e-9)
    assert (f"smoothing = 0.001 is not carried over: the fit takes the file's points and keeps their throat "
            f"o = {raw_throat:.6f}, where the case's smoothed blade has o = {smoothed_throat:.6f}") in err
    notes = json.loads((tmp_path / "fitted" / "fit" / "fit.json").read_text())["notes"]
    assert len(notes) == 1 and notes[0] in err


@pytest.mark.slow
def test_fit_s_refinement_sentence_quotes_the_fits_it_compares(tmp_path, capsys):
    """Item 9: the console's "more nodes stop helping" sentence quoted RMS figures next to the kept
    fit's without saying they are the least-squares fits' (the kept fit is the fair one). Noisy
    points (sigma 2e-5, the tolerance) stop the refinement; the sentence's figures are the
    least-squares attempts of fit.json, the line's own RMS is the kept fit's."""
    points = a2_points()
    points[1:-1] += 2e-5 * np.random.default_rng(3).standard_normal(points[1:-1].shape)
    case = write_coordinate_case(tmp_path / "noisy", points, A2_PITCH)
    capsys.readouterr()
    assert main(["fit", str(case), "--tolerance", "2e-5", "--out", str(tmp_path / "fitted")]) == EXIT_OK
    out = capsys.readouterr().out
    surfaces = json.loads((tmp_path / "fitted" / "fit" / "fit.json").read_text())["surfaces"]
    stopped = 0
    for name, surface in surfaces.items():
        line = next(line for line in out.splitlines() if line.startswith(f"  {name}: "))
        assert f"kept (fair) fit: max deviation {surface['max_deviation']:.3g} b, RMS {surface['rms_deviation']:.3g} b" in line
        if "more nodes stop helping" not in line:
            continue
        stopped += 1
        kept = next(a for a in surface["attempts"] if a["kept"] and a["nodes"] == len(surface["nodes"]))
        tried = surface["attempts"][-1]
        assert tried["nodes"] == kept["nodes"] + 1 and not tried["kept"]
        assert (f"node {tried['nodes']} took the least-squares fit's RMS deviation from {kept['rms_deviation']:.3g} "
                f"({kept['nodes']} nodes) to {tried['rms_deviation']:.3g}") in line
    assert stopped  # the noise stops at least one surface's refinement
