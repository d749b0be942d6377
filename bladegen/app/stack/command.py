"""`bladegen stack`: every section of a stacked blade built and checked, placed in space, lofted
into a solid and written as blade3d.step and blade3d.stl, with the sections' points
(sections.csv), their figures (stack.json) and two pictures (blade3d.png, spanwise.png).

The sections are the stack file's own spans, and with ``count`` also ``count`` spans evenly
from hub to tip (the given ones are always kept, so each of them is its case exactly). Each is
designed from the interpolated inputs (bladegen.app.stack.case), checked like any design (the
throat is placed; the paper's checks are reported, a failed one is a warning naming the section),
placed by bladegen.stacking and lofted by meshing.cad.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

import numpy as np

from bladegen.analysis import analyse
from bladegen.errors import CaseError
from bladegen.geometry_report import GeometryReport
from bladegen.leading_edge import LeadingEdgeError
from bladegen.points import cluster
from bladegen.section import BladeSection
from bladegen.section_builder import build_section
from bladegen.stacking import Placement, stacking_point
from bladegen.throat import ThroatError
from meshing.cad import LoftResult, write_loft
from meshing.errors import MeshingError

from bladegen.app.stack.case import Interpolator, StackSpec
from bladegen.app.stack.pictures import plot_blade3d, plot_spanwise
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.run.writers import write_json

STACK_TABLES = ("blade3d.step", "blade3d.stl", "sections.csv", "stack.json")
STACK_PLOTS = ("blade3d.png", "spanwise.png")
CSV_POINTS = 200
"""Curvature-clustered points per surface in sections.csv."""
MAX_SECTIONS = 101


@dataclass(frozen=True, eq=False)
class StackedSection:
    """One section of the blade: designed, checked and placed."""

    span: float
    given: bool
    """True for a section the stack file gives (its case exactly)."""
    placement: Placement
    section: BladeSection
    report: GeometryReport
    curves: tuple
    """Its closed profile in space (bladegen.bspline.BSplineCurve)."""
    deviation: float
    """Largest distance of the placed B-splines from the placed section [unit]: 0 when exact."""

    def figures(self) -> dict:
        r, p = self.report, self.placement
        return {"span": self.span, "given": self.given, "height": p.height, "axial_chord": p.axial_chord,
                "sweep": p.sweep, "lean": p.lean, "inlet_angle": r.inlet_angle, "exit_angle": r.exit_angle,
                "stagger": r.stagger, "pitch": r.pitch, "throat": r.throat.value, "lift_coefficient": r.lift_coefficient,
                "max_thickness": r.max_thickness.value, "area": r.blade_area, "failed_checks": r.failed_checks(),
                "placement_deviation": self.deviation}


@dataclass(frozen=True, eq=False)
class StackResult:
    spec: StackSpec
    sections: tuple[StackedSection, ...]
    loft: LoftResult
    directory: Path
    seconds: float


def section_spans(spec: StackSpec, count: int | None) -> np.ndarray:
    """The given spans, and ``count`` even ones from hub to tip."""
    if count is None:
        return spec.spans
    if not 2 <= count <= MAX_SECTIONS:
        raise CaseError(f"--sections {count}: expected 2..{MAX_SECTIONS} sections from hub to tip")
    return np.union1d(spec.spans, np.linspace(0.0, 1.0, count))


def build_stacked_section(spec: StackSpec, inputs: Interpolator, span: float) -> StackedSection:
    """The section at ``span``; a CaseError naming the section and the cause when it cannot be built."""
    given = bool(np.any(np.isclose(spec.spans, span, rtol=0.0, atol=1e-12)))
    label = f"{spec.source}: section at span {span:.4g}" + (" (given)" if given else " (interpolated)")
    try:
        case = inputs.case(span, f"{spec.name} span {span:.4g}")
        section = build_section(case.blade, case.name, label)
    except (CaseError, ThroatError, LeadingEdgeError) as error:
        raise CaseError(f"{label} cannot be built: {error}") from None
    place = inputs.placement_at(span)
    placement = Placement(spec.position(span), place["axial_chord"], place["sweep"], place["lean"],
                          tuple(stacking_point(section, spec.stacking)), spec.annulus is not None)
    placed = [placement.place(c.curve) for c in section.cad_curves()]
    return StackedSection(span, given, placement, section, analyse(section), tuple(c for c, _ in placed),
                          max(d for _, d in placed))


def section_points(stacked: StackedSection) -> dict[str, np.ndarray]:
    """Each surface's clustered points, LE -> TE, in space (x, y, z)."""
    return {s.name: stacked.placement.spatial(cluster(s, CSV_POINTS).xy) for s in stacked.section.surfaces()}


def write_sections_csv(sections, annular: bool, path: Path) -> None:
    """section,span,surface,x,y,z (linear) or section,span,surface,x,r,theta [unit, rad] (annular)."""
    lines = ["section,span,surface," + ("x,r,theta" if annular else "x,y,z")]
    for i, stacked in enumerate(sections):
        for name, p in section_points(stacked).items():
            if annular:
                p = np.column_stack([p[:, 0], np.hypot(p[:, 1], p[:, 2]), np.arctan2(p[:, 1], p[:, 2])])
            lines += [f"{i},{stacked.span:.10g},{name}," + ",".join(f"{v:.12g}" for v in row) for row in p]
    path.write_text("\n".join(lines) + "\n")


def run_stack(spec: StackSpec, out_dir: Path, count: int | None = None, plots: bool = True,
              warn=lambda message: None) -> StackResult:
    """Build, check, place and loft every section; write the outputs atomically into out_dir."""
    start = time.perf_counter()
    inputs = Interpolator(spec)
    sections = tuple(build_stacked_section(spec, inputs, float(span)) for span in section_spans(spec, count))
    for stacked in sections:
        failed = stacked.report.failed_checks()
        if failed:
            warn(f"section at span {stacked.span:.4g}: failed checks: {', '.join(f.replace('_', ' ') for f in failed)}")
    with staged_outputs(out_dir) as stage:
        try:
            heights = [s.placement.height for s in sections]
            halfway = [0.5 * (a + b) for a, b in pairwise(heights)]
            areas = [s.report.blade_area * s.placement.axial_chord**2 for s in sections]
            loft = write_loft([s.curves for s in sections], stage / "blade3d.step", stage / "blade3d.stl", spec.unit,
                              levels=halfway, areas=list(pairwise(areas)))
        except MeshingError as error:
            raise CaseError(f"{spec.source}: {error}") from None
        write_sections_csv(sections, spec.annulus is not None, stage / "sections.csv")
        write_json({"name": spec.name, "unit": spec.unit, "stacking": spec.stacking,
                    "row": "annulus" if spec.annulus else "linear", "sections": [s.figures() for s in sections],
                    "solid": {"volume": loft.volume, "volume_method": loft.volume_method, "closed": loft.closed,
                              "faces": loft.faces, "stl_triangles": loft.triangles, "stl_mesh_size": loft.mesh_size}},
                   stage / "stack.json")
        if plots:
            points = [section_points(s) for s in sections]
            anchors = np.array([s.placement.spatial(np.array(s.placement.origin)) for s in sections])
            plot_blade3d(points, anchors, spec, stage / "blade3d.png")
            plot_spanwise([s.figures() for s in sections], spec, stage / "spanwise.png")
    return StackResult(spec, sections, loft, out_dir, time.perf_counter() - start)
