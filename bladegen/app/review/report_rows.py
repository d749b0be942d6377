"""The labelled rows of report.html: each figure of a case with its unit and sensible digits.

A row is (label, value as text, unit). Units: lengths in axial chords b (the blade's frame,
also for a coordinate blade, whose file is rescaled to b = 1), angles in degrees from the axial
direction, "-" for a dimensionless number, "" for a text or a count. Numbers are read from the
typed reports (:class:`~bladegen.geometry_report.GeometryReport`,
:class:`~meshing.quality.MeshQuality`, :class:`~solver.interface.FlowSummary`) where they
exist; the boundary layer's figures are those summary.json holds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import singledispatch
from typing import Any

from bladegen.geometry_report import DesignFigures, Extreme, FileFigures, GeometryReport
from meshing.quality import MeshQuality
from solver.interface import SURFACE_NAMES, FlowSummary

from bladegen.app.run.sequencing import SEQUENCED_KEY, ladder_text
from bladegen.app.viscous.summary import ViscousSummary

NONE = "–"
"""What a row shows where there is no value (a direct solve's residual drop, no separation)."""
DIMENSIONLESS = "-"


@dataclass(frozen=True)
class Row:
    """One labelled figure: its value as text and its unit."""

    label: str
    value: str
    unit: str = ""


def number(value: Any, spec: str) -> str:
    """``value`` by the format ``spec``; NONE for None, "not measured" for NaN, yes/no for a bool."""
    if value is None:
        return NONE
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float) and math.isnan(value):
        return "not measured"
    return format(value, spec)


def small(value: float | None) -> str:
    """A coefficient that may be tiny (a loss, an error): 4 decimals, or 2 significant digits
    in powers of ten below 1e-3."""
    if value is None or not isinstance(value, (int, float)) or value == 0 or abs(value) >= 1e-3:
        return number(value, ".4f")
    return number(value, ".1e")


def point(x: float, y: float) -> str:
    return f"({x:.3f}, {y:.3f})"


def where(points: Sequence[tuple[float, float]], most: int = 4) -> str:
    """The first ``most`` points as (x, y) [b], and how many more there are."""
    text = ", ".join(point(x, y) for x, y in points[:most])
    return text + (f" and {len(points) - most} more" if len(points) > most else "")


def _extreme(extreme: Extreme, spec: str) -> str:
    return f"{extreme.value:{spec}} at x = {extreme.at.x:.3f}"


def check_label(name: str) -> str:
    """A check's name as a phrase: 'suction convex'."""
    return name.replace("_", " ")


def geometry_rows(report: GeometryReport) -> list[Row]:
    """The cascade, the throat and the blade's figures, the same for every blade, then those of its kind."""
    throat = report.throat
    rows = [
        Row("blade", report.details.description),
        Row("pitch S", number(report.pitch, ".5f"), "b"),
        Row("inlet flow angle alpha1", number(report.inlet_angle, ".2f"), "deg"),
        Row("exit flow angle alpha2", number(report.exit_angle, ".2f"), "deg"),
        Row("deflection", number(report.deflection_deg, ".2f"), "deg"),
        Row("turning", report.turning),
        Row("CL (tangential lift on the axial chord, Zweifel)", number(report.lift_coefficient, ".4f"), DIMENSIONLESS),
        Row("throat o (nearest distance from the neighbour's trailing edge)", number(throat.value, ".5f"), "b"),
        Row("throat o as designed", number(throat.design, ".5f") if throat.design is not None else "measured only",
            "b"),
        Row("throat line off perpendicular", number(throat.perpendicularity_error_deg, ".1e"), "deg"),
        Row("blade area", number(report.blade_area, ".5f"), "b²"),
        Row("maximum thickness", _extreme(report.max_thickness, ".4f"), "b"),
        Row("trailing-edge wedge angle", number(report.trailing_edge_wedge_deg, ".2f"), "deg"),
    ]
    if throat.node is not None:
        rows.append(Row("suction node on the throat circle", f"P{throat.node}, moved "
                        f"{number(throat.node_moved_by, '.4f')} from its guess", "b"))
    if report.stagger is not None:
        rows.append(Row("stagger", number(report.stagger, ".2f"), "deg"))
    return rows + kind_rows(report.details)


@singledispatch
def kind_rows(details) -> list[Row]:
    """The figures only one kind of blade has (GeometryReport.details), one function per kind."""
    raise TypeError(f"no report rows for {type(details).__name__}")


@kind_rows.register
def _(details: DesignFigures) -> list[Row]:
    """The leading-edge radii of a design."""
    return [Row(f"{name} leading-edge radius", number(radius, ".4f"), "b")
            for name, radius in details.leading_edge_radius.items()]


