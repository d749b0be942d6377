"""One candidate design assessed on a worker: built, checked and solved, or rejected with why.

The task a worker runs is plain data (:class:`Payload`): the candidate's TOML data, the name of
its case file for messages and the bytes of the case directory's input files (a coordinate
file, say), which are laid out in a private directory of the worker process, so a worker needs
only the installed package. :func:`assess` parses the data (:func:`bladegen.app.case.parse_case`),
builds the section, runs the paper's geometric checks and, unless a check that is a constraint
failed, solves the flow in memory (:func:`bladegen.app.run.pipeline.evaluate`'s stages). A design
that cannot be built, meshed or solved, or that fails a constraint, comes back as a rejection
with its reason, never as an exception.

Stage reuse across candidates: the blade section, its surface points and the passage mesh are
kept per worker process for the last few distinct designs (keyed by the digest of the blade
tables, the [mesh] table, the level and the element type), so a sweep over flow conditions or
solver settings designs and meshes each blade once per worker.
"""

from __future__ import annotations

import hashlib
import tempfile
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bladegen.analysis import analyse
from bladegen.geometry_report import GeometryReport
from meshing import build_passage_mesh
from solver.solvers import SOLVERS

from bladegen.app.run import reuse
from bladegen.app.case import CASE_FILE, Case, parse_case
from bladegen.app.run.pipeline import SolvedCase, case_section, passage_spec, solve, surface_points

STAGE_CACHE_SIZE = 4
"""Designs (and, separately, meshed designs) whose stages a worker process keeps."""
MAX_INPUT_FILE_BYTES = 16 * 1024 * 1024
"""Largest case-directory file sent with a task (case inputs are a few kB)."""
_designs: OrderedDict[str, tuple] = OrderedDict()
_meshes: OrderedDict[str, tuple] = OrderedDict()
_directories: dict[str, tempfile.TemporaryDirectory] = {}


@dataclass(frozen=True, eq=False)
class Payload:
    """A candidate as sent to a worker."""

    data: Mapping[str, Any]
    """The candidate's case-file data (parsed TOML)."""
    source: str
    """The case file as named in messages."""
    directory_name: str
    """Name of the case directory (a case's default name)."""
    files: Mapping[str, bytes] = field(default_factory=dict)
    """The case directory's input files by name (not case.toml, which is ``data``)."""


def case_files(directory: Path) -> dict[str, bytes]:
    """The input files of a case directory that a worker needs: every top-level regular file
    but case.toml (subdirectories such as output/ are not inputs)."""
    return {p.name: p.read_bytes() for p in sorted(Path(directory).iterdir())
            if p.is_file() and p.name != CASE_FILE and p.stat().st_size <= MAX_INPUT_FILE_BYTES}


def payload(case: Case, data: Mapping[str, Any], files: Mapping[str, bytes]) -> Payload:
    return Payload(data, case.source, case.directory.name, files)


def files_digest(p: Payload) -> str:
    """SHA-256 of the payload's directory name and input files."""
    listing = sorted((name, hashlib.sha256(content).hexdigest()) for name, content in p.files.items())
    return hashlib.sha256(repr((p.directory_name, listing)).encode()).hexdigest()


def worker_directory(p: Payload) -> Path:
    """A directory of this process holding the payload's files, named as the case directory."""
    key = files_digest(p)
    if key not in _directories:
        _directories[key] = tempfile.TemporaryDirectory(prefix="bladegen-case-")
        directory = Path(_directories[key].name) / p.directory_name
        directory.mkdir()
        for name, content in p.files.items():
            (directory / name).write_bytes(content)
    return Path(_directories[key].name) / p.directory_name


@dataclass(frozen=True, eq=False)
class Assessment:
    """A candidate's outcome: the built case, its checks and its flow, or why it was rejected."""

    case: Case | None
    report: GeometryReport | None
    evaluation: SolvedCase | None
    rejection: str | None = None
    """Why the design was rejected (None: accepted)."""

    @property
    def checks(self) -> dict[str, bool]:
        return {} if self.report is None else {n: c.passed for n, c in self.report.checks.items()}


def _cached(cache: OrderedDict, key: str, make):
    """``make()`` once per key in this process (the last STAGE_CACHE_SIZE keys are kept)."""
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    value = cache[key] = make()
    if len(cache) > STAGE_CACHE_SIZE:
        cache.popitem(last=False)
    return value


def _designed(case: Case, design_key: str):
    """(section, geometry report) of the case."""
    def make():
        section = case_section(case)
        return section, analyse(section)
    return _cached(_designs, design_key, make)


def _meshed(case: Case, section, design_key: str, data: Mapping[str, Any], level: str, needs_mesh: bool):
    """(surface points, passage mesh or None) of the design at ``level``."""
    elements = case.mesh.elements

    def make():
        points = surface_points(case, section, level)
        mesh = (build_passage_mesh(passage_spec(case, section, points), level, quads=elements == "quad")
                if needs_mesh else None)
        return points, mesh
    return _cached(_meshes, reuse.digest("mesh", design_key, data.get("mesh"), level, elements, needs_mesh), make)


def assess(p: Payload, solver_name: str | None, level: str | None, constraints: frozenset[str] | None) -> Assessment:
    """Build, check and solve the payload's design. ``constraints``: the checks that must pass
    (None: record the checks, solve anyway). Unconverged flow solutions are rejected."""
    case = report = None
    try:
        case = parse_case(p.data, p.source, worker_directory(p))
        solver_name, level = solver_name or case.solver.name, level or case.mesh.level
        design_key = reuse.digest("design", {k: p.data.get(k) for k in reuse.DESIGN_SECTIONS}, files_digest(p))
        section, report = _designed(case, design_key)
        failed = [name for name in report.failed_checks() if constraints is not None and name in constraints]
        if failed:
            return Assessment(case, report, None, f"failed check: {', '.join(failed)}")
        points, mesh = _meshed(case, section, design_key, p.data, level, SOLVERS.get(solver_name).needs_mesh)
        solution = solve(case, section, points, solver_name, mesh)
    except Exception as error:  # noqa: BLE001 - a study's boundary: a design that cannot be built or solved is a rejection
        return Assessment(case, report, None, f"{type(error).__name__}: {error}")
    evaluation = SolvedCase(case, section, points, mesh, solution)
    if not solution.summary.converged:
        return Assessment(case, report, evaluation, f"flow solution did not converge ({solution.summary.reason})")
    return Assessment(case, report, evaluation)
