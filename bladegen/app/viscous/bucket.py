"""`bladegen bucket`: profile loss against incidence (the loss bucket) of one blade, coupled.

The blade is designed once and kept: its pitch, stagger and shape stay as designed, and only the
inlet flow angle changes, alpha1 = alpha1_design + i for each incidence i [deg]. (A `sweep` over
`cascade.inlet_angle` designs another blade at each point: with `lift_coefficient` given, the
pitch follows from alpha1, S = CL b / (2 cos^2 alpha2 |tan alpha1 - tan alpha2|), so it is not an
incidence sweep.) Each point is solved in memory (bladegen.app.run.pipeline.evaluate with the
blade's variant) and its boundary layers computed from the case's [viscous] table
(bladegen.app.viscous.inputs.boundary_layers: coupled on the panel method, the default solver
here, as only it couples). Each point gets one status:

- ``converged``: the flow and the boundary layers (their coupling) converged, and neither layer
  separates for good upstream of its trailing-edge region (a laminar bubble that reattaches is
  allowed);
- ``stalled``: converged, but a layer separates upstream of the trailing-edge region without
  reattaching (a turbulent separation, or a laminar one that does not reattach): the loss of an
  open separation, which the integral method only estimates;
- ``not converged``: the flow or the coupling did not converge; its figures are flagged;
- ``failed``: no boundary layer could be made (the reason is recorded).

Outputs in ``OUT/bucket/``: ``bucket.csv`` and ``bucket.json`` (one row per incidence: the inlet
angle, status, reason, Y, exit flow angle, transition and separation x per surface, coupling
iterations) and ``bucket.png`` (Y, the exit flow angle and the transition points against
incidence; only converged points are joined by the curve, stalled ones are open markers, not
converged ones crosses, failed ones grey bands, and the incidences where the layers stall are
shaded).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bladegen.errors import CaseError
from solver.interface import SURFACE_NAMES, FlowInputError

from bladegen.app.case import Case
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.run.pipeline import case_section, evaluate
from bladegen.app.run.writers import write_csv, write_json
from bladegen.app.viscous.inputs import ViscousResult, boundary_layers

DEFAULT_SOLVER = "panel"
"""The solver of the bucket: the one the boundary layers couple to."""
MAX_INLET_ANGLE = 80.0
"""Largest |alpha1| of a point [deg]."""
MAX_POINTS = 200
STATUSES = ("converged", "stalled", "not converged", "failed")


@dataclass(frozen=True)
class BucketPoint:
    """One incidence of the loss bucket (module docstring)."""

    incidence: float
    """i = alpha1 - alpha1_design [deg]."""
    inlet_angle: float
    """alpha1 [deg]."""
    status: str
    """One of STATUSES."""
    reason: str
    """Why it is not converged, stalled or failed ('' when converged)."""
    profile_loss: float | None = None
    """Mixed-out total-pressure loss coefficient Y [-]; None when failed."""
    exit_flow_angle_deg: float | None = None
    transition_x_suction: float | None = None
    """Axial position of transition [b] (None: laminar to the end, or failed)."""
    transition_x_pressure: float | None = None
    separation_x_suction: float | None = None
    """First separation upstream of the trailing-edge region [b], None when none."""
    separation_x_pressure: float | None = None
    method: str | None = None
    """"coupled (panel)" or "one-way march"."""
    iterations: int | None = None
    """Newton iterations of the coupling (None for the one-way march)."""

    def to_json(self) -> dict:
        return dataclasses.asdict(self)


def parse_incidence(text: str) -> np.ndarray:
    """``--incidence LO:HI:N``: N incidences from LO to HI [deg] (np.linspace)."""
    expected = f"expected LO:HI:N in degrees, e.g. -10:10:11 (LO <= HI, 1 <= N <= {MAX_POINTS})"
    fields = text.split(":")
    try:
        if len(fields) != 3:
            raise ValueError
        lo, hi, count = float(fields[0]), float(fields[1]), int(fields[2])
    except ValueError:
        raise CaseError(f"--incidence {text!r}: {expected}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi < lo or not 1 <= count <= MAX_POINTS or \
            (count > 1 and hi == lo):
        raise CaseError(f"--incidence {text!r}: {expected}")
    return np.linspace(lo, hi, count)


def at_exit_mach(case: Case, exit_mach: float | None) -> Case:
    """The case at another isentropic exit Mach number (``--exit-mach``; None: as it is)."""
    if exit_mach is None:
        return case
    try:
        return dataclasses.replace(case, flow=dataclasses.replace(case.flow, exit_mach=exit_mach))
    except FlowInputError as error:
        raise CaseError(f"--exit-mach {exit_mach:g}: {error}") from None


def stall(result: ViscousResult) -> str | None:
    """Why the layers stall (a separation upstream of the trailing-edge region that does not
    reattach), None when they do not."""
    notes = []
    for name in SURFACE_NAMES:
        layer, x = result.surface(name), result.separation_x(name)
        if x is None:
            continue
        reattached = layer.reattachment_x is not None and layer.turbulent_separation_x is None
        if not reattached:
            notes.append(f"{name} layer separates at x = {x:.3f} without reattaching")
    return "; ".join(notes) or None


def point_of(incidence: float, inlet_angle: float, result: ViscousResult, flow_converged: bool,
             flow_reason: str) -> BucketPoint:
    """The bucket point of one solved incidence."""
    summary = result.summary()
    if not flow_converged:
        status, reason = "not converged", f"the flow solution did not converge ({flow_reason})"
    elif not result.converged:
        status = "not converged"
        reason = (f"the coupling did not converge ({result.coupled.message})" if result.coupled is not None
                  and not result.coupled.converged else "the boundary-layer march flagged a station")
    else:
        reason = stall(result) or ""
        status = "stalled" if reason else "converged"
    per = lambda key, side: summary[key][side]
    return BucketPoint(
        incidence, inlet_angle, status, reason, result.profile_loss, result.conditions.exit_angle,
        per("transition_x", "suction"), per("transition_x", "pressure"), per("separation_x", "suction"),
        per("separation_x", "pressure"), result.method, None if result.coupled is None else result.coupled.iterations)


def solve_bucket(case: Case, incidences: np.ndarray, solver: str = DEFAULT_SOLVER, level: str | None = None,
                 progress=lambda point: None) -> list[BucketPoint]:
    """The loss bucket of ``case`` at ``incidences`` [deg] (module docstring); ``progress(point)``
    after each point."""
    if case.viscous is None:
        raise CaseError(f"{case.source}: no [viscous] table: the loss bucket needs reynolds and turbulence_intensity")
    section = case_section(case)
    design = section.inlet_angle
    bad = [i for i in incidences if abs(design + i) > MAX_INLET_ANGLE]
    if bad:
        raise CaseError(f"--incidence: {bad[0]:g} deg makes the inlet angle {design + bad[0]:g} deg (the design's "
                        f"{design:g} deg plus the incidence); allowed |inlet angle| <= {MAX_INLET_ANGLE:g} deg")
    points = []
    for incidence in incidences:
        alpha1 = float(design + incidence)
        variant = dataclasses.replace(section, inlet_angle=alpha1)
        try:
            run = evaluate(case, solver, level, section=variant)
            result = boundary_layers(case, variant, run.solution.surfaces, run.solution.summary)
        except CaseError as error:
            point = BucketPoint(float(incidence), alpha1, "failed", str(error))
        else:
            flow = run.solution.summary
            point = point_of(float(incidence), alpha1, result, flow.converged, flow.reason)
        points.append(point)
        progress(point)
    return points


COLUMNS = tuple(f.name for f in dataclasses.fields(BucketPoint))


def write_bucket(case: Case, points: list[BucketPoint], root: Path, title: str, plots: bool = True) -> None:
    """bucket.csv, bucket.json and (``plots``) bucket.png into ``root``, atomically."""
    fmt = lambda v: "" if v is None else (f"{v:.10g}" if isinstance(v, float) else str(v))
    with staged_outputs(root) as stage:
        write_csv(stage / "bucket.csv", COLUMNS, ([fmt(getattr(p, c)) for c in COLUMNS] for p in points))
        write_json({"case": case.name, "design_inlet_angle": points[0].inlet_angle - points[0].incidence,
                    "reynolds": case.viscous.reynolds, "turbulence_intensity": case.viscous.turbulence_intensity,
                    "exit_mach": case.flow.exit_mach, "points": [p.to_json() for p in points]},
                   stage / "bucket.json")
        if plots:
            from bladegen.app.viscous.bucket_picture import plot_bucket

            plot_bucket(points, stage / "bucket.png", title)


def format_bucket(points: list[BucketPoint]) -> str:
    """The console table of the bucket."""
    cell = lambda v, spec, w: f"{'-' if v is None else format(v, spec):>{w}}"
    head = f"{'incid':>7}{'alpha1':>8}{'Y':>9}{'exit deg':>10}{'x_tr s':>8}{'x_tr p':>8}{'x_sep s':>9}" \
           f"{'x_sep p':>9}  status"
    lines = [head, "-" * (len(head) + 12)]
    for p in points:
        lines.append(f"{p.incidence:>7.2f}{p.inlet_angle:>8.2f}{cell(p.profile_loss, '.4f', 9)}"
                     f"{cell(p.exit_flow_angle_deg, '.2f', 10)}{cell(p.transition_x_suction, '.3f', 8)}"
                     f"{cell(p.transition_x_pressure, '.3f', 8)}{cell(p.separation_x_suction, '.3f', 9)}"
                     f"{cell(p.separation_x_pressure, '.3f', 9)}  {p.status}"
                     + (f": {p.reason}" if p.reason and p.status != "failed" else ""))
    for p in points:
        if p.status == "failed":
            lines.append(f"incidence {p.incidence:g} deg failed: {p.reason}")
    return "\n".join(lines)


def run_bucket(case: Case, out: Path, incidences: np.ndarray, solver: str | None, level: str | None,
               plots: bool = True, progress=lambda point: None) -> tuple[list[BucketPoint], Path, float]:
    """Solve and write the bucket into ``out/bucket``; (points, directory, seconds)."""
    start = time.perf_counter()
    solver = solver or DEFAULT_SOLVER
    points = solve_bucket(case, incidences, solver, level, progress)
    v = case.viscous
    title = (f"{case.name}: loss bucket, {solver} {level or case.mesh.level}, exit Mach {case.flow.exit_mach:g}, "
             f"Re {v.reynolds:.3g}, Tu {v.turbulence_intensity:g} %")
    root = Path(out) / "bucket"
    write_bucket(case, points, root, title, plots)
    return points, root, time.perf_counter() - start
