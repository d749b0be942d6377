"""``bladegen optimise``: the blade shape that minimises a weighted objective, as a new case.

The ``[optimise]`` table (:mod:`bladegen.app.studies.spec`) names the variables by key path with
bounds (:mod:`bladegen.app.studies.variables`), the objective terms with weights
(:mod:`bladegen.app.studies.objectives`), the evaluator of the search and the optimiser
(:mod:`bladegen.app.studies.optimisers`). Everything else in the case stays as it is, so the throat,
the cascade angles, CL or pitch, the stagger and the trailing edge are kept by construction.

Each generation is one batch on the cluster (:mod:`bladegen.app.studies.executor`): every candidate
is built, checked against every geometric check not in ``relax`` and solved by the search
evaluator (:func:`bladegen.app.studies.candidate.assess`); a candidate that cannot be built or fails a
check is rejected with its reason, and scores REJECTION_PENALTY plus the number of failed checks
(the optimiser needs a number; any accepted design scores below it). The winner, the best
accepted design, is written into the case file (rounded to the digits written, and evaluated as
written), and then confirmed with the Euler solver on the medium mesh, together with the
starting design, so both the search evaluator's and Euler's answers are reported.

Outputs, created whole or not at all: NEW_CASE_DIR/case.toml (the original text with the
optimised values, comments and layout kept) and NEW_CASE_DIR/optimise/ with history.csv (one row
per evaluated design), convergence.png, result.json, the before/after comparison (compare.png,
compare.csv, compare.json) and the confirmation outputs before/ and after/.
"""

from __future__ import annotations

import csv
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from bladegen.analysis import analyse
from bladegen.errors import CaseError
from bladegen.geometry_report import GeometryReport
from solver.interface import FlowSummary

from bladegen.app.case import CASE_FILE, Case, load_case, read_case_file
from bladegen.app.studies.variables import DesignSpace, design_space
from bladegen.app.studies.candidate import Payload, assess, case_files, payload
from bladegen.app.studies.executor import Executor
from bladegen.app.run.metrics import peak, suction_bump
from bladegen.app.studies.objectives import (
    TargetDistribution,
    TermInputs,
    objective,
    read_target,
    suction_distribution,
)
from bladegen.app.studies.optimisers import OPTIMISERS, OptimisationProblem
from bladegen.app.run.geometry_outputs import write_geometry
from bladegen.app.run.pipeline import case_section
from bladegen.app.run.pictures import NO_PLOTS
from bladegen.app.run.summary import RunSummary
from bladegen.app.studies.spec import OptimiseSpec
from bladegen.app.run.writers import write_json, write_surface_csv

CONFIRM_SOLVER, CONFIRM_LEVEL = "euler", "medium"
"""Every winner is confirmed by the Euler solver on the medium mesh."""
REJECTION_PENALTY = 1.0e3
"""Objective of a rejected design, plus one per failed check (any accepted design scores less)."""
UNBUILT_CHECKS = 10
"""Failed-check count charged to a design that could not be built or solved."""


@dataclass(frozen=True)
class SearchSettings:
    """What a worker needs besides the candidate: the evaluator and the objective."""

    solver: str
    level: str
    quantity: str
    weights: Mapping[str, float]
    constraints: frozenset[str]
    target: TargetDistribution | None = None


@dataclass(frozen=True)
class Candidate:
    """One evaluated design: a row of history.csv."""

    index: int
    generation: int
    values: Mapping[str, float]
    accepted: bool
    reason: str
    """Why it was rejected ('' when accepted)."""
    terms: Mapping[str, float]
    objective: float
    checks: Mapping[str, bool]
    seconds: float


@dataclass(frozen=True)
class CandidateTask:
    index: int
    generation: int
    values: Mapping[str, float]
    payload: Payload
    settings: SearchSettings


