"""The run pipeline: case -> blade section -> surface points -> passage mesh -> flow solution
-> boundary layers ([viscous], bladegen.app.viscous.stage) -> outputs.

Each arrow is one function here; each stage is reused when the hash of its inputs is unchanged
(:mod:`bladegen.app.run.reuse`) and writes its files through a staging directory, so a failure or
Ctrl-C leaves the previous outputs as they were. This module (with the command line) is the only
place that knows the geometry library, the mesher and the flow solvers together; the solvers
are reached by name through ``solver.solvers.SOLVERS`` and the interface of ``solver.interface``.
The surface points are computed once per design and level and handed to the mesher and the
solver alike (the mesh's blade nodes are exactly these points).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from bladegen.analysis import analyse, crossings, enclosed_area, neighbour_crossings
from bladegen.errors import CaseError
from bladegen.points import MIN_CLUSTERED_POINTS, SurfacePoints, cluster
from bladegen.section import BladeSection
from bladegen.section_builder import build_section
from meshing.passage import PassageSpec
from meshing.sizing import TrailingEdgeRegion, blade_points
from solver.interface import FlowInputError, FlowProblem, FlowSolution, Progress, SurfaceInput
from solver.solvers import SOLVERS

from bladegen.app.run import reuse
from bladegen.app.run.sequencing import solve_ladder, solve_levels
from bladegen.app.case import Case
from bladegen.app.run.geometry_outputs import geometry_outputs, write_geometry
from bladegen.app.run.pictures import ALL_PLOTS, Plots
from bladegen.app.run.summary import ClosureNote, RunSummary
from bladegen.app.run.reuse import StageResult
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.run.writers import write_json, write_surface_csv

if TYPE_CHECKING:
    from meshing.passage_mesh import PassageMesh

MESH_TABLES = ("mesh.msh", "mesh.vtu", "mesh.su2", "mesh_quality.json", "passage_mesh.npz")
MESH_PLOTS = ("mesh.png",)
SOLVE_TABLES = ("surface.csv", "summary.json")
SOLVE_PLOTS = ("mach_surface.png",)
EXIT_ANGLE_LIMIT_DEG = 15.0
"""Largest difference of the solved exit flow angle from the section's before a warning [deg]."""
AREA_FLOOR = 1e-9
CLOSURE_REACH = 1.0
"""Crossings this many trailing-edge thicknesses upstream of the closure's separation points still
count as the closure's [-]."""
"""Smallest blade area that bounds a passage [axial chords^2]."""
ROUNDED_TRAILING_EDGE_HINT = (
    "the blade's trailing edge is rounded: inviscid flow has no Kutta point there and may shed vortices "
    "instead of settling; close it with [blade] trailing_edge_closure = 2.5 (see bladegen.closure)")


def case_section(case: Case) -> BladeSection:
    """The blade section of a case."""
    return build_section(case.blade, case.name, case.source)


def design_stage(case: Case, out_dir: Path, plots: Plots = ALL_PLOTS) -> tuple[BladeSection, StageResult]:
    """Build the blade section; write the geometry outputs unless they are current."""
    start = time.perf_counter()
    key = reuse.design_key(case)
    section = case_section(case)
    reason = reuse.rerun_reason(out_dir, "design", key, geometry_outputs(section, plots))
    if reason is not None:
        written = write_geometry(section, analyse(section), out_dir, plots, case.cad)
        reuse.record(out_dir, "design", key, written)
    return section, StageResult("design", key.digest, reason is None, time.perf_counter() - start, reason)


def closure_cause(section: BladeSection, crossed: np.ndarray) -> str:
    """Why surfaces cross when the default trailing-edge closure made the crossing (a file whose
    outline stops short of its trailing edge, closed into a wedge that folds back over the
    surfaces: "TE wedge -4.94 deg"; issue 23), else ""."""
    closure = section.closure
    if closure is None or not section.closure_automatic:
        return ""
    start = float(np.min(closure.separation[:, 0])) - CLOSURE_REACH * closure.thickness
    if np.min(crossed[:, 0]) < start:
        return ""
    return (f", where bladegen's default closure of the {closure.kind} trailing edge (thickness "
            f"{closure.thickness / section.axial_chord:.4f} b) folds back over them: the file's outline may stop "
            f"short of its trailing edge; give the whole outline, or set [blade] trailing_edge_closure = false "
            f"(the edge as given) or another wedge length")


