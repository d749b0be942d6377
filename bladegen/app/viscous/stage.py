"""The boundary-layer stage: after the solve in `bladegen run`, or alone in `bladegen bl`.

It takes the flow solution in memory when the solve just ran (``fresh``), and reads the stored
one (``surface.csv``, ``summary.json``, through compare's readers) only when the solve was
reused or for `bladegen bl`; it writes ``boundary_layer.csv``, ``summary.json``
with the keys of :data:`bladegen.app.viscous.inputs.STAGE_KEYS` added, and ``boundary_layer.png``,
atomically, with its own stage record (``viscous``): it is reused while the solution and the
[viscous] table are unchanged. A new solution removes the boundary layers of the old one before
its own are marched, and a case without [viscous] has its boundary-layer outputs and summary
keys removed: either would describe another answer.

boundary_layer.csv: ``surface,s,x,ue_over_u2,theta,delta_star,H,cf,re_theta,ue_inviscid,state``,
each surface from the stagnation point to the end of its march; s is the arc length from the
stagnation point and x the axial distance from the leading edge, both in axial chords, as are
theta and delta*; ue/u2 is the edge velocity over the isentropic exit velocity, ue_inviscid the
inviscid one (the same where the layer is marched one way); state is one of laminar,
transitional, turbulent, separated. The coupled solution adds the wake's rows (surface and state
``wake``; s continues the suction side's arc length, Cf = 0).

mach_surface.png: a coupled solution draws the viscous surface Mach number over the inviscid one
into the solve stage's picture (bladegen.app.viscous.picture); its stage record says so
(``mach_surface``), and when the boundary layers are no longer coupled (or [viscous] is gone)
the solve's inviscid picture is drawn again from surface.csv.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from bladegen.errors import CaseError
from bladegen.section import BladeSection
from solver.gas import SUBSONIC_EXIT_MACH_MAX
from solver.interface import SURFACE_NAMES, FlowSummary, SurfaceFlow

from bladegen.app.run import reuse
from bladegen.app.case import Case
from bladegen.app.review.compare import read_columns, read_json
from bladegen.app.run.pictures import ALL_PLOTS, Plots
from bladegen.app.run.reuse import StageResult
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.viscous.inputs import (
    SKIPPED_KEY,
    STAGE_KEYS,
    EdgeVelocityUndefined,
    ViscousResult,
    boundary_layers,
)
from bladegen.app.run.writers import write_csv, write_json
from bladegen.app.run.summary import RunSummary
from bladegen.app.viscous.summary import ViscousSummary

STAGE = "viscous"
TABLE = "boundary_layer.csv"
PLOT = "boundary_layer.png"
MACH_PLOT = "mach_surface.png"
COLUMNS = ("s", "x", "ue_over_u2", "theta", "delta_star", "H", "cf", "re_theta", "ue_inviscid")
"""The numeric columns of boundary_layer.csv, after ``surface`` and before ``state``."""
FIELDS = {"ue_inviscid": "ue_inviscid_over_u2"}
"""Columns whose result field has another name."""


def stored_solution(out_dir: Path) -> tuple[dict[str, SurfaceFlow], FlowSummary, dict]:
    """The flow solution stored in out_dir: its surfaces, its summary, and summary.json as written."""
    data = read_json(out_dir / "summary.json")
    columns = read_columns(out_dir / "surface.csv")
    surfaces = {name: SurfaceFlow(**{key: columns[name][key] for key in ("x", "y", "s", "p_over_p01", "mach_is")})
                for name in SURFACE_NAMES}
    return surfaces, FlowSummary.from_json(data), data


def current_solve(case: Case, out_dir: Path) -> StageResult:
    """The solve stage of the solution stored in out_dir, checked against the case as it is now
    (bladegen.app.run.reuse.stale_stages); CaseError when there is none or the case changed since
    (for `bladegen bl`)."""
    run_first = f"run `bladegen run {case.directory}` first"
    if not (out_dir / "summary.json").exists():
        raise CaseError(f"{out_dir}: no flow solution (summary.json) yet; {run_first}")
    data = read_json(out_dir / "summary.json")
    name = f"solve_{data['solver']}"
    entry = reuse.load_record(out_dir).get(name)
    stale = set(reuse.stale_stages(case, out_dir)) - {STAGE}
    if entry is None or stale:
        raise CaseError(f"{out_dir}: the stored {data['solver']} solution ({data['level']} level) is out of date: "
                        f"{reuse.input_files(case)} changed since it was solved; {run_first}")
    return StageResult(name, entry["digest"], True, 0.0)


def write_table(result: ViscousResult, path: Path) -> None:
    """boundary_layer.csv (module docstring)."""
    rows = []
    for name in SURFACE_NAMES:
        layer = result.surface(name)
        data = [getattr(layer, FIELDS.get(column, column)) for column in COLUMNS]
        for i, state in enumerate(layer.state):
            rows.append([name] + [f"{values[i]:.10g}" for values in data] + [state])
    if result.coupled is not None:
        wake = result.coupled.wake
        data = [np.zeros_like(wake.s) if column == "cf" else getattr(wake, FIELDS.get(column, column))
                for column in COLUMNS]
        for i in range(wake.s.size):
            rows.append(["wake"] + [f"{values[i]:.10g}" for values in data] + ["wake"])
    write_csv(path, ("surface",) + COLUMNS + ("state",), rows)


def plot_title(case: Case, result: ViscousResult) -> str:
    c = result.conditions
    return (f"{case.name}: boundary layers at Re = {c.reynolds:.3g}, Tu = {c.turbulence_intensity:g} %, "
            f"exit Mach {c.exit_mach:g}; profile loss Y = {result.profile_loss:.4f}")


def draw_mach_surface(case: Case, section: BladeSection, surfaces: Mapping[str, SurfaceFlow], flow: FlowSummary,
                      stage: Path, result: ViscousResult | None = None) -> None:
    """mach_surface.png into ``stage`` from the solution's ``surfaces``, with the coupled surface
    Mach number of ``result`` over it (module docstring)."""
    from bladegen.app.viscous.picture import mach_surface_curves, mach_surface_title
    from solver.flow_pictures import plot_surface_mach

    plot_surface_mach(mach_surface_curves(surfaces, section.leading_edge, section.axial_chord, result),
                      stage / MACH_PLOT, mach_surface_title(case.name, flow.solver, case.flow.exit_mach, result))


def drew_mach_surface(out_dir: Path) -> bool:
    """True when the recorded boundary layers drew the coupled surface Mach number."""
    return bool(reuse.load_record(out_dir).get(STAGE, {}).get("params", {}).get("mach_surface"))


def viscous_stage(case: Case, section: BladeSection, solve: StageResult, out_dir: Path,
                  plots: Plots = ALL_PLOTS, strict: bool = False,
                  fresh: tuple[Mapping[str, SurfaceFlow], RunSummary] | None = None,
                  euler: tuple | None = None) -> tuple[dict, StageResult]:
    """The boundary layers of the flow solution; reused while the solve stage is reused and
    [viscous] is unchanged. A solution without an edge velocity where the layers need one
    (EdgeVelocityUndefined) gives no boundary layers: summary.json says why (SKIPPED_KEY, a
    warning), unless ``strict`` (`bladegen bl`), which raises. ``fresh``: the surfaces and summary
    of the solve that just ran (else the stored solution is read); ``euler``: an Euler case's (mesh,
    inviscid result or None, its Passage or None), for the coupled Euler solution.
    Returns summary.json's content (with the boundary-layer keys) and the stage result."""
    start = time.perf_counter()
    key = reuse.viscous_key(case, solve.digest)
    outputs = (TABLE, "summary.json") + plots.select((PLOT,))
    reason = reuse.rerun_reason(out_dir, STAGE, key, outputs) if solve.reused else "the solve ran"
    if reason is None:
        return read_json(out_dir / "summary.json"), StageResult(STAGE, key.digest, True,
                                                                time.perf_counter() - start)
    overlaid = solve.reused and drew_mach_surface(out_dir)
    if not solve.reused:  # a new summary.json; the old boundary layers must not outlive it, should this march fail
        reuse.forget(out_dir, STAGE, keep=("summary.json",))
    if fresh is None:
        surfaces, flow, data = stored_solution(out_dir)
    else:
        surfaces, run = fresh
        flow, data = run.flow, run.to_json()
    if case.flow.exit_mach >= SUBSONIC_EXIT_MACH_MAX:
        why = (f"no boundary layers: the integral boundary layer needs an isentropic exit Mach number below "
               f"{SUBSONIC_EXIT_MACH_MAX:g} ([flow] exit_mach = {case.flow.exit_mach:g})")
        if strict:
            raise CaseError(why)
        return skip_boundary_layers(case, section, out_dir, data, why), StageResult(
            STAGE, key.digest, False, time.perf_counter() - start, reason)
    try:
        result = boundary_layers(case, section, surfaces, flow, euler=euler)
    except EdgeVelocityUndefined as error:
        if strict:
            raise
        return skip_boundary_layers(case, section, out_dir, data, f"no boundary layers: {error}"), StageResult(
            STAGE, key.digest, False, time.perf_counter() - start, reason)
    summary = {**{k: v for k, v in data.items() if k not in STAGE_KEYS}, **result.summary()}
    overlay = result.coupled is not None and plots(MACH_PLOT) and (out_dir / MACH_PLOT).exists()
    with staged_outputs(out_dir) as stage:
        write_table(result, stage / TABLE)
        write_json(summary, stage / "summary.json")
        if plots(PLOT):
            from bladegen.app.viscous.picture import plot_boundary_layer

            plot_boundary_layer(result, stage / PLOT, plot_title(case, result))
        if overlay or (overlaid and (out_dir / MACH_PLOT).exists()):
            draw_mach_surface(case, section, surfaces, flow, stage, result if overlay else None)
    reuse.record(out_dir, STAGE, key, outputs, upstream=solve.name, mach_surface=overlay)
    return summary, StageResult(STAGE, key.digest, False, time.perf_counter() - start, reason)


