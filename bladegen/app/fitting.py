"""`bladegen fit`: a coordinate case re-expressed as a parametric quartic-spline case.

The coordinate blade's points, in bladegen's frame (leading edge at the origin, axial chords:
any unit of the file works), are split at the leading edge into the two surfaces and handed to
the fitting engine (bladegen.fit). A rounded trailing edge's points are left out from where the
surfaces leave the rounding (bladegen.fit.rounding_start) and kept as the fitted circle, the surfaces
fitted ending G2 on it (bladegen.fit.engine.joined_fit); a blunt one ends the surfaces at its corners.
The new case directory gets the fitted `case.toml` (the fit quality in its comments, and the
original's flow, mesh, solver and viscous tables) and `fit/` with `fit.json` and `fit.png` (with
the paper's geometric checks of the fitted blade);
with ``solve``, the Euler surface Mach numbers of the original and the fitted blade are
compared (`fit/solve.png`, and their differences in `fit.json`).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from bladegen.analysis import geometric_checks
from bladegen.coordinate_blade import CoordinateBlade
from bladegen.errors import CaseError
from bladegen.fit import BladePoints, FitResult, fit_blade, rounding_start
from bladegen.fit.fit_picture import plot_fit

from .case import CASE_FILE, Case, load_case
from bladegen.app.run.pipeline import case_section, evaluate
from bladegen.app.run.atomic import staged_outputs

CARRIED_TABLES = ("flow", "mesh", "solver", "viscous")
"""The original case's tables the fitted case keeps."""
COMPARED_X = (0.05, 0.95)
"""Where the two blades' surface Mach numbers are compared [axial chords]: clear of the stagnation
point and of a trailing edge that the fit represents differently."""


@dataclass(frozen=True)
class MachDifference:
    """|M_fitted - M_original| of one surface over COMPARED_X, the fitted blade's isentropic Mach
    number interpolated to the original's x [-]."""

    max_abs_mach_difference: float
    mean_abs_mach_difference: float


@dataclass(frozen=True)
class FlowComparison:
    """The Euler solutions of the original and the fitted blade compared (fit.json's "solve")."""

    level: str
    x_range: tuple[float, float]
    """Where the surface Mach numbers are compared [b]."""
    original_converged: bool
    fitted_converged: bool
    original_exit_angle_deg: float
    fitted_exit_angle_deg: float
    suction: MachDifference
    pressure: MachDifference

    def to_json(self) -> dict:
        data = asdict(self)
        data["x_range"] = list(self.x_range)
        return data


@dataclass(frozen=True)
class FitOutcome:
    result: FitResult
    directory: Path
    solve: FlowComparison | None
    """The Euler comparison (levels, convergence, Mach differences), when asked for."""
    notes: tuple[str, ...] = ()
    """What the fitted case does not carry over from the original (the console warns of each)."""


def smoothing_note(case: Case, result: FitResult) -> str | None:
    """The fit takes the file's points, not the case's smoothing spline through them: with
    [blade] smoothing > 0 the throat kept is the points', and the original's smoothed blade has
    another."""
    if case.blade.smoothing <= 0.0:
        return None
    smoothed = case_section(case).throat.radius
    return (f"[blade] smoothing = {case.blade.smoothing:g} is not carried over: the fit takes the file's points "
            f"and keeps their throat o = {result.throat:.6f}, where the case's smoothed blade has "
            f"o = {smoothed:.6f}; the fit's own fairing smooths by the points' scatter instead")


def surface_points(section: CoordinateBlade) -> dict[str, np.ndarray]:
    """The file's points of each surface, leading edge first, in bladegen's frame."""
    points = section.points
    direction = np.array([np.cos(np.radians(section.inlet_angle)), np.sin(np.radians(section.inlet_angle))])
    le = int(np.argmin(points @ direction))
    upper, lower = points[: le + 1][::-1], points[le:]
    return {"suction": upper, "pressure": lower} if section.suction_is_upper else {"suction": lower, "pressure": upper}


def blade_points(case: Case) -> BladePoints:
    """What the fitting engine takes from a coordinate case."""
    if case.kind != "coordinates":
        raise CaseError(f"{case.source}: bladegen fit takes a coordinate case ([blade] coordinates); this case "
                        f"is already a quartic-spline blade")
    section = case_section(case)
    points = surface_points(section)
    rounded = section.suction.loop.periodic if section.closure is None else section.closure.kind == "rounded"
    start = rounding_start(points["suction"], points["pressure"]) if rounded else None
    return BladePoints(points["suction"], points["pressure"], section.pitch, section.inlet_angle,
                       section.exit_angle, trailing_edge_start=start)