@kind_rows.register
def _(details: FileFigures) -> list[Row]:
    """The file, its points and the trailing-edge closure of a coordinate blade."""
    reversed_note = ", points reversed (given clockwise)" if details.points_reversed else ""
    rows = [Row("coordinate file", str(details.source)),
            Row("input points", f"{details.input_points:,}"),
            Row("file layout", f"{details.layout}{reversed_note}"),
            Row("axial chord in the file's unit", number(details.frame["axial_chord"], ".6g"), "file unit"),
            Row("upper surface", details.upper_surface),
            Row("exit flow angle from", details.exit_angle_source)]
    closure = details.trailing_edge_closure
    if closure:
        how = " (by default)" if details.trailing_edge_closure_automatic else ""
        rows += [Row("trailing edge", f"{closure['kind']}, closed by a wedge {closure['length_ratio']:g} "
                                      f"thicknesses long{how}"),
                 Row("trailing-edge thickness where the flow leaves it", number(closure["thickness"], ".5f"), "b"),
                 Row("closure wedge angle", number(closure["wedge_angle_deg"], ".2f"), "deg"),
                 Row("wake direction", number(closure["wake_angle_deg"], ".2f"), "deg")]
    return rows


def surface_rows(report: GeometryReport) -> list[tuple[str, list[str], str]]:
    """Per-surface figures: (label, [suction, pressure], unit)."""
    surfaces = [report.surfaces[name] for name in SURFACE_NAMES]

    def per(value) -> list[str]:
        return [value(s) for s in surfaces]

    return [
        ("surface length (arc, leading to trailing edge)", per(lambda s: f"{s.length:.4f}"), "b"),
        ("trailing-edge angle", per(lambda s: f"{s.trailing_edge_angle_deg:.2f}"), "deg"),
        ("largest curvature C", per(lambda s: _extreme(s.max_curvature, "+.4f")), "1/b"),
        ("smallest curvature C", per(lambda s: _extreme(s.min_curvature, "+.4f")), "1/b"),
        ("sign changes of C", per(lambda s: str(len(s.curvature_sign_changes))), ""),
        ("sign changes of dC/ds", per(lambda s: str(len(s.slope_of_curvature_sign_changes))), ""),
    ]


def mesh_rows(quality: MeshQuality, level: str | None, elements: str | None) -> list[Row]:
    kinds = f"{quality.n_triangles:,} triangles, {quality.n_quads:,} quadrilaterals"
    return [
        Row("level and elements", f"{level or NONE}, {elements or NONE}"),
        Row("cells", f"{quality.n_cells:,} ({kinds})"),
        Row("nodes", f"{quality.n_nodes:,}"),
        Row("periodic node pairs", f"{quality.n_periodic_pairs:,}"),
        Row("smallest corner angle", number(quality.min_angle_deg, ".1f"), "deg"),
        Row("largest corner angle", number(quality.max_angle_deg, ".1f"), "deg"),
        Row("largest edge ratio of a cell (longest / shortest)", number(quality.max_aspect_ratio, ".2f"),
            DIMENSIONLESS),
        Row("largest area ratio across an edge", number(quality.max_size_ratio, ".2f"), DIMENSIONLESS),
        Row("smallest cell area", number(quality.min_cell_area, ".2e"), "b²"),
        Row("build time", number(quality.time_s, ".2f"), "s"),
    ]


SOLVER_DETAILS = {
    "mass_flow_in": ("mass flow in, one passage (b = 1 m)", ".6g", "kg/(s m)"),
    "mass_flow_out": ("mass flow out, one passage (b = 1 m)", ".6g", "kg/(s m)"),
    "mixed_out_mach": ("mixed-out exit Mach number", ".4f", DIMENSIONLESS),
    "mixed_out_angle_deg": ("mixed-out exit flow angle", ".2f", "deg"),
    "factorisations": ("matrix factorisations", "d", ""),
    "linear_solves": ("linear solves", "d", ""),
    "inlet_mach": ("inlet Mach number (from continuity)", ".4f", DIMENSIONLESS),
    "circulation": ("circulation Gamma / (V1 b)", ".5f", DIMENSIONLESS),
}
"""Label, format and unit of the solvers' own figures (FlowSummary.details); a figure not listed
here is shown by its name with 6 significant digits."""


def _detail(key: str, value: Any) -> Row:
    if key == SEQUENCED_KEY:
        return Row("levels solved by grid sequencing (iterations / factorisations)", ladder_text(value))
    label, spec, unit = SOLVER_DETAILS.get(key, (key.replace("_", " "), ".6g", ""))
    return Row(label, number(value, spec) if isinstance(value, (int, float)) or value is None else str(value), unit)


