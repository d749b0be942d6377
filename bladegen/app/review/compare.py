"""Compare solved cases: overlaid surface Mach, curvature and blade shapes, and key figures.

Reads each case's outputs (surface.csv, blade.csv, summary.json, geometry.json) and writes
compare.png, compare.csv (the plotted data side by side, one column block per case and surface)
and compare.json (the key-figure table, also printed, and the sources: each case's output folder
and the digest of its stage record, so a report knows when a compared case was run again).
Key figures: peak suction-surface isentropic Mach number and its x; diffusion from the peak to
the trailing edge (M_peak - M_TE, the last finite value); exit flow angle; loss; throat; CL (the
tangential lift coefficient on the axial chord, which is Zweifel's coefficient); and for cases
with [viscous] the profile loss, theta_te and the transition x of each surface (None, printed
"-", otherwise), the method that gave them (coupled or the one-way march) and whether it converged;
the printed table ends with each case's profile loss against the first case's (the difference and
its per cent), a flagged (not converged) one marked.
"""

from __future__ import annotations

import csv
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from bladegen.errors import CaseError
from bladegen.geometry_report import GeometryReport

from bladegen.app.run.summary import RunSummary
from bladegen.app.run.reuse import load_record, require_current
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.run.writers import write_csv, write_json


def _damaged(path: Path, what: str) -> CaseError:
    return CaseError(f"{path}: damaged or incomplete ({what}); run the case again to rewrite it")


def read_columns(path: Path) -> dict[str, dict[str, np.ndarray]]:
    """A surface-keyed CSV (first column `surface`) as {surface: {column: array}}; CaseError when
    it is missing or damaged (a row of the wrong length, a value that is not a number)."""
    try:
        with open(path) as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = list(reader)
    except OSError as error:
        raise CaseError(f"{path}: cannot read it ({error.strerror}); run the case first") from None
    if not header or header[0] != "surface" or not rows:
        raise _damaged(path, "no header 'surface,...' or no rows")
    out: dict[str, dict[str, list]] = {}
    for number, row in enumerate(rows, start=2):
        if len(row) != len(header):
            raise _damaged(path, f"line {number} has {len(row)} values, the header {len(header)}")
        block = out.setdefault(row[0], {})
        for key, value in zip(header[1:], row[1:]):
            try:
                block.setdefault(key, []).append(float(value))
            except ValueError:
                raise _damaged(path, f"line {number}: {key} = {value!r} is not a number") from None
    return {s: {k: np.array(v) for k, v in cols.items()} for s, cols in out.items()}


def read_json(path: Path) -> dict:
    """A JSON output; CaseError when it is missing or damaged."""
    try:
        data = json.loads(path.read_text())
    except OSError as error:
        raise CaseError(f"{path}: cannot read it ({error.strerror}); run the case first") from None
    except ValueError as error:
        raise _damaged(path, f"not JSON: {error}") from None
    if not isinstance(data, dict) or not data:
        raise _damaged(path, f"{'an empty' if data == {} else 'not a'} JSON object")
    return data


def typed(path: Path, data: dict | None, loader):
    """``loader(data)`` (an output read back typed, e.g. RunSummary.from_json), None without data;
    CaseError naming the file when a field is missing or malformed."""
    if not data:
        return None
    try:
        return loader(data)
    except (KeyError, TypeError, ValueError) as error:
        raise CaseError(f"{path}: damaged or incomplete ({type(error).__name__}: {error}); run the case again "
                        f"to rewrite it") from None


@dataclass(frozen=True)
class KeyFigures:
    """One row of the comparison: a solved case's key figures (module docstring); the
    boundary-layer figures are None for a case without [viscous]."""

    case: str
    solver: str
    converged: bool
    within_range: bool
    """False when part of the solution is outside its method's range."""
    peak_suction_mach: float
    """Largest finite isentropic Mach number on the suction surface [-]."""
    peak_suction_x: float
    """Where it is [b]."""
    diffusion_peak_to_te: float
    """M_peak - M_TE (the last finite value) [-]."""
    exit_flow_angle_deg: float
    loss: float
    """Mixed-out inviscid loss coefficient [-]."""
    throat: float
    """Throat o [b]."""
    lift_coefficient: float
    """Zweifel coefficient [-]."""
    profile_loss: float | None
    theta_te_suction: float | None
    """Momentum thickness at the trailing edge [b]."""
    theta_te_pressure: float | None
    transition_x_suction: float | None
    """Axial position of transition [b], None where the layer stays laminar or has none."""
    transition_x_pressure: float | None
    viscous_method: str | None = None
    """"coupled (panel)" or "one-way march" (summary.json boundary_layer.interaction_method)."""
    viscous_converged: bool | None = None
    """False when the boundary layers or their coupling did not converge (their figures are flagged)."""

    def to_json(self) -> dict:
        return asdict(self)


