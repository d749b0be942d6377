"""Reuse of pipeline stages: a stage is skipped when the hash of its inputs is unchanged.

Each stage records in `OUTPUT_DIR/stages.json` a :class:`StageKey`: the SHA-256 of each input
that matters to it (the case-file sections it reads, the options, the upstream stage's hash, the
package version and the digest of the source code that computes it, :func:`code_digest`), their
combined digest and its output files. A stage is current when its recorded digest equals the new
one and all its outputs exist, so editing only the solver settings does not remesh, and a new
version of the solver's code solves again. When a stage runs, :func:`rerun_reason` says why (the
inputs that changed, or the missing outputs); ``--verbose`` prints it.

Code digests: the design stage reads the code of ``bladegen`` (the geometry library and the
application), the mesh stage ``meshing``'s, the solve and boundary-layer stages ``solver``'s; each
stage also carries its upstream stage's digest, so a change to the geometry code reruns all.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from bladegen import __version__
from bladegen.errors import CaseError
from bladegen.parse import COORDINATE_TABLES, SPLINE_TABLES

from bladegen.app.case import CASE_FILE, read_case_file
from bladegen.app.run.sequencing import solve_levels

RECORD = "stages.json"
DESIGN_SECTIONS = ("name", "cad") + tuple(dict.fromkeys(SPLINE_TABLES + COORDINATE_TABLES))
PACKAGES = ("bladegen", "meshing", "solver")
"""The packages whose source files make up the code digests."""


@dataclass(frozen=True)
class StageResult:
    name: str
    digest: str
    reused: bool
    seconds: float
    reason: str | None = None
    """Why the stage ran (None when it was reused): see rerun_reason."""


@functools.cache
def code_digest(package: str) -> str:
    """SHA-256 of the package's own source: every ``*.py`` file under it, by relative path and
    content, in sorted order. Computed once per process (about 5-20 ms for bladegen's 240 files)."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise ValueError(f"{package!r} is not an importable package")
    root = Path(next(iter(spec.submodule_search_locations)))
    sha = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        sha.update(path.relative_to(root).as_posix().encode() + b"\0")
        sha.update(hashlib.sha256(path.read_bytes()).digest())
    return sha.hexdigest()


def _hash(value) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True, default=str).encode()).hexdigest()


@dataclass(frozen=True)
class StageKey:
    """The inputs of one stage, each hashed by name ("[flow]", "solver's code", "the mesh", ...),
    so that a rerun can say which of them changed."""

    parts: Mapping[str, str]
    """Input name -> SHA-256 of its value."""

    @classmethod
    def of(cls, stage: str, inputs: Mapping[str, object], code: tuple[str, ...]) -> StageKey:
        """The key of ``stage`` from its named ``inputs`` (JSON-able values), the package version
        and the code digests of the packages named in ``code``."""
        values = {"stage": stage, "bladegen version": __version__, **inputs,
                  **{f"{package}'s code": code_digest(package) for package in code}}
        return cls(MappingProxyType({name: _hash(value) for name, value in values.items()}))

    @property
    def digest(self) -> str:
        """The combined SHA-256 recorded as the stage's digest."""
        return _hash(dict(self.parts))


def digest(*parts) -> str:
    """SHA-256 of ``parts`` (JSON-able), the package version and the code of every package: the
    key of things computed outside the stage records (sweep points, in-memory caches)."""
    return _hash([__version__, *(code_digest(p) for p in PACKAGES), *parts])


def raw_case(case) -> dict:
    return read_case_file(case.directory / CASE_FILE)


def input_file_digest(blade) -> str | None:
    """SHA-256 of the file a blade spec reads its blade from (``input_file``), None if none."""
    path = blade.input_file
    return None if path is None else hashlib.sha256(Path(path).read_bytes()).hexdigest()