def evaluate_candidate(task: CandidateTask) -> Candidate:
    """Assess one candidate and score it (runs on a worker)."""
    start = time.perf_counter()
    s = task.settings
    result = assess(task.payload, s.solver, s.level, s.constraints)
    terms, total, reason = {}, None, result.rejection
    if reason is None:
        try:
            value = objective(suction_distribution(result.evaluation.solution.surfaces["suction"], s.quantity),
                              dict(s.weights), TermInputs(s.target, result.evaluation))
            terms, total = value.terms, value.total
        except (ValueError, KeyError) as error:
            reason = f"objective: {error}"
    if reason is not None:
        failed = sum(not ok for ok in result.checks.values()) if result.checks else UNBUILT_CHECKS
        total = REJECTION_PENALTY + failed
    return Candidate(task.index, task.generation, dict(task.values), reason is None, reason or "", terms, total,
                     result.checks, time.perf_counter() - start)


@dataclass(frozen=True, eq=False)
class Confirmation:
    """A design solved by the confirmation evaluator: its figures and the files' contents."""

    surfaces: Mapping
    summary: FlowSummary | None
    """None when the design was rejected before it was solved."""
    figures: Mapping[str, float]
    rejection: str | None


def figures(surface) -> dict[str, float]:
    """The figures the A1 -> A2 iteration is judged by, on the suction-surface Mach number."""
    bump, top = suction_bump(surface.x, surface.mach_is), peak(surface.x, surface.mach_is)
    finite = surface.mach_is[np.isfinite(surface.mach_is)]
    return {"suction_bump": bump["depth"], "bump_x": bump["x_max"], "peak_mach": top["mach"], "peak_x": top["x"],
            "diffusion_peak_to_te": top["mach"] - float(finite[-1])}


def confirm(p: Payload) -> Confirmation:
    """Solve a design with the confirmation evaluator (runs on a worker)."""
    result = assess(p, CONFIRM_SOLVER, CONFIRM_LEVEL, None)
    if result.evaluation is None:
        return Confirmation({}, None, {}, result.rejection)
    solution = result.evaluation.solution
    return Confirmation(dict(solution.surfaces), solution.summary,
                        figures(solution.surfaces["suction"]), result.rejection)


@dataclass
class History:
    """Every candidate evaluated, in the order proposed."""

    names: tuple[str, ...]
    candidates: list[Candidate] = field(default_factory=list)

    def best(self) -> Candidate | None:
        accepted = [c for c in self.candidates if c.accepted]
        return min(accepted, key=lambda c: (c.objective, c.index)) if accepted else None

    def write_csv(self, path: Path, terms: tuple[str, ...], checks: tuple[str, ...]) -> None:
        with open(path, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["index", "generation", *self.names, "accepted", "objective", *terms,
                             *(f"check_{c}" for c in checks), "reason", "seconds"])
            for c in self.candidates:
                writer.writerow([c.index, c.generation, *(c.values[n] for n in self.names), c.accepted,
                                 f"{c.objective:.10g}", *(f"{c.terms[t]:.10g}" if t in c.terms else "" for t in terms),
                                 *(c.checks.get(k, "") for k in checks), c.reason, f"{c.seconds:.3f}"])


def plot_convergence(history: History, path: Path, title: str) -> None:
    """Objective of every accepted design and the best so far, per evaluation; rejections as ticks."""
    from bladegen.pyplot import plt

    c = history.candidates
    index = np.array([x.index for x in c])
    accepted = np.array([x.accepted for x in c])
    value = np.array([x.objective for x in c])
    best = np.minimum.accumulate(np.where(accepted, value, np.inf))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(index[accepted], value[accepted], ".", color="0.6", label="accepted design")
    finite = np.isfinite(best)
    ax.step(index[finite], best[finite], where="post", color="C0", lw=2, label="best so far")
    if np.any(~accepted):
        low = value[accepted].min() if np.any(accepted) else 1.0
        high = value[accepted].max() if np.any(accepted) else 1.0
        ax.plot(index[~accepted], np.full(int(np.sum(~accepted)), high + 0.05 * (high - low + 1e-12)), "|",
                color="C3", label=f"rejected ({int(np.sum(~accepted))})")
    ax.set_xlabel("design evaluated")
    ax.set_ylabel("objective")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def optimised_text(text: str, values: Mapping[str, float], case: Case, name: str, command: str) -> str:
    """The case file ``text`` with ``values`` written in, named ``name``, its description saying
    where it came from, and a header comment giving the command that wrote it."""
    import tomlkit

    from bladegen.app.studies.variables import write_values

    document = tomlkit.parse(write_values(text, values))
    if "name" in document:
        document["name"] = name
    if "description" in document:
        document["description"] = f"{case.name} redesigned by bladegen optimise; {case.description}"
    original = os.path.relpath(case.directory / CASE_FILE)
    header = (f"# Written by `{command}`:\n# {original} with the optimised values of its [optimise.variables] "
              f"written in;\n# every other input is as it was (optimise/result.json has the search).\n#\n")
    return header + tomlkit.dumps(document)


