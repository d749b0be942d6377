"""The Euler solver behind the application's flow-solver interface (solver.interface).

Surface distributions: each blade wall face is assigned to the suction or pressure surface by
its two nodes, which are consecutive surface points of the mesh's ``surface_nodes`` (the blade
boundary is exactly the given points), and placed at the mean arc length s of the two. A face
joining the two trailing-edge points of a blunt trailing edge belongs to neither surface.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from solver.interface import (
    FlowProblem,
    FlowSolution,
    FlowSummary,
    Progress,
    SolveProgress,
    SurfaceFlow,
)

from .conditions import EulerSettings, EulerFlowConditions
from .errors import MeshError
from .factors import linear_solver_names
from .fluxes import FLUXES
from .gradients import GRADIENTS
from .implicit import STEPPERS
from .limiters import LIMITERS

if TYPE_CHECKING:
    from .solve import EulerResult


def surface_flows(mesh, result: EulerResult, problem: FlowProblem) -> dict[str, SurfaceFlow]:
    """Wall-face values split into the two surfaces, each sorted leading edge -> trailing edge."""
    wall = result.wall
    if not getattr(mesh, "surface_nodes", None):
        raise MeshError("the mesh has no surface_nodes: build it from the blade's surface points")
    assigned = np.zeros(wall.nodes.shape[0], dtype=bool)
    out = {}
    for name, surface in problem.surfaces().items():
        position = np.full(mesh.points.shape[0], -1, dtype=np.int64)
        position[mesh.surface_nodes[name]] = np.arange(len(mesh.surface_nodes[name]))
        first, second = position[wall.nodes[:, 0]], position[wall.nodes[:, 1]]
        on = (first >= 0) & (second >= 0) & (np.abs(first - second) == 1)
        assigned |= on
        s = 0.5 * (surface.s[first[on]] + surface.s[second[on]])
        order = np.argsort(s)
        out[name] = SurfaceFlow(x=wall.midpoints[on, 0][order], y=wall.midpoints[on, 1][order], s=s[order],
                                p_over_p01=wall.p_over_p01[on][order], mach_is=wall.mach_is[on][order])
    ends = {int(mesh.surface_nodes["suction"][-1]), int(mesh.surface_nodes["pressure"][-1])}
    base = np.array([set(map(int, pair)) == ends for pair in wall.nodes[~assigned]], dtype=bool)
    if not np.all(base):
        raise MeshError(f"{int(np.sum(~base))} blade wall faces join no two consecutive surface points")
    return out


def flow_conditions(problem: FlowProblem) -> EulerFlowConditions:
    """The Euler solver's flow conditions of a solver-neutral problem (its exit angle the guess)."""
    c = problem.conditions
    return EulerFlowConditions(inlet_angle_deg=problem.inlet_angle, exit_mach_is=c.exit_mach, p01=c.total_pressure,
                               T01=c.total_temperature, gamma=c.gamma, gas_constant=c.gas_constant,
                               exit_angle_guess_deg=problem.exit_angle)


def summary(result: EulerResult) -> FlowSummary:
    return FlowSummary(
        solver="euler", converged=bool(result.converged), reason=result.reason, iterations=int(result.iterations),
        residual_drop=float(result.residual_drop), wall_s=float(result.wall_s), cells=int(result.cells),
        exit_flow_angle_deg=float(result.exit_flow_angle_deg), exit_mach=float(result.exit_mach),
        mass_flow_error=float(result.mass_flow_error), loss=float(result.loss),
        details={"mass_flow_in": float(result.mass_flow_in), "mass_flow_out": float(result.mass_flow_out),
                 "mixed_out_mach": float(result.mixed_out_mach),
                 "mixed_out_angle_deg": float(result.mixed_out_angle_deg),
                 "factorisations": int(result.factorisations), "linear_solves": int(result.linear_solves)})


class EulerSolver:
    """Implicit cell-centred finite volumes on the passage mesh (solver.euler.solve)."""

    needs_mesh = True
    resolves_trailing_edge = True
    settings_type = EulerSettings
    settings_keys = tuple(f.name for f in dataclasses.fields(EulerSettings)
                          if f.name not in ("progress", "boundary_conditions"))
    settings_choices = {"flux": tuple(FLUXES.names()), "limiter": tuple(LIMITERS.names()),
                        "gradient": tuple(GRADIENTS.names()), "stepper": tuple(STEPPERS.names()),
                        "linear_solver": linear_solver_names()}
    outputs = ("flow.vtu",)
    plot_outputs = ("mach_contours.png", "convergence.png")

    def solve(self, problem: FlowProblem, settings: EulerSettings, mesh=None, progress: Progress = False) -> FlowSolution:
        from .solve import solve_passage  # imported by the first solve: reading a case needs only the settings

        conditions = flow_conditions(problem)

        def report(iteration: int, cap: int, residual: float) -> None:
            progress(SolveProgress(iteration, cap, residual))

        result = solve_passage(mesh, conditions, dataclasses.replace(settings, progress=progress is True),
                               report if callable(progress) else None)
        return FlowSolution(summary(result), surface_flows(mesh, result, problem), result, mesh)

    def write(self, solution: FlowSolution, directory: Path, plots=lambda name: True) -> None:
        """flow.vtu, and the pictures ``plots(name)`` asks for."""
        from solver.flow_pictures import plot_convergence, plot_mach_contours

        from .output import write_flow_vtu  # meshio

        write_flow_vtu(solution.mesh, solution.result, directory / "flow.vtu")
        if plots("mach_contours.png"):
            plot_mach_contours(solution.mesh, solution.result, directory / "mach_contours.png")
        if plots("convergence.png"):
            plot_convergence(solution.result, directory / "convergence.png")


SOLVER = EulerSolver()
"""The instance registered in solver.solvers.SOLVERS."""