def flow_rows(summary: FlowSummary, level: str | None) -> list[Row]:
    """The solution's figures, then the solver's own."""
    rows = [
        Row("solver", summary.solver),
        Row("level (surface points and mesh)", level or NONE),
        Row("converged", number(summary.converged, "")),
        Row("why it stopped", summary.reason),
        Row("iterations", f"{summary.iterations:,}"),
        Row("residual drop", number(summary.residual_drop, ".2f") if summary.residual_drop is not None
            else f"{NONE} (direct solve)", "orders"),
        Row("wall-clock time of the solve", number(summary.wall_s, ".2f"), "s"),
        Row("cells of the mesh (panels of the panel method)", f"{summary.cells:,}"),
        Row("exit flow angle (mass-averaged at the outlet)", number(summary.exit_flow_angle_deg, ".2f"), "deg"),
        Row("exit Mach number (mass-averaged at the outlet)", number(summary.exit_mach, ".4f"), DIMENSIONLESS),
        Row("mass-flow error (out - in) / in", number(summary.mass_flow_error, ".1e"), DIMENSIONLESS),
        Row("loss coefficient (p01 - p02) / (p01 - p2), mixed out, inviscid", small(summary.loss), DIMENSIONLESS),
        Row("within the method's range", number(summary.within_range, "")),
    ]
    return rows + [_detail(key, value) for key, value in summary.details.items()]


def boundary_layer_rows(layers: ViscousSummary) -> list[Row]:
    """The conditions, the methods and the profile loss with its pieces (summary.json)."""
    bl = layers.boundary_layer
    loss = bl["loss"]
    coupling = layers.interaction
    coupled = [] if coupling is None else [
        Row("coupling: converged, Newton iterations, last residual",
            f"{'yes' if coupling['converged'] else 'NO'}, {coupling['iterations']}, {coupling['residual']:.1e}")]
    return [
        Row("Reynolds number (axial chord, isentropic exit state)", number(bl["reynolds"], ",.0f"), DIMENSIONLESS),
        Row("free-stream turbulence intensity Tu", number(bl["turbulence_intensity"], ".3g"), "%"),
        Row("methods", ", ".join(f"{part} {name}" for part, name in bl["methods"].items())),
        Row("method", layers.method),
        *coupled,
        Row("profile loss Y = (p01 - p02) / (p01 - p2), mixed out", small(layers.profile_loss), DIMENSIONLESS),
        Row("entropy loss coefficient zeta", small(loss["entropy_loss"]), DIMENSIONLESS),
        Row("zeta from the boundary layers, 2 (theta_s + theta_p) / w", small(loss["boundary_layer"]), DIMENSIONLESS),
        Row("zeta from the blockage, ((delta*_s + delta*_p + t) / w)²", small(loss["blockage"]), DIMENSIONLESS),
        Row("zeta from the base pressure, -Cpb t / w", small(loss["base"]), DIMENSIONLESS),
        Row("mixing width w = S cos(alpha2)", number(loss["mixing_width"], ".4f"), "b"),
        Row("trailing-edge thickness t", number(bl["trailing_edge_thickness"], ".5f"), "b"),
        Row("trailing-edge region (separation there is expected)", number(bl["trailing_edge_region"], ".3f"), "b"),
    ]


BOUNDARY_LAYER_SURFACE_ROWS = (
    ("transition x", "transition_x", ".3f", "b"), ("transition kind", "transition_kind", "", ""),
    ("transition criterion", "transition_criterion", "", ""),
    ("laminar separation x", "laminar_separation_x", ".3f", "b"), ("reattachment x", "reattachment_x", ".3f", "b"),
    ("turbulent separation x", "turbulent_separation_x", ".3f", "b"),
    ("separation x, upstream of the trailing-edge region", "separation_x", ".3f", "b"),
    ("separation x, in the trailing-edge region", "trailing_edge_separation_x", ".3f", "b"),
    ("momentum thickness at the trailing edge theta_te", "theta_te", ".5f", "b"),
    ("displacement thickness at the trailing edge delta*_te", "delta_star_te", ".5f", "b"))
"""Per-surface rows of the boundary-layer table: label, key (top level of summary.json or its
boundary_layer block), format and unit."""


def boundary_layer_surface_rows(layers: ViscousSummary) -> list[tuple[str, list[str], str]]:
    """(label, [suction, pressure], unit) of each per-surface boundary-layer figure."""
    bl = layers.boundary_layer
    rows = []
    for label, key, spec, unit in BOUNDARY_LAYER_SURFACE_ROWS:
        values = getattr(layers, key) if hasattr(layers, key) else bl[key]
        rows.append((label, [number(values[name], spec) if not isinstance(values[name], str) else values[name]
                             for name in SURFACE_NAMES], unit))
    return rows