def key_figures(name: str, out_dir: Path) -> KeyFigures:
    """The key figures of the case solved into ``out_dir``; CaseError when an output is damaged."""
    surface = read_columns(out_dir / "surface.csv")["suction"]
    summary = typed(out_dir / "summary.json", read_json(out_dir / "summary.json"), RunSummary.from_json)
    geometry = typed(out_dir / "geometry.json", read_json(out_dir / "geometry.json"), GeometryReport.from_json)
    finite = np.isfinite(surface["mach_is"])
    mach, x = surface["mach_is"][finite], surface["x"][finite]
    peak = int(np.argmax(mach))
    flow, layers = summary.flow, summary.viscous

    def per_side(key: str, side: str) -> float | None:
        return None if layers is None else getattr(layers, key)[side]

    return KeyFigures(
        case=name, solver=flow.solver, converged=flow.converged, within_range=flow.within_range,
        peak_suction_mach=float(mach[peak]), peak_suction_x=float(x[peak]),
        diffusion_peak_to_te=float(mach[peak] - mach[-1]), exit_flow_angle_deg=flow.exit_flow_angle_deg,
        loss=flow.loss, throat=geometry.throat.value, lift_coefficient=geometry.lift_coefficient,
        profile_loss=None if layers is None else layers.profile_loss,
        theta_te_suction=per_side("theta_te", "suction"), theta_te_pressure=per_side("theta_te", "pressure"),
        transition_x_suction=per_side("transition_x", "suction"),
        transition_x_pressure=per_side("transition_x", "pressure"),
        viscous_method=None if layers is None else layers.method,
        viscous_converged=None if layers is None else layers.converged)


OUTSIDE_RANGE_MARK = "*"
"""Marks a figure of a solution partly outside its method's range (the panel method at high Mach)."""
FLAGGED_MARK = "!"
"""Marks a profile loss whose boundary layers or coupling did not converge."""


def _cell(value, width: int, spec: str) -> str:
    """``value`` formatted by ``spec`` and right-aligned in ``width``; "-" for None."""
    return f"{'-' if value is None else format(value, spec):>{width}}"


def format_table(rows: list[KeyFigures]) -> str:
    head = f"{'case':<16}{'solver':<8}{'M peak':>8}{'x peak':>8}{'M pk-TE':>9}{'exit deg':>10}{'loss':>9}" \
           f"{'throat':>9}{'CL':>7}{'Y prof':>8}{'th_te s':>9}{'th_te p':>9}{'x_tr s':>8}{'x_tr p':>8}"
    lines = [head, "-" * len(head)]
    for r in rows:
        peak = f"{r.peak_suction_mach:.3f}" + (OUTSIDE_RANGE_MARK if not r.within_range else "")
        lines.append(
            f"{r.case:<16}{r.solver:<8}{peak:>8}{r.peak_suction_x:>8.3f}"
            f"{r.diffusion_peak_to_te:>9.3f}{r.exit_flow_angle_deg:>10.2f}{r.loss:>9.1e}"
            f"{_cell(r.throat, 9, '.4f')}{_cell(r.lift_coefficient, 7, '.3f')}"
            f"{_loss_cell(r)}{_cell(r.theta_te_suction, 9, '.5f')}"
            f"{_cell(r.theta_te_pressure, 9, '.5f')}{_cell(r.transition_x_suction, 8, '.3f')}"
            f"{_cell(r.transition_x_pressure, 8, '.3f')}"
        )
    if any(not r.within_range for r in rows):
        lines.append(f"{OUTSIDE_RANGE_MARK} partly outside the method's range (the case's warnings say where): "
                     f"its Mach numbers there are not to be trusted")
    if any(r.viscous_converged is False for r in rows):
        lines.append(f"{FLAGGED_MARK} the boundary layers or their coupling did not converge: that profile loss is "
                     f"flagged, not an answer")
    lines += loss_differences(rows)
    return "\n".join(lines)


def _loss_cell(r: KeyFigures) -> str:
    """The profile loss's cell, marked when flagged."""
    if r.profile_loss is None:
        return _cell(None, 8, "")
    return f"{format(r.profile_loss, '.4f') + (FLAGGED_MARK if r.viscous_converged is False else ''):>8}"


def loss_differences(rows: list[KeyFigures]) -> list[str]:
    """Lines of each case's profile loss Y against the first case with one: Y, its method, and
    Y - Y_first with its per cent of Y_first where both come from the same method (a coupled Y
    and a one-way one differ by 19-31 % on the same blade, measured: their difference says nothing
    of the blades); none with fewer than two such cases."""
    with_loss = [r for r in rows if r.profile_loss is not None]
    if len(with_loss) < 2:
        return []
    first = with_loss[0]
    lines = [f"profile loss Y against {first.case}:"]
    for r in with_loss:
        flag = "" if r.viscous_converged is not False else ", NOT converged"
        if r is first:
            diff = ""
        elif r.viscous_method != first.viscous_method:
            diff = f": not compared, another method than {first.case}'s"
        else:
            diff = (f": {r.profile_loss - first.profile_loss:+.4f} "
                    f"({100 * (r.profile_loss / first.profile_loss - 1):+.1f} %)")
        lines.append(f"  {r.case:<16}Y = {r.profile_loss:.4f} ({r.viscous_method}{flag}){diff}")
    return lines