def skip_boundary_layers(case: Case, section: BladeSection, out_dir: Path, data: dict, why: str) -> dict:
    """summary.json (``data``, the solve's) without boundary layers and with ``why`` (SKIPPED_KEY);
    nothing recorded, so the next run tries again. Returns summary.json's content."""
    clear_boundary_layer(case, section, out_dir)
    data = {**{k: v for k, v in data.items() if k not in STAGE_KEYS}, SKIPPED_KEY: why}
    with staged_outputs(out_dir) as stage:
        write_json(data, stage / "summary.json")
    return data


def clear_boundary_layer(case: Case, section: BladeSection, out_dir: Path) -> None:
    """Remove the boundary-layer outputs and summary keys of an earlier run, and its coupled
    surface Mach number from mach_surface.png (module docstring)."""
    overlaid = drew_mach_surface(out_dir) and (out_dir / MACH_PLOT).exists()
    reuse.forget(out_dir, STAGE, keep=("summary.json",))
    path = out_dir / "summary.json"
    if not path.exists():
        return
    data = json.loads(path.read_text())
    if overlaid or any(k in data for k in STAGE_KEYS):
        with staged_outputs(out_dir) as stage:
            write_json({k: v for k, v in data.items() if k not in STAGE_KEYS}, stage / "summary.json")
            if overlaid:
                surfaces, flow, _ = stored_solution(out_dir)
                draw_mach_surface(case, section, surfaces, flow, stage)


def format_viscous(name: str, layers: ViscousSummary) -> str:
    """One line per surface of a summary's boundary-layer figures, for the console."""
    fmt = lambda v: "-" if v is None else f"{v:.3f}"
    flag = "" if layers.converged else " (NOT converged: flagged)"
    lines = [f"{name}: boundary layers at Re {layers.reynolds:.3g}, Tu {layers.turbulence_intensity:g} %, "
             f"{layers.method}: profile loss Y = {layers.profile_loss:.4f}{flag}"]
    for side in SURFACE_NAMES:
        kind = layers.transition_kind[side]
        lines.append(f"  {side:<9}transition x {fmt(layers.transition_x[side])}"
                     f"{f' ({kind})' if kind else ''}, separation x {fmt(layers.separation_x[side])}, "
                     f"in the TE region {fmt(layers.boundary_layer['trailing_edge_separation_x'][side])}, "
                     f"theta_te {layers.theta_te[side]:.5f}, delta*_te {layers.delta_star_te[side]:.5f}")
    return "\n".join(lines)
