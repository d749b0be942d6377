"""`bladegen report`: one self-contained HTML page of a case, to hand to a colleague.

The page reads top-down: the verdict (converged or not, the key figures with units, the
geometric checks passed and failed with where they fail, the profile loss when there is a
boundary layer, the warnings), the pictures, the labelled tables (geometry, mesh, flow solution,
boundary layer; rows from :mod:`.report_rows`), and the case file last. Images are embedded as
base64 data URIs, so the page references no other file. Sections appear for the outputs that
exist (a case solved with the panel method has no mesh or contours; one without [viscous] no
boundary layer).
"""

from __future__ import annotations

import base64
import html
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from bladegen.geometry_report import GeometryReport
from meshing.quality import MeshQuality
from solver.interface import SURFACE_NAMES, FlowSummary

from bladegen.app.review.compare import KeyFigures, key_figures, read_json, stale_comparison, typed
from bladegen.app.run.summary import RunSummary
from bladegen.app.review.report_rows import (
    DIMENSIONLESS,
    Row,
    boundary_layer_rows,
    boundary_layer_surface_rows,
    check_label,
    flow_rows,
    geometry_rows,
    mesh_rows,
    number,
    small,
    surface_rows,
    where,
)
from bladegen.app.run.reuse import require_current
from bladegen.app.run.atomic import staged_outputs

FIGURES = (
    ("Cascade", "cascade.png"),
    ("Surface Mach number", "mach_surface.png"),
    ("Curvature", "curvature.png"),
    ("Mach contours", "mach_contours.png"),
    ("Boundary layer", "boundary_layer.png"),
    ("Convergence", "convergence.png"),
    ("Mesh", "mesh.png"),
    ("Cubic versus quartic splines", "cubic_vs_quartic.png"),
    ("Comparison", "compare.png"),
)
"""The pictures in the order a reader wants them: caption, file."""

STYLE = """
body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em;color:#222}
h1{margin-bottom:0.1em}.subtitle{color:#555;margin-top:0}
h2{border-bottom:1px solid #ccc;padding-bottom:2px;margin-top:1.6em}
table{border-collapse:collapse;margin:0.5em 0}th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;
vertical-align:top}th{font-weight:normal;background:#f6f6f6}thead th{font-weight:bold}
td.value{text-align:right;font-variant-numeric:tabular-nums}td.unit{color:#555}
tr.fail td,tr.fail th{color:#b00000;font-weight:bold}
.verdict p{font-size:1.1em;margin:0.3em 0;padding:4px 8px;border-left:5px solid}
.verdict p.ok{border-color:#1a7f1a}.verdict p.bad{border-color:#b00000;color:#b00000}
.verdict p.warn{border-color:#c07000;color:#8a5000}
ul.warnings li{color:#8a5000}p.stale{color:#8a5000;border-left:5px solid #c07000;padding:4px 8px}
.figures{display:grid;grid-template-columns:repeat(auto-fill,minmax(500px,1fr));gap:1em}
figure{margin:0}img{max-width:100%}figcaption{text-align:center;color:#555}
pre{background:#f6f6f6;padding:0.5em;overflow-x:auto}
"""


def _text(value: Any) -> str:
    return html.escape(str(value))


def _cell(value: str) -> str:
    """A value's cell: numbers right-aligned (class "value"), words left-aligned."""
    kind = "value" if value[:1] in "+-–(0123456789" else "text"
    return f"<td class='{kind}'>{_text(value)}</td>"


def _table(rows: Iterable[Row], heading: str = "") -> str:
    """A three-column table: figure, value, unit."""
    body = "".join(f"<tr><th>{_text(r.label)}</th>{_cell(r.value)}"
                   f"<td class='unit'>{_text(r.unit)}</td></tr>" for r in rows)
    head = f"<thead><tr><th>{_text(heading)}</th><th>value</th><th>unit</th></tr></thead>" if heading else ""
    return f"<table>{head}<tbody>{body}</tbody></table>"


def _surface_table(rows: Iterable[tuple[str, list[str], str]]) -> str:
    """A table of per-surface figures: figure, suction, pressure, unit."""
    head = "<thead><tr><th>per surface</th>" + "".join(f"<th>{n}</th>" for n in SURFACE_NAMES) + \
           "<th>unit</th></tr></thead>"
    body = "".join(f"<tr><th>{_text(label)}</th>" + "".join(_cell(v) for v in values)
                   + f"<td class='unit'>{_text(unit)}</td></tr>" for label, values, unit in rows)
    return f"<table>{head}<tbody>{body}</tbody></table>"