def require_passage(case: Case, section: BladeSection) -> None:
    """CaseError when the blade bounds no flow passage: its surfaces cross, it encloses no area (a
    flat plate), or it overlaps its neighbour one pitch above. A solver would still answer (the
    panel method did on crossing surfaces and on blades ten times the pitch, silently, or failed
    with a traceback; issue 23)."""
    origin, chord = section.leading_edge, section.axial_chord

    def where(points: np.ndarray) -> str:
        x = (points[:, 0] - origin[0]) / chord
        return f"{points.shape[0]} crossing{'s' if points.shape[0] > 1 else ''}, x = {x.min():.3f}..{x.max():.3f} " \
               f"axial chords from the leading edge"

    no_passage = f"there is no flow passage to mesh or solve; `bladegen check {case.directory}` lists the checks"
    crossed = crossings(section)
    if crossed.shape[0]:
        raise CaseError(f"{case.source}: the blade's suction and pressure surfaces cross ({where(crossed)})"
                        f"{closure_cause(section, crossed)}: {no_passage}")
    if enclosed_area(section) <= AREA_FLOOR * chord**2:
        raise CaseError(f"{case.source}: the blade encloses no area (a flat plate or a line): {no_passage}")
    overlap = neighbour_crossings(section)
    if overlap.shape[0]:
        raise CaseError(f"{case.source}: the blade overlaps its neighbour one pitch above ({where(overlap)}): the "
                        f"pitch S/b = {section.pitch / chord:.6g} is too small for it (a coordinate case gives "
                        f"[cascade] pitch in the unit of its file)")


def surface_points(case: Case, section: BladeSection, level: str) -> dict[str, SurfacePoints]:
    """The curvature-clustered points of both surfaces at ``level`` (one set per design and level),
    for a blade that bounds a passage (require_passage); at least MIN_CLUSTERED_POINTS (the
    levels a case chooses give that; a ladder's start, a quarter of medium's, may not)."""
    require_passage(case, section)
    count = max(blade_points(level, case.mesh.surface_points), MIN_CLUSTERED_POINTS)
    return {s.name: cluster(s, count) for s in section.surfaces()}


def passage_spec(case: Case, section: BladeSection, points: dict[str, SurfacePoints]) -> PassageSpec:
    """The passage to mesh; the case's domain lengths are in axial chords of the section."""
    chord = section.axial_chord
    return PassageSpec(suction=points["suction"].xy, pressure=points["pressure"].xy, pitch=section.pitch,
                       inlet_angle=section.inlet_angle, exit_angle=section.exit_angle,
                       upstream=case.mesh.upstream * chord, downstream=case.mesh.downstream * chord,
                       trailing_edge=(None if case.mesh.trailing_edge_refinement == 1.0
                                      else TrailingEdgeRegion(case.mesh.trailing_edge_refinement)))


def save_mesh(mesh: PassageMesh, path: Path) -> None:
    np.savez(path, points=mesh.points, triangles=mesh.triangles, quads=mesh.quads,
             periodic_pairs=mesh.periodic_pairs, pitch=mesh.pitch,
             **{f"edges_{k}": v for k, v in mesh.boundary_edges.items()},
             **{f"surface_{k}": v for k, v in mesh.surface_nodes.items()})


def load_mesh(path: Path) -> PassageMesh:
    from meshing.passage_mesh import PassageMesh

    with np.load(path) as data:
        group = lambda prefix: {k[len(prefix):]: data[k] for k in data.files if k.startswith(prefix)}
        return PassageMesh(data["points"], data["triangles"], data["quads"], group("edges_"),
                           data["periodic_pairs"], float(data["pitch"]), group("surface_"))


