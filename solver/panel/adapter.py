"""The panel method behind the application's flow-solver interface (solver.interface).

The panel method solves on the surface points themselves (no mesh); its isentropic Mach number
is the Karman-Tsien estimate about the exit state (solver.panel.compressible), and where that
estimate is outside its range the summary says so (``within_range`` False, with the warnings).

The panel contour runs clockwise with the suction surface on top (solver.panel.geometry). A
cascade that turns the flow counter-clockwise has its suction surface below: it is solved as its
mirror image y -> -y (angles and circulation change sign, speeds do not) and mirrored back, so
both turning directions, and zero turning, solve.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bladegen.polygons import signed_area
from solver.gas import SUBSONIC_EXIT_MACH_MAX, total_to_static_pressure_ratio
from solver.interface import (
    FlowInputError,
    FlowProblem,
    FlowSolution,
    FlowSummary,
    Progress,
    SurfaceFlow,
)

from .geometry import NO_SONIC_ANSWER
from .solve import PanelResult, solve_cascade


@dataclass(frozen=True)
class PanelSettings:
    """The panel method has no numerical settings: the panels are the given surface points."""


def contour_turns_counter_clockwise(suction_xy: np.ndarray, pressure_xy: np.ndarray) -> bool:
    """True when the contour pressure TE -> LE -> suction TE runs counter-clockwise (positive
    signed area): the suction surface lies below the pressure surface."""
    return signed_area(np.vstack([pressure_xy[::-1], suction_xy[1:]])) > 0.0


def suction_below(problem: FlowProblem) -> bool:
    """True when the suction surface lies below the pressure surface."""
    return contour_turns_counter_clockwise(problem.suction.xy, problem.pressure.xy)


def surface_flow(solution, s: np.ndarray, gamma: float, sign: float = 1.0) -> SurfaceFlow:
    """One surface of a panel solution, at the given points with their exact arc lengths s
    (``sign`` -1 mirrors y back)."""
    mach = solution.mach_is if solution.mach_is is not None else np.full(solution.x.shape, np.nan)
    return SurfaceFlow(x=solution.x, y=sign * solution.y, s=s,
                       p_over_p01=1.0 / total_to_static_pressure_ratio(mach, gamma),
                       mach_is=mach, extra={"v_over_v1": solution.v_over_v1, "v_over_v2": solution.v_over_v2,
                                            "cp": solution.cp})


def summary(result: PanelResult, panels: int, sign: float = 1.0) -> FlowSummary:
    """The summary (``sign`` -1 mirrors the angles and the circulation back)."""
    return FlowSummary(
        solver="panel", converged=True, reason="direct solve of the panel equations", iterations=1,
        residual_drop=None, wall_s=float(result.wall_s), cells=panels,
        exit_flow_angle_deg=sign * float(result.exit_flow_angle_deg),
        exit_mach=None if result.exit_mach is None else float(result.exit_mach),
        mass_flow_error=0.0, loss=0.0, within_range=not result.warnings, warnings=tuple(result.warnings),
        details={"inlet_mach": None if result.inlet_mach is None else float(result.inlet_mach),
                 "circulation": sign * float(result.circulation)})


class PanelSolver:
    """Linear-vorticity panel method with the exact periodic kernel (solver.panel.solve)."""

    needs_mesh = False
    resolves_trailing_edge = False
    settings_type = PanelSettings
    settings_keys = ()
    settings_choices = {}
    outputs = ()
    plot_outputs = ()

    def solve(self, problem: FlowProblem, settings: PanelSettings, mesh=None, progress: Progress = False) -> FlowSolution:
        c = problem.conditions
        if c.exit_mach >= SUBSONIC_EXIT_MACH_MAX:
            raise FlowInputError("exit_mach", c.exit_mach, NO_SONIC_ANSWER)
        sign = -1.0 if suction_below(problem) else 1.0
        mirror = np.array([1.0, sign])
        result = solve_cascade(problem.suction.xy * mirror, problem.pressure.xy * mirror, sign * problem.inlet_angle,
                               problem.pitch, exit_mach=c.exit_mach, gamma=c.gamma)
        surfaces = {name: surface_flow(getattr(result, name), surface.s, c.gamma, sign)
                    for name, surface in problem.surfaces().items()}
        panels = problem.suction.xy.shape[0] + problem.pressure.xy.shape[0] - 2
        return FlowSolution(summary(result, panels, sign), surfaces, result)

    def write(self, solution: FlowSolution, directory: Path, plots=lambda name: True) -> None:
        """Nothing beyond the common outputs."""


SOLVER = PanelSolver()
"""The instance registered in solver.solvers.SOLVERS."""
