"""Shared piece of the boundary-layer studies and benchmark: a paper case solved in memory by the
run pipeline (bladegen.app.run.pipeline.evaluate, no files), and its boundary layers through the
application (bladegen.app.viscous.inputs), as `bladegen run` computes them with a [viscous] table."""

import dataclasses
import sys
from functools import cache
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from bladegen.app.case import Case, ViscousSpec, load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import SolvedCase, evaluate  # noqa: E402 - after sys.path.insert
from bladegen.app.viscous.inputs import ViscousResult, boundary_layers, distributions  # noqa: E402 - after sys.path.insert
from bladegen.cubic import build_cubic_blade  # noqa: E402 - after sys.path.insert
from solver.boundary_layer import BoundaryLayerSettings  # noqa: E402 - after sys.path.insert

OUTPUT = REPO / "validation" / "output"
SPLINES = ("quartic", "cubic")


@cache
def inviscid(case: str, solver: str = "euler", level: str = "coarse",
             spline: str = "quartic", exit_mach: float | None = None) -> tuple[Case, SolvedCase]:
    """A paper case and its flow solution, solved once per process; ``spline = "cubic"`` solves the
    blade whose surfaces are the cubic splines through the same nodes (bladegen.cubic);
    ``exit_mach``: at that isentropic exit Mach number instead of the case's."""
    spec = load_case(REPO / "cases" / case)
    if exit_mach is not None:
        spec = dataclasses.replace(spec, flow=dataclasses.replace(spec.flow, exit_mach=exit_mach))
    section = build_cubic_blade(spec.blade, f"{case} cubic") if spline == "cubic" else None
    return spec, evaluate(spec, solver, level, section=section)


def boundary_layer(case: str, reynolds: float, tu: float, solver: str = "euler", level: str = "coarse",
                   spline: str = "quartic", settings: BoundaryLayerSettings | None = None,
                   exit_mach: float | None = None) -> ViscousResult:
    """The boundary layers of a case's solution at Re (axial chord, isentropic exit state) and Tu [%]:
    coupled to the flow on the panel method, marched one way on the Euler solution, as `bladegen
    run` does with [viscous] interaction = true (the default)."""
    spec, run = inviscid(case, solver, level, spline, exit_mach)
    viscous = ViscousSpec(reynolds, tu, settings or BoundaryLayerSettings())
    return boundary_layers(spec, run.section, run.solution.surfaces, run.solution.summary, viscous)


def boundary_layer_inputs(case: str, reynolds: float, tu: float, solver: str = "euler", level: str = "coarse"):
    """(surfaces, conditions) for solver.boundary_layer.solve_boundary_layers, as the application makes them."""
    spec, run = inviscid(case, solver, level)
    surfaces = distributions(spec, run.section, run.solution.surfaces, run.solution.summary)
    return surfaces, boundary_layer(case, reynolds, tu, solver, level).conditions