def build_mesh(spec: PassageSpec, level: str, elements: str):
    """(mesh, quality) of the passage; a MeshingError naming the cause below the quality floors."""
    from meshing.passage_mesh import build_passage_mesh  # gmsh: imported when a mesh is made
    from meshing.quality import check_quality, mesh_quality

    start = time.perf_counter()
    mesh = build_passage_mesh(spec, level, quads=(elements == "quad"))
    quality = mesh_quality(mesh, time_s=time.perf_counter() - start)
    check_quality(quality)
    return mesh, quality


def mesh_stage(case: Case, points: dict[str, SurfacePoints], spec: PassageSpec, design: StageResult, level: str,
               elements: str, out_dir: Path, plots: Plots = ALL_PLOTS) -> tuple[PassageMesh, StageResult]:
    """Mesh the passage; reuse the stored mesh when design and mesh settings are unchanged."""
    start = time.perf_counter()
    key = reuse.mesh_key(case, design.digest, level, elements)
    outputs = MESH_TABLES + plots.select(MESH_PLOTS)
    reason = reuse.rerun_reason(out_dir, "mesh", key, outputs)
    if reason is None:
        return load_mesh(out_dir / "passage_mesh.npz"), StageResult("mesh", key.digest, True,
                                                                     time.perf_counter() - start)
    mesh, quality = build_mesh(spec, level, elements)
    from meshing.writers import write_mesh

    with staged_outputs(out_dir) as stage:
        for name in ("mesh.msh", "mesh.vtu", "mesh.su2"):
            write_mesh(mesh, stage / name)
        write_json({**quality.to_json(), "level": level, "elements": elements}, stage / "mesh_quality.json")
        if plots("mesh.png"):
            from meshing.mesh_picture import plot_mesh

            plot_mesh(mesh, stage / "mesh.png", title=f"{case.name}: {level} {elements} mesh, {quality.n_cells} cells")
        save_mesh(mesh, stage / "passage_mesh.npz")
    reuse.record(out_dir, "mesh", key, outputs, level=level, elements=elements)
    return mesh, StageResult("mesh", key.digest, False, time.perf_counter() - start, reason)


def flow_problem(case: Case, section: BladeSection, points: dict[str, SurfacePoints]) -> FlowProblem:
    surfaces = {name: SurfaceInput(p.xy, p.s) for name, p in points.items()}
    return FlowProblem(surfaces["suction"], surfaces["pressure"], section.pitch, section.inlet_angle,
                       section.exit_angle, case.flow)


def coarser_meshes(case: Case, section: BladeSection, solver_name: str, level: str, elements: str,
                   mesher=None) -> tuple[PassageMesh, ...]:
    """The meshes of the levels below ``level`` that a sequenced solve climbs (coarse first; none
    for a direct solve: see sequencing.solve_levels), each from its level's own surface points;
    ``mesher``: as evaluate's (default build_mesh)."""
    mesher = mesher or build_mesh
    return tuple(mesher(passage_spec(case, section, surface_points(case, section, below)), below, elements)[0]
                 for below in solve_levels(solver_name, level)[:-1])


def solve(case: Case, section: BladeSection, points: dict[str, SurfacePoints], solver_name: str,
          mesh: PassageMesh | None = None, progress: Progress = False, coarser: tuple = (),
          level: str | None = None, keep_passage: bool = False) -> FlowSolution:
    """The flow solution of the named solver (with its settings from the case); ``progress``: a
    progress bar (True) or a callable given each iteration's SolveProgress (each level's, a
    sequenced solve). With ``coarser`` meshes (coarser_meshes at ``level``), the solve on ``mesh`` is
    sequenced through them (sequencing.solve_ladder; ``keep_passage``: its last Passage kept in the
    solution, for a coupled Euler solution to follow). A flow condition the solver has no answer
    for (the panel method at a sonic exit) is a CaseError naming it."""
    solver = SOLVERS.get(solver_name)
    try:
        problem, settings = flow_problem(case, section, points), case.solver.settings_for(solver_name)
        if coarser:
            return solve_ladder(problem, settings, (*coarser, mesh), solve_levels(solver_name, level), progress,
                                keep_passage=keep_passage)
        return solver.solve(problem, settings, mesh, progress)
    except FlowInputError as error:
        raise CaseError(f"{case.source}: [flow] {error.field} = {error.value!r}: {error.allowed}") from None