def design_key(case) -> StageKey:
    raw = raw_case(case)
    inputs = {key if key == "name" else f"[{key}]": raw.get(key) for key in DESIGN_SECTIONS}
    file_digest = input_file_digest(case.blade)
    if file_digest is not None:
        inputs[f"the coordinate file {Path(case.blade.input_file).name}"] = file_digest
    return StageKey.of("design", inputs, ("bladegen",))


def mesh_key(case, design: str, level: str, elements: str) -> StageKey:
    raw = raw_case(case)
    return StageKey.of("mesh", {"the design": design, "[mesh]": raw.get("mesh"), "level": level,
                                "elements": elements}, ("meshing",))


def solve_key(case, upstream: str, upstream_digest: str, solver: str, level: str) -> StageKey:
    """The solve's key; ``upstream`` names the stage it follows (mesh, or design for the panel method).
    "the levels solved" is the grid-sequencing ladder (sequencing.solve_levels): its coarser
    meshes follow from the same design, [mesh] and meshing code as the mesh stage's."""
    raw = raw_case(case)
    return StageKey.of("solve", {f"the {upstream}": upstream_digest, "[flow]": raw.get("flow"),
                                 "[solver]": raw.get("solver"), "solver": solver, "level": level,
                                 "the levels solved": solve_levels(solver, level)}, ("solver",))


def viscous_key(case, solve: str) -> StageKey:
    raw = raw_case(case)
    return StageKey.of("viscous", {"the solve": solve, "[viscous]": raw.get("viscous")}, ("solver",))


DERIVED_PAGES = ("report.html",)
"""Pages made from all the stages' outputs: removed whenever a stage runs again (a report of an
Euler solve outlived a panel re-solve; issue 23)."""