def _write_side_by_side(blocks: dict[str, np.ndarray], path: Path) -> None:
    names = list(blocks)
    length = max(v.size for v in blocks.values())
    write_csv(path, names, ([f"{blocks[n][i]:.10g}" if i < blocks[n].size else "" for n in names]
                            for i in range(length)))


def outputs_digest(out_dir: Path) -> str:
    """What a case's outputs were made from: a digest of the stage keys of its stage record
    (bladegen.app.run.reuse), which change with every input and code change of a stage."""
    import hashlib

    keys = {stage: entry["digest"] for stage, entry in load_record(out_dir).items()}
    return hashlib.sha256(json.dumps(keys, sort_keys=True).encode()).hexdigest()


def stale_comparison(target: Path) -> str | None:
    """Why compare.png in ``target`` no longer shows the cases' current outputs (a compared case
    edited and run again, its outputs gone, or a compare.json that does not say what it was made
    from), or None when it does (or there is no comparison)."""
    if not (target / "compare.png").exists():
        return None
    try:
        sources = json.loads((target / "compare.json").read_text())["sources"]
        changed = [s["name"] for s in sources if outputs_digest(Path(s["outputs"])) != s["stages"]]
    except (OSError, ValueError, KeyError, TypeError):
        return "compare.json is missing or damaged, so it cannot be told which outputs the comparison shows"
    if not changed:
        return None
    return (f"{', '.join(changed)} {'was' if len(changed) == 1 else 'were'} run again since the comparison was made "
            f"(its outputs changed); run `bladegen compare` on the cases again")


def compare_cases(cases, out_dirs, target: Path) -> list[KeyFigures]:
    """Write compare.png, compare.csv and compare.json into target; return the key figures."""
    rows, blocks = [], {}
    names = [case.name for case in cases]
    labels = [name if names.count(name) == 1 else f"{name} ({case.directory.name})" for name, case in zip(names, cases)]
    for case, out in zip(cases, out_dirs):
        require_current(case, Path(out))
    from bladegen.pyplot import plt  # the readers above serve other stages without pictures

    fig, (ax_m, ax_c, ax_b) = plt.subplots(3, 1, figsize=(8, 12))
    for label, out in zip(labels, out_dirs):
        out = Path(out)
        surfaces = read_columns(out / "surface.csv")
        blade = read_columns(out / "blade.csv")
        rows.append(key_figures(label, out))
        colour = None
        for surface, style in (("suction", "-"), ("pressure", "--")):
            s, b = surfaces[surface], blade[surface]
            line, = ax_m.plot(s["x"], s["mach_is"], style, color=colour, label=f"{label} {surface}")
            colour = line.get_color()
            ax_c.plot(b["x"], b["curvature"], style, color=colour, label=f"{label} {surface}")
            ax_b.plot(b["x"], b["y"], color=colour, label=label if surface == "suction" else None)
            for column in ("x", "mach_is", "p_over_p01"):
                blocks[f"{label}_{surface}_{column}"] = s[column]
            for column in ("x", "y", "curvature"):
                blocks[f"{label}_{surface}_blade_{column}"] = b[column]
    ax_m.set_ylabel("isentropic surface Mach number")
    ax_m.set_title("Surface Mach number (solid: suction, dashed: pressure)")
    # y range from the surfaces away from the nose (x beyond 5 % of the chord), where |C| is O(1)
    x_all = np.concatenate([v for k, v in blocks.items() if k.endswith("blade_x")])
    c_all = np.concatenate([v for k, v in blocks.items() if k.endswith("blade_curvature")])
    away = x_all > x_all.min() + 0.05 * (x_all.max() - x_all.min())
    lo, hi = c_all[away].min(), c_all[away].max()
    pad = 0.15 * (hi - lo)
    ax_c.set_ylim(lo - pad, hi + pad)
    ax_c.set_ylabel("curvature C [1/b]")
    ax_c.set_title("Curvature (leading-edge nose off scale)")
    ax_b.set_aspect("equal", adjustable="datalim")
    ax_b.set_ylabel("y / b")
    ax_b.set_title("Blade shapes")
    for ax in (ax_m, ax_c, ax_b):
        ax.set_xlabel("x / b")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    with staged_outputs(target) as stage:
        fig.savefig(stage / "compare.png", dpi=110)
        _write_side_by_side(blocks, stage / "compare.csv")
        sources = [{"name": label, "outputs": str(Path(out).resolve()), "stages": outputs_digest(Path(out))}
                   for label, out in zip(labels, out_dirs)]
        write_json({"cases": [r.to_json() for r in rows], "table": format_table(rows), "sources": sources},
                   stage / "compare.json")
    plt.close(fig)
    return rows