@dataclass(frozen=True)
class OptimiseResult:
    directory: Path
    best: Candidate
    before: Mapping[str, float]
    after: Mapping[str, float]
    evaluations: int
    rejected: int
    seconds: float
    workers: int


def prepare(case: Case) -> tuple[OptimiseSpec, DesignSpace, str]:
    """The case's optimisation spec, its validated design space and the case file's text."""
    spec = case.optimise
    if spec is None:
        raise CaseError(f"{case.source}: no [optimise] table: name the design variables ([optimise.variables], "
                        f"\"key.path\" = [lo, hi]) and the objective ([optimise.objective], term = weight)")
    if case.kind != "spline":
        raise CaseError(f"{case.source}: optimise varies spline parameters; this case reads its blade from a "
                        f"coordinate file ([blade] coordinates)")
    path = case.directory / CASE_FILE
    space = design_space(read_case_file(path), spec.variables, case.source, case.directory, shape_only=True)
    for v in space.variables:
        if not v.lower <= v.initial <= v.upper:
            raise CaseError(f"{case.source}: [optimise.variables] \"{v.path}\" = [{v.lower:g}, {v.upper:g}]: the "
                            f"case's own value {v.initial:g} lies outside the bounds; widen them so the search "
                            f"starts from the case's design")
    return spec, space, path.read_text(encoding="utf-8-sig")


def search_settings(case: Case, spec: OptimiseSpec, start: GeometryReport) -> SearchSettings:
    """The constraints (every check of the paper not relaxed) and the target."""
    unknown = sorted(set(spec.relax) - set(start.checks))
    if unknown:
        raise CaseError(f"{case.source}: [optimise] relax = {list(spec.relax)}: no check named {unknown[0]!r}; "
                        f"the checks are: {', '.join(start.checks)}")
    target = None
    if spec.target is not None:
        target = read_target(case.directory / spec.target, spec.quantity, f"{case.source}: [optimise] target")
    return SearchSettings(spec.evaluator, spec.level, spec.quantity, dict(spec.objective),
                          frozenset(set(start.checks) - set(spec.relax)), target)


def search(case: Case, spec: OptimiseSpec, space: DesignSpace, files: Mapping[str, bytes],
           settings: SearchSettings, executor: Executor,
           progress: Callable[[str], None] = lambda message: None) -> History:
    """Run the case's optimiser, one generation per batch on ``executor``; every design recorded."""
    history = History(space.names)

    def evaluate_batch(designs: np.ndarray) -> np.ndarray:
        generation = len(history.candidates) // spec.population
        tasks = [CandidateTask(len(history.candidates) + i, generation, space.values(x),
                               payload(case, space.apply(x), files), settings) for i, x in enumerate(designs)]
        results = executor.map(evaluate_candidate, tasks)
        history.candidates.extend(results)
        best = history.best()
        progress(f"generation {generation}: {sum(r.accepted for r in results)}/{len(results)} accepted, best "
                 f"objective {best.objective:.5g}" if best else f"generation {generation}: none accepted yet")
        return np.array([r.objective for r in results])

    problem = OptimisationProblem(space.lower, space.upper, space.initial, spec.population, spec.generations,
                                  spec.seed)
    OPTIMISERS.get(spec.optimiser)(problem, evaluate_batch)
    return history