def _image(path: Path, caption: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    return (f'<figure><img alt="{_text(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{_text(caption)}</figcaption></figure>")


def _json(path: Path) -> dict | None:
    """A JSON output if it exists (CaseError when it is damaged)."""
    return read_json(path) if path.exists() else None


def checks_table(geometry: GeometryReport) -> str:
    """Every geometric check: its verdict and, for a failed one, the points where it fails."""
    rows = []
    for name, check in geometry.checks.items():
        verdict = "pass" if check.passed else "FAIL"
        place = "" if check.passed else where(check.points()) or "(no point to name)"
        rows.append(f"<tr class='{verdict.lower()}'><th>{_text(check_label(name))}</th><td>{verdict}</td>"
                    f"<td>{_text(place)}</td></tr>")
    head = "<thead><tr><th>geometric check</th><th>verdict</th><th>where it fails, (x, y) [b]</th></tr></thead>"
    return f"<table>{head}<tbody>{''.join(rows)}</tbody></table>"


def flow_sentence(summary: FlowSummary, level: str | None) -> str:
    """The first line of the verdict: converged or not, how and on what."""
    from solver.solvers import SOLVERS

    known = summary.solver in SOLVERS.names()
    counted = "cells or panels" if not known else "cells" if SOLVERS.get(summary.solver).needs_mesh else "panels"
    on = f" ({level}, {summary.cells:,} {counted})" if level else f" ({summary.cells:,} {counted})"
    solver = summary.solver.capitalize()
    iterations = f"{summary.iterations:,} iteration{'' if summary.iterations == 1 else 's'}"
    if summary.converged:
        return f"{solver} solution converged{on}: {summary.reason}, {iterations} in {summary.wall_s:.1f} s."
    return (f"{solver} solution did NOT converge{on}: {summary.reason}, after {iterations}. Its figures below "
            f"are those of the last iteration.")


def checks_sentence(geometry: GeometryReport) -> str:
    failed = geometry.failed_checks()
    if not failed:
        return f"All {len(geometry.checks)} geometric checks pass."
    return (f"{len(failed)} of {len(geometry.checks)} geometric checks fail: "
            f"{'; '.join(check_label(n) for n in failed)} (where: in the table below).")


def key_rows(run: RunSummary | None, figures: KeyFigures | None, geometry: GeometryReport | None) -> list[Row]:
    """The figures a designer reads first: the flow's, the boundary layer's, the blade's."""
    rows = []
    summary = run.flow if run is not None else None
    if summary is not None:
        rows += [Row("exit flow angle", number(summary.exit_flow_angle_deg, ".2f"), "deg"),
                 Row("exit Mach number", number(summary.exit_mach, ".3f"), DIMENSIONLESS)]
    if figures is not None:
        outside = "" if summary is None or summary.within_range else " (partly outside the method's range)"
        rows += [Row("peak suction-surface Mach number",
                     f"{figures.peak_suction_mach:.3f} at x = {figures.peak_suction_x:.3f}{outside}",
                     DIMENSIONLESS),
                 Row("diffusion, peak to trailing-edge Mach number", number(figures.diffusion_peak_to_te, ".3f"),
                     DIMENSIONLESS)]
    if summary is not None:
        rows.append(Row("loss coefficient, inviscid (mixed out)", small(summary.loss), DIMENSIONLESS))
    if run is not None and run.viscous is not None:
        layers = run.viscous
        rows.append(Row("profile loss Y (boundary layers, mixed out)", small(layers.profile_loss), DIMENSIONLESS))
        rows.append(Row("transition x, suction / pressure",
                        " / ".join(number(layers.transition_x[n], ".3f") for n in SURFACE_NAMES), "b"))
    if summary is not None:
        rows.append(Row("mass-flow error (out - in) / in", number(summary.mass_flow_error, ".1e"), DIMENSIONLESS))
    if geometry is not None:
        rows += [Row("throat o", number(geometry.throat.value, ".5f"), "b"),
                 Row("pitch S", number(geometry.pitch, ".5f"), "b"),
                 Row("CL (Zweifel)", number(geometry.lift_coefficient, ".3f"), DIMENSIONLESS),
                 Row("maximum thickness", f"{geometry.max_thickness.value:.4f} at x = "
                                          f"{geometry.max_thickness.at.x:.3f}", "b")]
    return rows


def verdict_section(run: RunSummary | None, figures: KeyFigures | None, geometry: GeometryReport | None) -> str:
    lines = []
    if run is None:
        lines.append(("warn", "Not solved: this page shows the geometry only (bladegen run solves it)."))
    else:
        lines.append(("ok" if run.flow.converged else "bad", flow_sentence(run.flow, run.level)))
        if not run.flow.within_range:
            lines.append(("warn", "Part of the answer is outside the method's range: see the warnings below."))
    if run is not None and run.viscous is not None:
        layers = run.viscous
        method = "the coupled viscous-inviscid solution" if layers.interaction is not None else "the one-way march"
        verdict = "converged" if layers.converged else "did NOT converge"
        sentence = (f"Boundary layers (Re {layers.reynolds:,.0f}, Tu {layers.turbulence_intensity:g} %): {method} "
                    f"{verdict}; profile loss Y = {small(layers.profile_loss)}.")
        lines.append(("ok" if layers.converged else "bad", sentence))
    if geometry is not None:
        lines.append(("ok" if geometry.all_checks_passed else "bad", checks_sentence(geometry)))
    parts = ["<section class='verdict' id='verdict'><h2>Verdict</h2>"]
    parts += [f"<p class='{kind}'>{_text(text)}</p>" for kind, text in lines]
    warnings = run.warnings + ([run.hint] if run.hint else []) if run is not None else []
    if warnings:
        parts.append("<ul class='warnings'>" + "".join(f"<li>{_text(w)}</li>" for w in warnings) + "</ul>")
    rows = key_rows(run, figures, geometry)
    if rows:
        parts.append("<h3>Key figures</h3>" + _table(rows, "figure"))
    if geometry is not None:
        parts.append("<h3>Geometric checks</h3>" + checks_table(geometry))
    return "".join(parts) + "</section>"


def tables_section(geometry: GeometryReport | None, quality: MeshQuality | None, mesh: Mapping[str, Any] | None,
                   run: RunSummary | None) -> str:
    parts = []
    if geometry is not None:
        parts.append("<h2>Geometry</h2>" + _table(geometry_rows(geometry), "figure")
                     + _surface_table(surface_rows(geometry)))
    if quality is not None:
        parts.append("<h2>Mesh</h2>" + _table(mesh_rows(quality, mesh.get("level"), mesh.get("elements")), "figure"))
    if run is not None:
        parts.append("<h2>Flow solution</h2>" + _table(flow_rows(run.flow, run.level), "figure"))
    if run is not None and run.viscous is not None:
        parts.append("<h2>Boundary layer</h2>" + _table(boundary_layer_rows(run.viscous), "figure")
                     + _surface_table(boundary_layer_surface_rows(run.viscous)))
    return "".join(parts)


def build_report(case, out_dir: Path) -> str:
    """The page; CaseError when the outputs are out of date with the case file or damaged."""
    require_current(case, out_dir)
    geometry_data = _json(out_dir / "geometry.json")
    mesh = _json(out_dir / "mesh_quality.json")
    geometry = typed(out_dir / "geometry.json", geometry_data, GeometryReport.from_json)
    quality = typed(out_dir / "mesh_quality.json", mesh, MeshQuality.from_json)
    run = typed(out_dir / "summary.json", _json(out_dir / "summary.json"), RunSummary.from_json)
    figures = key_figures(case.name, out_dir) if run is not None and geometry is not None else None
    stale = stale_comparison(out_dir)
    pictures = [_image(out_dir / name, caption) for caption, name in FIGURES
                if (out_dir / name).exists() and not (stale and name == "compare.png")]
    if stale:
        pictures.append(f"<p class='stale'>{_text('The comparison (compare.png) is left out: ' + stale + '.')}</p>")
    subtitle = " · ".join(p for p in (case.description or "", str(case.directory)) if p)
    parts = [f"<h1>{_text(case.name)}: bladegen report</h1><p class='subtitle'>{_text(subtitle)}</p>",
             verdict_section(run, figures, geometry)]
    if pictures:
        parts.append("<h2>Pictures</h2><div class='figures'>" + "".join(pictures) + "</div>")
    parts.append(tables_section(geometry, quality, mesh, run))
    parts.append("<h2>Case file</h2><pre>" + _text((case.directory / "case.toml").read_text()) + "</pre>")
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>bladegen report: {_text(case.name)}</title>"
            f"<style>{STYLE}</style></head><body>{''.join(parts)}</body></html>\n")


def write_report(case, out_dir: Path) -> Path:
    page = build_report(case, out_dir)
    with staged_outputs(out_dir) as stage:
        (stage / "report.html").write_text(page)
    return out_dir / "report.html"