def load_record(out_dir: Path) -> dict:
    """The stage record; a damaged one (not JSON, not an object, an entry that is not one: a
    stages.json of ``{"design": 5}`` raised AttributeError) counts as no record of those stages."""
    try:
        data = json.loads((out_dir / RECORD).read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {name: entry for name, entry in data.items()
            if isinstance(entry, dict) and isinstance(entry.get("digest"), str)
            and isinstance(entry.get("outputs", []), list) and isinstance(entry.get("params", {}), dict)}


def intact(path: Path) -> bool:
    """True when an output file exists and, for JSON, holds a non-empty object (``{}``, ``[1, 2]``
    or a truncated file are damaged)."""
    if not path.is_file():
        return False
    if path.suffix != ".json":
        return True
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and bool(data)


def rerun_reason(out_dir: Path, stage: str, key: StageKey, outputs) -> str | None:
    """None when the stage's recorded digest equals ``key``'s and every one of ``outputs`` (the
    files the stage would write now) is intact (see ``intact``: a damaged output is written again);
    otherwise why it must run: no record, the inputs whose hashes changed (code, case sections,
    options, upstream stage) or the missing or damaged outputs."""
    entry = load_record(out_dir).get(stage)
    if not isinstance(entry, dict) or "digest" not in entry:
        return "no earlier run recorded"
    if entry["digest"] != key.digest:
        recorded = entry.get("parts")
        if not isinstance(recorded, dict):
            return "recorded by an earlier bladegen without its inputs"
        changed = [name for name in key.parts if recorded.get(name) != key.parts[name]]
        changed += [name for name in recorded if name not in key.parts]
        return f"changed: {', '.join(changed)}"
    missing = [str(f) for f in outputs if not intact(out_dir / f)]
    return f"missing or damaged: {', '.join(missing)}" if missing else None


def damaged_outputs(out_dir: Path) -> list[str]:
    """The recorded outputs of every stage that are missing or damaged (see ``intact``)."""
    names = dict.fromkeys(name for entry in load_record(out_dir).values() for name in entry.get("outputs", []))
    return [name for name in names if not intact(out_dir / name)]


def is_current(out_dir: Path, stage: str, key: StageKey, outputs) -> bool:
    """True when the stage need not run (rerun_reason is None)."""
    return rerun_reason(out_dir, stage, key, outputs) is None


def record(out_dir: Path, stage: str, key: StageKey, outputs, replaces=(), **params) -> None:
    """Store the stage's key (digest and parts), outputs and parameters (level, elements, upstream
    stage) atomically (see _store). Files the stage wrote last time and did not write now are
    removed (they would describe older inputs); the stages named in ``replaces`` (another
    solver's solve) are forgotten."""
    data = load_record(out_dir)
    names = [Path(o).name for o in outputs]
    for old in set(data.get(stage, {}).get("outputs", [])) - set(names):
        (out_dir / old).unlink(missing_ok=True)
    for name in replaces:
        data.pop(name, None)
    data[stage] = {"digest": key.digest, "parts": dict(key.parts), "outputs": names, "params": params}
    _store(out_dir, data)
    for page in DERIVED_PAGES:
        (out_dir / page).unlink(missing_ok=True)


def forget(out_dir: Path, stage: str, keep=()) -> None:
    """A stage that no longer runs: remove the files it recorded (except ``keep``) and its entry."""
    data = load_record(out_dir)
    if stage not in data:
        return
    for old in set(data.pop(stage).get("outputs", [])) - set(keep):
        (out_dir / old).unlink(missing_ok=True)
    _store(out_dir, data)


def _store(out_dir: Path, data: dict) -> None:
    """Write the record atomically: temporary file, then rename."""
    tmp = out_dir / f".{RECORD}.tmp"
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(tmp, out_dir / RECORD)


def input_files(case) -> str:
    """The files a case's stages are keyed on, for a message: the case file, and a coordinate
    case's blade file (only blade.dat changed was reported as "case.toml changed")."""
    if case.kind == "coordinates":
        return f"{case.source} or {case.blade.coordinates}"
    return case.source


def stale_stages(case, out_dir: Path) -> list[str]:
    """The recorded stages of ``out_dir`` whose inputs in the case have changed since they ran
    (each digest recomputed from the case as it is now and the stage's recorded parameters)."""
    data = load_record(out_dir)
    current = {"design": design_key(case).digest}
    if "mesh" in data:
        params = data["mesh"].get("params", {})
        current["mesh"] = mesh_key(case, current["design"], params.get("level"), params.get("elements")).digest
    for stage, entry in data.items():
        if stage.startswith("solve_"):
            params = entry.get("params", {})
            upstream = params.get("upstream", "design")
            current[stage] = solve_key(case, upstream, current.get(upstream, ""), stage[len("solve_"):],
                                       params.get("level")).digest
    if "viscous" in data:
        upstream = current.get(data["viscous"].get("params", {}).get("upstream"), "")
        current["viscous"] = viscous_key(case, upstream).digest
    return [stage for stage, entry in data.items() if stage in current and entry.get("digest") != current[stage]]


def require_current(case, out_dir: Path) -> None:
    """Raise CaseError when the outputs in ``out_dir`` were made from other inputs than the case's,
    when the record of how they were made is missing or damaged, or when an output is damaged."""
    if (out_dir / RECORD).exists() and "design" not in load_record(out_dir):
        raise CaseError(f"{out_dir}: {RECORD} is missing or damaged, so the outputs cannot be checked against "
                        f"{case.source}; run `bladegen run {case.directory}` again to rewrite them")
    stale = stale_stages(case, out_dir)
    if stale:
        raise CaseError(f"{out_dir}: the outputs of {', '.join(stale)} are out of date with {input_files(case)} "
                        f"(changed since they were written); run `bladegen run {case.directory}` again")
    damaged = damaged_outputs(out_dir)
    if damaged:
        raise CaseError(f"{out_dir}: {', '.join(damaged)}: missing, or damaged or incomplete; run "
                        f"`bladegen run {case.directory}` again to rewrite {'it' if len(damaged) == 1 else 'them'}")