def run_optimise(case: Case, out_dir: Path, executor: Executor, command: str,
                 progress: Callable[[str], None] = lambda message: None) -> OptimiseResult:
    """Optimise ``case`` on ``executor`` and write the new case directory ``out_dir`` (atomically)."""
    start_time = time.perf_counter()
    out_dir = Path(out_dir)
    if out_dir.exists() and any(out_dir.iterdir()):
        raise CaseError(f"--out {out_dir}: exists and is not empty; remove it or name a new case directory")
    spec, space, text = prepare(case)
    files = case_files(case.directory)
    settings = search_settings(case, spec, analyse(case_section(case)))
    history = search(case, spec, space, files, settings, executor, progress)
    best = history.best()
    if best is None:
        reasons = sorted({c.reason for c in history.candidates})
        raise CaseError(f"{case.source}: no design of {len(history.candidates)} passed the checks and solved; "
                        f"reasons: {'; '.join(reasons[:5])}")
    parent = out_dir.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=parent))
    try:
        new_dir = staging / out_dir.name
        (new_dir / "optimise").mkdir(parents=True)
        for name, content in files.items():
            (new_dir / name).write_bytes(content)
        (new_dir / CASE_FILE).write_text(optimised_text(text, best.values, case, out_dir.name, command))
        new_case = load_case(new_dir)
        new_data = read_case_file(new_dir / CASE_FILE)
        progress(f"confirming the winner and the starting design: {CONFIRM_SOLVER}, {CONFIRM_LEVEL} mesh")
        before, after = executor.map(confirm, [payload(case, space.data, files), payload(new_case, new_data, files)])
        for label, confirmed in (("starting design", before), ("winner", after)):
            if confirmed.rejection:
                raise CaseError(f"{case.source}: the {label} failed its {CONFIRM_SOLVER} {CONFIRM_LEVEL} "
                                f"confirmation: {confirmed.rejection}")
        write_results(case, new_case, before, after, new_dir / "optimise", history, spec, settings, best,
                      start_time, executor)
        if out_dir.exists():  # empty (checked above)
            out_dir.rmdir()
        os.replace(new_dir, out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return OptimiseResult(out_dir, best, before.figures, after.figures, len(history.candidates),
                          sum(not c.accepted for c in history.candidates), time.perf_counter() - start_time,
                          executor.workers)


def write_confirmation(case: Case, confirmed: Confirmation, directory: Path) -> None:
    """The files `compare` reads (geometry, surface.csv, summary.json) of a confirmed design."""
    section = case_section(case)
    write_geometry(section, analyse(section), directory, NO_PLOTS, case.cad)
    write_surface_csv(confirmed.surfaces, directory / "surface.csv")
    write_json(RunSummary(confirmed.summary, case.name, CONFIRM_LEVEL).to_json(), directory / "summary.json")


def write_results(case: Case, new_case: Case, before: Confirmation, after: Confirmation, out: Path,
                  history: History, spec: OptimiseSpec, settings: SearchSettings, best: Candidate,
                  start_time: float, executor: Executor) -> None:
    from bladegen.app.review.compare import compare_cases

    write_confirmation(case, before, out / "before")
    write_confirmation(new_case, after, out / "after")
    compare_cases([case, new_case], [out / "before", out / "after"], out)
    checks = tuple(dict.fromkeys(k for c in history.candidates for k in c.checks))
    history.write_csv(out / "history.csv", tuple(spec.objective), checks)
    plot_convergence(history, out / "convergence.png",
                     f"{case.name} -> {new_case.name}: {spec.optimiser}, {spec.evaluator} {spec.level}, "
                     f"{len(history.candidates)} designs")
    start = history.candidates[0]
    write_json({
        "case": case.name, "optimised_case": new_case.name, "optimiser": spec.optimiser, "seed": spec.seed,
        "population": spec.population, "generations": spec.generations,
        "search": {"solver": settings.solver, "level": settings.level, "quantity": settings.quantity,
                   "weights": dict(settings.weights), "constraints": sorted(settings.constraints),
                   "relaxed": list(spec.relax)},
        "evaluations": len(history.candidates), "rejected": sum(not c.accepted for c in history.candidates),
        "start": asdict(start), "best": asdict(best),
        "confirmation": {"solver": CONFIRM_SOLVER, "level": CONFIRM_LEVEL, "before": dict(before.figures),
                         "after": dict(after.figures), "before_converged": before.summary.converged,
                         "after_converged": after.summary.converged},
        "workers": executor.workers, "cluster": executor.address, "wall_s": time.perf_counter() - start_time,
    }, out / "result.json")