def rounding_that_keeps_the_fit(result: FitResult, case: Case) -> FitResult:
    """``result``, or with the file's rounding left out (its note saying why) when the case written with
    the rounding kept leaves the fitted points by more than the fit itself does: the written blade must
    be the fitted one. The bound per surface is the larger of the tolerance and the fit's own largest
    deviation. The fit solves the joined blade itself (bladegen.fit.engine.joined_fit), so this is the
    check that the case text builds what the fit measured; before it did (the splines fitted wedge-ended,
    then ended on the circle) the real A2 file (tests/helpers/real_blade.py) was written 3.2e-3 b off on
    the suction side and 1.1e-3 b on the pressure side against the fit's 3.2e-4, and the rounding was
    left out."""
    import dataclasses
    import tomllib

    from bladegen.fit.projection import project

    from .case import parse_case

    if result.rounding is None:
        return result
    kept = case_section(parse_case(tomllib.loads(result.case_toml(case.name)), "fitted case", case.directory))
    for name in ("suction", "pressure"):
        points = result.points[name]
        distance = np.abs(project(kept.designed_surface(name), points).distance)
        bound = max(result.tolerance, getattr(result, name).quality.max_deviation)
        worst = int(np.argmax(distance))
        if distance[worst] > bound:
            note = (f"keeping it moves the {name} surface up to {distance[worst]:.2g} b from the fitted points "
                    f"(at x = {points[worst, 0]:.3f}; the fit itself is within {bound:.2g} b): the spline's end "
                    f"on the circle reshapes its last segment; the rounding is left out and the surfaces end "
                    f"where it begins")
            return dataclasses.replace(result, rounding=None, rounding_throat=None, rounding_note=note)
    return result


def fitted_case_text(result: FitResult, case: Case) -> str:
    """The fitted case.toml: the fitted blade (FitResult.case_document) and the original's flow,
    mesh, solver and viscous tables, with their comments, written by tomlkit."""
    import tomlkit

    name = f"{case.name}_fitted"
    description = f"{case.name} ({case.blade.coordinates.name}) re-expressed as quartic splines by bladegen fit"
    document = result.case_document(name, description)
    original = tomlkit.parse((case.directory / CASE_FILE).read_text(encoding="utf-8-sig"))
    for table in CARRIED_TABLES:
        if table in original:
            document[table] = original[table]
    return tomlkit.dumps(document)


def compare_flows(original: Case, fitted: Case, level: str) -> tuple[FlowComparison, dict]:
    """(the Euler comparison for fit.json, the surface Mach numbers for the plot)."""
    before, after = (evaluate(case, "euler", level).solution for case in (original, fitted))
    differences, curves = {}, {}
    for surface in ("suction", "pressure"):
        a, b = before.surfaces[surface], after.surfaces[surface]
        inside = (a.x > COMPARED_X[0]) & (a.x < COMPARED_X[1])
        order = np.argsort(b.x)
        difference = np.interp(a.x[inside], b.x[order], b.mach_is[order]) - a.mach_is[inside]
        differences[surface] = MachDifference(float(np.max(np.abs(difference))), float(np.mean(np.abs(difference))))
        curves[surface] = (a, b, a.x[inside], difference)
    comparison = FlowComparison(level, COMPARED_X, before.summary.converged, after.summary.converged,
                                before.summary.exit_flow_angle_deg, after.summary.exit_flow_angle_deg,
                                differences["suction"], differences["pressure"])
    return comparison, curves


def plot_comparison(curves: dict, path: Path, title: str) -> None:
    from bladegen.pyplot import plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True, gridspec_kw={"height_ratios": (2, 1)})
    for surface, (a, b, x, difference) in curves.items():
        line, = top.plot(a.x, a.mach_is, label=f"original {surface}")
        top.plot(b.x, b.mach_is, "--", color=line.get_color(), label=f"fitted {surface}")
        bottom.plot(x, difference, color=line.get_color(), label=surface)
    top.set_ylabel("isentropic surface Mach number")
    bottom.set_ylabel("fitted - original")
    bottom.set_xlabel("x / b")
    top.set_title(title, fontsize=10)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fit_case(case: Case, new_dir: Path, tolerance: float, nodes: int | None, solve: bool = False) -> FitOutcome:
    """Fit ``case`` and write the new case directory (atomically: nothing is left on failure)."""
    new_dir = Path(new_dir)
    if new_dir.exists() and (not new_dir.is_dir() or any(new_dir.iterdir())):
        raise CaseError(f"{new_dir}: exists and is not an empty directory; choose a new directory for the fitted "
                        f"case (--out)")
    result = rounding_that_keeps_the_fit(fit_blade(blade_points(case), tolerance, nodes), case)
    text = fitted_case_text(result, case)
    comparison = None
    with staged_outputs(new_dir) as stage:
        (stage / CASE_FILE).write_text(text)
        fitted = load_case(stage)  # the text is a valid case that builds the fitted blade
        checks = geometric_checks(case_section(fitted))
        (stage / "fit").mkdir()
        failed = [name for name, check in checks.items() if not check.passed]
        plot_fit(result, stage / "fit" / "fit.png",
                 title=f"{case.name}: points and the fitted blade; the paper's checks: "
                       + (f"failed {', '.join(failed)}" if failed else "all passed"))
        report = result.report()
        report["checks"] = {name: check.passed for name, check in checks.items()}
        notes = tuple(note for note in (smoothing_note(case, result),) if note is not None)
        report["notes"] = list(notes)
        if solve:
            comparison, curves = compare_flows(case, fitted, case.mesh.level)
            plot_comparison(curves, stage / "fit" / "solve.png",
                            f"{case.name}: Euler ({case.mesh.level} mesh), original and fitted blade")
            report["solve"] = comparison.to_json()
        (stage / "fit" / "fit.json").write_text(json.dumps(report, indent=2) + "\n")
    return FitOutcome(result, new_dir, comparison, notes)