def turning_warning(section: BladeSection, exit_flow_angle: float) -> str | None:
    """A warning when the solved exit flow angle is more than EXIT_ANGLE_LIMIT_DEG from the
    section's exit angle: the blade turns the flow another way than the case says (a y-mirrored
    file with exit_angle = -60 solved to +60.06, a file rotated by 90 deg to +32.45, without a word;
    issue 23). Cascades deviate from their exit angles by a few degrees, not tens."""
    difference = exit_flow_angle - section.exit_angle
    if abs(difference) <= EXIT_ANGLE_LIMIT_DEG:
        return None
    other_way = (section.inlet_angle - section.exit_angle) * (section.inlet_angle - exit_flow_angle) < 0.0
    return (f"the flow leaves the cascade at {exit_flow_angle:.2f} deg, {difference:+.1f} deg from the section's exit "
            f"angle {section.exit_angle:g} deg: the blade turns the flow "
            f"{'the other way than' if other_way else 'otherwise than'} the case says; is its coordinate file "
            f"mirrored (y -> -y) or rotated, or the sign of an angle wrong?")


def summary_data(case: Case, section: BladeSection, solution: FlowSolution, level: str) -> RunSummary:
    """summary.json: the solution's summary (with the warning of turning_warning) and the case,
    the level, the closure and any hint."""
    flow = solution.summary
    turning = turning_warning(section, flow.exit_flow_angle_deg)
    if turning:
        flow = replace(flow, warnings=(*flow.warnings, turning))
    closure = section.closure
    return RunSummary(
        flow, case.name, level,
        None if closure is None else ClosureNote(closure.kind, closure.length_ratio, closure.thickness,
                                                 section.closure_automatic),
        ROUNDED_TRAILING_EDGE_HINT if not flow.converged and section.rounded_trailing_edge else None)


def solve_stage(case: Case, section: BladeSection, points: dict[str, SurfacePoints], upstream: StageResult,
                solver_name: str, level: str, mesh: PassageMesh | None, out_dir: Path, progress: bool = True,
                plots: Plots = ALL_PLOTS, elements: str | None = None,
                keep_passage: bool = False) -> tuple[RunSummary, StageResult, FlowSolution | None]:
    """Solve the flow; reuse the stored solution when nothing it depends on changed. The files a
    different solver left in ``out_dir`` are removed (they would describe another answer). A level
    finer than medium meshes the coarser levels of ``elements`` and is solved by sequencing
    through them (bladegen.app.run.sequencing; ``keep_passage`` as solve's). Returns the summary,
    the stage result and the solution (None when the stored one was reused)."""
    import json

    start = time.perf_counter()
    key = reuse.solve_key(case, upstream.name, upstream.digest, solver_name, level)
    stage_name = f"solve_{solver_name}"
    solver = SOLVERS.get(solver_name)
    outputs = SOLVE_TABLES + solver.outputs + plots.select(SOLVE_PLOTS + solver.plot_outputs)
    reason = reuse.rerun_reason(out_dir, stage_name, key, outputs)
    if reason is None:
        summary = RunSummary.from_json(json.loads((out_dir / "summary.json").read_text()))
        return summary, StageResult(stage_name, key.digest, True, time.perf_counter() - start), None
    coarser = () if mesh is None else coarser_meshes(case, section, solver_name, level, elements or case.mesh.elements)
    solution = solve(case, section, points, solver_name, mesh, progress, coarser, level, keep_passage)
    summary = summary_data(case, section, solution, level)
    with staged_outputs(out_dir) as stage:
        write_surface_csv(solution.surfaces, stage / "surface.csv")
        write_json(summary.to_json(), stage / "summary.json")
        if plots("mach_surface.png"):
            from bladegen.app.viscous.picture import mach_surface_curves, mach_surface_title
            from solver.flow_pictures import plot_surface_mach

            plot_surface_mach(mach_surface_curves(solution.surfaces, section.leading_edge, section.axial_chord),
                              stage / "mach_surface.png", mach_surface_title(case.name, solver_name, case.flow.exit_mach))
        solver.write(solution, stage, plots)
    others = [name for name in SOLVERS.names() if name != solver_name]
    stale = {o for other in others for o in SOLVERS.get(other).outputs + SOLVERS.get(other).plot_outputs}
    for name in stale - set(outputs):
        (out_dir / name).unlink(missing_ok=True)
    reuse.record(out_dir, stage_name, key, outputs, replaces=[f"solve_{name}" for name in others], level=level,
                  upstream=upstream.name)
    return summary, StageResult(stage_name, key.digest, False, time.perf_counter() - start, reason), solution


