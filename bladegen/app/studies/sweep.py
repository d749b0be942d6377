"""``bladegen sweep``: many designs at once, over numeric inputs of a case, into one table.

The points are a full factorial of ``[lo, hi, n]`` per input (np.linspace(lo, hi, n)) or a
seeded latin hypercube of ``samples`` points over ``[lo, hi]`` (scipy.stats.qmc). Each point is
the case with the inputs set (:class:`bladegen.app.studies.variables.DesignSpace`), designed, checked,
meshed (if the evaluator needs a mesh) and solved on the cluster
(:func:`bladegen.app.studies.candidate.assess`, which reuses a worker's section and mesh when only
downstream inputs change). A point that fails is recorded with its reason and the sweep goes on.

Every finished point is written at once to ``sweep/points/NNNN/`` (geometry.json, surface.csv,
summary.json, then point.json, atomically), so an interrupted sweep resumes where it stopped:
a point whose point.json has the digest of its inputs is not solved again. One sweep at a time
writes into a folder: a second is refused while the first holds ``sweep/.lock`` (an flock the
system drops when its process ends, even by SIGKILL). The table
(``sweep.csv`` and ``sweep.parquet``) has the inputs, the status and every key figure of
:func:`bladegen.app.review.compare.key_figures` per point, plus the suction bump; ``sweep_<input>.png``
plots the key figures against each varied input.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import fcntl
import itertools
import json
import os
import re
import shutil
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from bladegen.errors import CaseError
from bladegen.geometry_report import GeometryReport
from solver.interface import FlowSummary

from bladegen.app.run import reuse
from bladegen.app.case import CASE_FILE, Case, read_case_file
from bladegen.app.review.compare import key_figures
from bladegen.app.studies.variables import DesignSpace, design_space
from bladegen.app.studies.candidate import Payload, assess, case_files, files_digest, payload
from bladegen.app.studies.executor import Executor
from bladegen.app.run.metrics import suction_bump
from bladegen.app.run.summary import RunSummary
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.studies.spec import MAX_SWEEP_POINTS, SweepRange, SweepSpec
from bladegen.app.run.writers import write_json, write_surface_csv

FIGURES = ("peak_suction_mach", "peak_suction_x", "diffusion_peak_to_te", "suction_bump", "exit_flow_angle_deg",
           "loss", "throat", "lift_coefficient")
"""The plotted figures of a point (compare's key figures and the suction bump)."""
POINT_RECORD = "point.json"
LOCK = ".lock"
"""The file a running sweep holds locked in its ``sweep`` folder; it says which process."""
ESTIMATE_AFTER = 4
"""Points finished before the sweep estimates its remaining time."""


def parse_vary(text: str) -> tuple[str, SweepRange]:
    """``--vary KEY=LO:HI:N`` (factorial) or ``KEY=LO:HI`` (latin hypercube)."""
    expected = "expected KEY=LO:HI:N (factorial) or KEY=LO:HI (latin hypercube), e.g. flow.exit_mach=0.6:0.8:5"
    key, _, ranges = text.partition("=")
    fields = ranges.split(":")
    try:
        if not key or len(fields) not in (2, 3):
            raise ValueError
        lo, hi = float(fields[0]), float(fields[1])
        count = int(fields[2]) if len(fields) == 3 else None
    except ValueError:
        raise CaseError(f"--vary {text!r}: {expected}") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or hi < lo or (count is not None and count < 1) or \
            (count is None and not lo < hi):
        raise CaseError(f"--vary {text!r}: {expected}, with LO <= HI (LO < HI without N) and N >= 1")
    return key.strip(), SweepRange(lo, hi, count)


def sweep_spec(case: Case, vary: list[str], solver: str | None, level: str | None) -> SweepSpec:
    """The case's [sweep] with the command line's --vary (replacing the table's ranges), solver and level."""
    spec = case.sweep or SweepSpec()
    parsed = [parse_vary(v) for v in vary]
    repeated = sorted({key for key, _ in parsed if sum(k == key for k, _ in parsed) > 1})
    if repeated:
        raise CaseError(f"--vary {repeated[0]} is given more than once: give each input once")
    ranges = dict(parsed) if vary else dict(spec.vary)
    if not ranges:
        raise CaseError(f"{case.source}: nothing to sweep: add a [sweep.vary] table (\"key.path\" = [lo, hi, n]) "
                        f"or give --vary KEY=LO:HI:N")
    if vary:  # the form of --vary chooses the sampling, as its help says
        kinds = {r.count is None for r in ranges.values()}
        if len(kinds) > 1:
            raise CaseError(f"--vary {' '.join(vary)}: give every input as KEY=LO:HI:N (a full factorial) or every one "
                            f"as KEY=LO:HI (a latin hypercube of [sweep] samples points), not both")
        spec = dataclasses.replace(spec, sampling="latin_hypercube" if kinds == {True} else "factorial")
    factorial = spec.sampling == "factorial"
    for key, r in ranges.items():
        if (r.count is None) == factorial:
            raise CaseError(f"{case.source}: sweep input {key!r}: sampling = \"{spec.sampling}\" takes "
                            f"{'[lo, hi, n] (KEY=LO:HI:N)' if factorial else '[lo, hi] (KEY=LO:HI); the number of points is [sweep] samples'}")
    swept = SweepSpec(ranges, spec.sampling, spec.samples, spec.seed, solver or spec.evaluator or case.solver.name,
                      level or spec.level or case.mesh.level)
    if swept.point_count > MAX_SWEEP_POINTS:
        raise CaseError(f"--vary {' '.join(vary)}: {swept.point_count:,} points; at most {MAX_SWEEP_POINTS:,} in one "
                        f"sweep (split it, or fewer points per input)")
    return swept


def sample(space: DesignSpace, spec: SweepSpec) -> np.ndarray:
    """The (P, N) input values of the sweep's points."""
    if spec.sampling == "factorial":
        axes = [np.linspace(r.lower, r.upper, r.count) for r in spec.vary.values()]
        return np.array(list(itertools.product(*axes)), dtype=float)
    unit = qmc.LatinHypercube(d=len(space.variables), rng=np.random.default_rng(spec.seed)).random(spec.samples)
    return qmc.scale(unit, space.lower, space.upper)


@dataclass(frozen=True)
class PointTask:
    index: int
    values: Mapping[str, float]
    payload: Payload
    solver: str
    level: str
    digest: str


@dataclass(frozen=True, eq=False)
class PointOutcome:
    """A solved (or failed) point as a worker returns it; the client writes its files."""

    task: PointTask
    reason: str
    """Why it failed ('' when solved; a not-converged solution is solved and flagged)."""
    geometry: GeometryReport | None
    surfaces: Mapping | None
    summary: FlowSummary | None
    seconds: float


def solve_point(task: PointTask) -> PointOutcome:
    """Design, check, mesh and solve one point (runs on a worker); checks are recorded, not enforced."""
    start = time.perf_counter()
    result = assess(task.payload, task.solver, task.level, None)
    if result.evaluation is None:
        return PointOutcome(task, result.rejection or "", result.report, None, None, time.perf_counter() - start)
    solution = result.evaluation.solution
    return PointOutcome(task, "", result.report, dict(solution.surfaces), solution.summary,
                        time.perf_counter() - start)


def point_dir(root: Path, index: int) -> Path:
    return root / "points" / f"{index:04d}"


def remove_other_points(root: Path, tasks: list[PointTask]) -> None:
    """Remove the point folders of an earlier, larger sweep: the folder is the table's record."""
    keep = {point_dir(root, t.index).name for t in tasks}
    for folder in sorted((root / "points").glob("[0-9][0-9][0-9][0-9]*")):
        if folder.is_dir() and folder.name not in keep:
            shutil.rmtree(folder)


def load_point(root: Path, task: PointTask) -> dict | None:
    """The recorded row of a point whose inputs are unchanged, else None."""
    try:
        record = json.loads((point_dir(root, task.index) / POINT_RECORD).read_text())
    except (OSError, ValueError):
        return None
    return record["row"] if record.get("digest") == task.digest else None


def record_point(root: Path, outcome: PointOutcome, name: str) -> dict:
    """Write a point's files and its point.json (atomically); its table row."""
    task = outcome.task
    directory = point_dir(root, task.index)
    row = {"index": task.index, **task.values, "status": "solved" if not outcome.reason else "failed",
           "reason": outcome.reason, "seconds": outcome.seconds}
    with staged_outputs(directory) as stage:
        if outcome.geometry is not None:
            write_json(outcome.geometry.to_json(), stage / "geometry.json")
            row["failed_checks"] = " ".join(outcome.geometry.failed_checks())
        if outcome.surfaces is not None:
            write_surface_csv(outcome.surfaces, stage / "surface.csv")
            write_json(RunSummary(outcome.summary, name, task.level).to_json(), stage / "summary.json")
    if outcome.surfaces is not None:
        figures = key_figures(name, directory)
        if not figures.converged:
            row["status"] = "not converged"
        elif not figures.within_range:
            row["status"] = "outside range"  # solved, but partly outside the method's range (the panel method)
        suction = outcome.surfaces["suction"]
        row.update({k: v for k, v in figures.to_json().items() if k != "case"},
                   suction_bump=suction_bump(suction.x, suction.mach_is)["depth"])
    with staged_outputs(directory) as stage:
        write_json({"digest": task.digest, "row": row}, stage / POINT_RECORD)
    return row


@dataclass(frozen=True)
class SweepResult:
    directory: Path
    rows: list[dict]
    solved: int
    failed: int
    reused: int
    seconds: float
    workers: int

    @property
    def designs_per_second(self) -> float:
        computed = len(self.rows) - self.reused
        return computed / self.seconds if self.seconds > 0 else float("nan")


def tasks_for(case: Case, space: DesignSpace, spec: SweepSpec, points: np.ndarray) -> list[PointTask]:
    files = case_files(case.directory)
    p0 = payload(case, space.data, files)
    tasks = []
    for index, x in enumerate(points):
        values, data = space.values(x), space.apply(x)
        digest = reuse.digest("sweep-point", data, files_digest(p0), spec.evaluator, spec.level)
        tasks.append(PointTask(index, values, payload(case, data, files), spec.evaluator, spec.level, digest))
    return tasks


def estimate(done: int, todo: int, seconds: float, workers: int) -> str:
    """The sweep's remaining time from the first ``done`` points' ``seconds`` (wall clock)."""
    left = seconds / done * (todo - done)
    return (f"{seconds / done * max(workers, 1):.2g} s per point per worker: about "
            f"{left / 60:.1f} min for the {todo - done} points left")


@contextlib.contextmanager
def sweep_lock(root: Path) -> Iterator[None]:
    """Hold ``root/.lock`` for one sweep; CaseError when another process holds it."""
    root.mkdir(parents=True, exist_ok=True)
    with open(root / LOCK, "a+") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            holder = lock.read().strip() or "another process"
            raise CaseError(f"{root}: another sweep ({holder}) is writing into this folder; wait for it to end, "
                            f"or give this one its own --out") from None
        lock.seek(0)
        lock.truncate()
        lock.write(f"process {os.getpid()}, started {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
        lock.flush()
        try:
            yield
        finally:
            lock.truncate(0)


def run_sweep(case: Case, out: Path, spec: SweepSpec, executor: Executor, plots: bool = True,
              progress: Callable[[str], None] = lambda message: None,
              say: Callable[[str], None] = lambda message: None) -> SweepResult:
    """Run every point of ``spec`` not already recorded in ``out/sweep``; write the table and plots.
    ``say`` gets the count of points and, after the first finished ones, an estimate of the time."""
    start = time.perf_counter()
    root = Path(out) / "sweep"
    space = design_space(read_case_file(case.directory / CASE_FILE), {k: (r.lower, r.upper) for k, r in
                                                                      spec.vary.items()},
                         case.source, case.directory, shape_only=False)
    tasks = tasks_for(case, space, spec, sample(space, spec))
    with sweep_lock(root):
        remove_other_points(root, tasks)
        rows = {t.index: row for t in tasks if (row := load_point(root, t)) is not None}
        reused = len(rows)
        todo = [t for t in tasks if t.index not in rows]
        say(f"{case.name}: {len(tasks)} points ({reused} already solved), {spec.evaluator} {spec.level}, "
            f"{executor.workers} worker(s) on {executor.address}")
        running = time.perf_counter()
        for done, outcome in enumerate(executor.as_completed(solve_point, todo), start=1):
            row = record_point(root, outcome, case.name)
            rows[row["index"]] = row
            if done == min(ESTIMATE_AFTER, len(todo) - 1):
                say(f"{case.name}: {estimate(done, len(todo), time.perf_counter() - running, executor.workers)}")
            progress(f"point {row['index']}: {row['status']}{': ' + row['reason'] if row['reason'] else ''} "
                     f"({len(rows)}/{len(tasks)})")
        ordered = [rows[t.index] for t in tasks]
        seconds = time.perf_counter() - start
        write_table(ordered, space.names, root, plots, f"{case.name}: {spec.evaluator} {spec.level}")
        solved = sum(r["status"] != "failed" for r in ordered)
        return SweepResult(root, ordered, solved, len(ordered) - solved, reused, seconds, executor.workers)


def columns(rows: list[dict], inputs: tuple[str, ...]) -> list[str]:
    seen = dict.fromkeys(["index", *inputs, "status", "reason", "failed_checks", "solver", "converged", *FIGURES])
    for row in rows:
        seen.update(dict.fromkeys(row))
    return list(seen)


def write_table(rows: list[dict], inputs: tuple[str, ...], root: Path, plots: bool, title: str) -> None:
    """sweep.csv, sweep.parquet and (``plots``) sweep_<input>.png, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = columns(rows, inputs)
    with staged_outputs(root) as stage:
        with open(stage / "sweep.csv", "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=names)
            writer.writeheader()
            writer.writerows(rows)
        table = pa.table({n: [row.get(n) for row in rows] for n in names})
        pq.write_table(table, stage / "sweep.parquet")
        if plots:
            for key in inputs:
                plot_figures(rows, key, stage / f"sweep_{re.sub(r'[^A-Za-z0-9]+', '_', key).strip('_')}.png", title)


def plot_figures(rows: list[dict], key: str, path: Path, title: str) -> None:
    """Each key figure against one varied input (solved points; not converged ones hollow, those
    partly outside the method's range hollow grey squares)."""
    from bladegen.pyplot import plt

    fig, axes = plt.subplots(2, 4, figsize=(14, 6.5), sharex=True)
    for ax, figure in zip(axes.flat, FIGURES):
        for status, style in (("solved", dict(marker="o", color="C0")),
                              ("not converged", dict(marker="o", mfc="none", color="C1")),
                              ("outside range", dict(marker="s", mfc="none", color="C7"))):
            chosen = [r for r in rows if r["status"] == status and r.get(figure) is not None]
            if chosen:
                ax.plot([r[key] for r in chosen], [r[figure] for r in chosen], ls="none", label=status, **style)
        ax.set_title(figure.replace("_", " "), fontsize=10)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel(key)
    failed = sum(r["status"] == "failed" for r in rows)
    fig.suptitle(f"{title}: {len(rows)} points" + (f", {failed} failed (not shown)" if failed else ""))
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