@dataclass(frozen=True, eq=False)
class SolvedCase:
    """A case solved in memory (no files): each stage's object, for scripts, sweeps and tests."""

    case: Case
    section: BladeSection
    points: dict[str, SurfacePoints]
    mesh: PassageMesh | None
    solution: FlowSolution


def evaluate(case: Case, solver_name: str | None = None, level: str | None = None, elements: str | None = None,
             progress: Progress = False, section: BladeSection | None = None, mesher=build_mesh) -> SolvedCase:
    """Design, mesh (if the solver needs one) and solve ``case`` without writing anything;
    ``section``: solve this blade instead of the case's (a variant, e.g. bladegen.cubic's);
    ``mesher(spec, level, elements) -> (mesh, quality)``: build_mesh, or one that reuses meshes."""
    solver_name = solver_name or case.solver.name
    level = level or case.mesh.level
    section = section or case_section(case)
    points = surface_points(case, section, level)
    mesh, coarser = None, ()
    if SOLVERS.get(solver_name).needs_mesh:
        elements = elements or case.mesh.elements
        mesh, _ = mesher(passage_spec(case, section, points), level, elements)
        coarser = coarser_meshes(case, section, solver_name, level, elements, mesher)
    return SolvedCase(case, section, points, mesh, solve(case, section, points, solver_name, mesh, progress, coarser,
                                                         level))


def run_case(case: Case, out_dir: Path, solver_name: str | None = None, level: str | None = None,
             elements: str | None = None, plots: Plots = ALL_PLOTS, progress: bool = False,
             announce=lambda stage: None) -> tuple[RunSummary, list[StageResult]]:
    """Design, mesh (solvers that need one), solve ``case`` into ``out_dir`` and, with [viscous],
    march the boundary layers, reusing current stages; ``announce(name)`` is called before each
    stage. Returns (summary, stage results)."""
    solver_name = solver_name or case.solver.name
    level = level or case.mesh.level
    elements = elements or case.mesh.elements
    announce("design")
    section, design = design_stage(case, out_dir, plots)
    done = [design]
    points = surface_points(case, section, level)
    upstream, mesh = design, None
    if SOLVERS.get(solver_name).needs_mesh:
        announce(f"mesh ({level}, {elements})")
        mesh, meshed = mesh_stage(case, points, passage_spec(case, section, points), design, level, elements,
                                  out_dir, plots)
        done.append(meshed)
        upstream = meshed
    announce(f"solve ({solver_name})")
    couples = case.viscous is not None and case.viscous.interaction  # the coupled Euler solution reuses the Passage
    summary, solved, solution = solve_stage(case, section, points, upstream, solver_name, level, mesh, out_dir,
                                            progress, plots, elements, keep_passage=couples)
    done.append(solved)
    from bladegen.app.viscous.stage import clear_boundary_layer, viscous_stage  # the boundary layer's solver

    if case.viscous is None:
        clear_boundary_layer(case, section, out_dir)
    else:
        announce("boundary layer")
        fresh = None if solution is None else (solution.surfaces, summary)
        euler = None  # an Euler case's (mesh, the solve that just ran, its Passage kept for the coupling)
        if mesh is not None:
            euler = (mesh, None, None) if solution is None else (mesh, solution.result, solution.passage)
        layers, layered = viscous_stage(case, section, solved, out_dir, plots, fresh=fresh, euler=euler)
        summary = RunSummary.from_json(layers)
        done.append(layered)
    return summary, done
