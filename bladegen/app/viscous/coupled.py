"""The coupled viscous-inviscid solution of a panel-method or Euler case ([viscous] interaction = true).

The panel solution's surface points (surface.csv: the points the panel method solved on) are
taken in axial chords from the leading edge, and solver.interaction solves the panel method and
the boundary layers of both surfaces and the wake together (its docstring gives the method).
The boundary layers come back in the form of the one-way march's, so the table, the plot and the
summary read them as before; the coupling adds the wake, the drag coefficient, the bubbles and
its convergence. A blade whose trailing edge is closed by bladegen.closure (a rounded or blunt
coordinate file, a designed [trailing_edge] arc) couples with its layers ending at the separation
points, as the march does (inputs.march_ends: the wedge beyond is the base region). An Euler case couples when its mesh is at hand (`bladegen run`:
solver.interaction.euler_coupling, transpiration on the mesh's blade wall, warm-started from
the solve that just ran); `bladegen bl`, which reads only the stored solution, marches one way.

A rounded trailing edge the flow sees as it is (``closure = false``, ``trailing_edge_closure =
false``) has no Kutta point for inviscid flow, and the coupled panel solution round the arc does
not converge (A2_round_te at exit Mach 0.3: its wake's first station, behind the arc's tip, slows
to 0.35 V2 and Newton stalls, with or without XFOIL's blended base gap in the wake's delta*;
measured). Its viscous flow leaves the rounding where the surfaces do, so the coupled panel
solution is made on the section closed by bladegen's default dead-air wedge (bladegen.closure,
DEFAULT_LENGTH thicknesses from those separation points, as with the default closure), and the
warnings say so (coupling_note); the inviscid solution stays the arc's. An Euler case keeps its
mesh of the arc: its layers are marched one way on it (can_couple).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from bladegen.closure import DEFAULT_LENGTH, Closure, close_trailing_edge
from bladegen.errors import CaseError
from bladegen.section import BladeSection
from solver.boundary_layer import ViscousConditions
from solver.interaction import (
    CoupledSolution,
    InteractionError,
    InteractionSettings,
    solve_cascade_coupled,
)
from solver.interface import SURFACE_NAMES, FlowSummary, SurfaceFlow

from bladegen.app.case import Case


SONIC_EDGE_MACH = 1.2
"""The coupled Euler solution is tried only where every surface's isentropic Mach number stays
below this [-]: the range measured to converge (solver.interaction.euler_coupling; A2 on the
coarse mesh: exit Mach 0.8, peak 1.037, 4 outer steps, and on the medium mesh 5; 0.85, peak 1.094,
8 steps; 0.9, peak 1.197, 8 steps when this was set, not within the default 12 outer steps since
XFOIL's trailing-edge condition (18 with 25); 0.95, peak 1.241: the first Newton solution of the
layers did not converge in 120 iterations). Beyond it the layers are marched one way, with a
warning that says why; a coupling that does not converge gives way to the march too."""


def can_couple(section: BladeSection, summary: FlowSummary, euler: tuple | None = None,
               surfaces: Mapping[str, SurfaceFlow] | None = None) -> str | None:
    """None when the coupled solution applies, else why not (``euler``: the Euler case's (mesh,
    result, passage); ``surfaces``: its surface flow, whose peak Mach number must stay below SONIC_EDGE_MACH)."""
    if summary.solver == "euler" and euler is None:
        return ("the coupled Euler solution needs the case's mesh (`bladegen run`; `bladegen bl` reads the stored "
                "solution only): the boundary layers are marched one way on it")
    if summary.solver == "euler" and surfaces is not None:
        name, peak = max(((n, float(np.max(surfaces[n].mach_is))) for n in SURFACE_NAMES), key=lambda p: p[1])
        if peak >= SONIC_EDGE_MACH:
            return (f"the coupled Euler solution is measured to converge up to an isentropic edge Mach number of "
                    f"{SONIC_EDGE_MACH:g}, and the {name} surface reaches {peak:.3f}: the boundary layers are marched "
                    f"one way on the Euler solution")
    if summary.solver == "euler" and section.rounded_trailing_edge:
        return ("the coupled Euler solution needs the rounded trailing edge's base region closed (the mesh is the "
                "arc's, which has no Kutta point): the boundary layers are marched one way; set the closure "
                "([trailing_edge] closure or [blade] trailing_edge_closure) to couple them")
    if summary.solver not in ("panel", "euler"):
        return (f"the coupled solution needs the panel method (this is the {summary.solver} solution); the boundary "
                f"layers are marched one way on it")
    return None


def coupling_closure(section: BladeSection) -> Closure | None:
    """The dead-air wedge of a rounded trailing edge the flow sees unclosed, for the coupled panel
    solution (module docstring): bladegen's default closure of the designed arc or the file's
    rounding; None when the section is closed already or its edge is a point."""
    if not section.rounded_trailing_edge:
        return None
    from bladegen.blade import close_designed

    if section.kind == "coordinates":
        return close_trailing_edge(section.suction.loop, DEFAULT_LENGTH, section.name)
    return close_designed(section.suction, section.pressure, DEFAULT_LENGTH)[0]


def coupling_note(section: BladeSection) -> str | None:
    """What the warnings say when the coupling closes the section itself (coupling_closure)."""
    if not section.rounded_trailing_edge:
        return None
    return (f"the rounded trailing edge is solved as it is, but the coupled boundary layers leave it at its "
            f"separation points: the coupled panel solution closes its base region by bladegen's default wedge "
            f"({DEFAULT_LENGTH:g} thicknesses), whose base thickness enters the loss")


def closed_points(section: BladeSection, closure: Closure) -> dict[str, np.ndarray]:
    """{surface: (n, 2) points LE -> tip} of ``closure``'s loop (Selig order, tip first and last),
    split at the section's leading edge [blade units]."""
    loop = np.asarray(closure.points)
    le = int(np.argmin(np.hypot(*(loop - np.asarray(section.leading_edge)).T)))
    upper, lower = loop[: le + 1][::-1], loop[le:]
    return dict(zip(("suction", "pressure") if section.suction_is_upper else ("pressure", "suction"), (upper, lower)))


def closure_ends(section: BladeSection, closure: Closure, points: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Arc length from the leading edge [blade units] of each surface's separation point, along
    ``points`` (closed_points)."""
    names = ("suction", "pressure") if section.suction_is_upper else ("pressure", "suction")
    ends = {}
    for name, separation in zip(names, closure.separation):
        line = points[name]
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
        ends[name] = float(arc[int(np.argmin(np.hypot(*(line - separation).T)))])
    return ends


def layer_base(section: BladeSection, ends: Mapping[str, float | None]) -> tuple[float, float] | None:
    """(suction, pressure) arc lengths [b] from the leading edge where a closed trailing edge's
    layers end (``ends``: inputs.march_ends, blade units), None for a point trailing edge."""
    if ends["suction"] is None or ends["pressure"] is None:
        return None
    return ends["suction"] / section.axial_chord, ends["pressure"] / section.axial_chord


def coupled_solution(case: Case, section: BladeSection, surfaces: Mapping[str, SurfaceFlow],
                     conditions: ViscousConditions, n_crit: float | None,
                     ends: Mapping[str, float | None], own: Closure | None = None) -> CoupledSolution:
    """The coupled solution of the stored panel surfaces (``n_crit``: the [viscous] table's, None:
    from Tu; ``ends``: where a closed trailing edge's layers end, inputs.march_ends), or of the
    section closed by ``own`` (coupling_closure); CaseError when it cannot be made."""
    chord, origin = section.axial_chord, section.leading_edge
    if own is None:
        raw = {name: np.c_[surfaces[name].x, surfaces[name].y] for name in SURFACE_NAMES}
    else:
        raw = closed_points(section, own)
        ends = closure_ends(section, own, raw)
    points = {name: (raw[name] - np.asarray(origin)) / chord for name in SURFACE_NAMES}
    settings = InteractionSettings(n_crit=n_crit)
    try:
        return solve_cascade_coupled(points["suction"], points["pressure"], section.inlet_angle,
                                     section.pitch / chord, conditions, settings, layer_base(section, ends))
    except (InteractionError, ValueError) as error:
        raise CaseError(f"{case.source}: [viscous]: the coupled solution cannot be made: {error}") from None


def euler_coupled_solution(case: Case, section: BladeSection, euler: tuple, conditions: ViscousConditions,
                           n_crit: float | None, ends: Mapping[str, float | None]) -> CoupledSolution:
    """The coupled Euler solution on ``euler`` = (mesh, the inviscid EulerResult or None, the Passage
    it was solved on or None), in the case's flow and Euler settings (``ends`` as coupled_solution's);
    CaseError when it cannot be made."""
    from solver.euler import EulerFlowConditions
    from solver.interaction.euler_coupling import EulerCouplingSettings, solve_euler_coupled

    mesh, inviscid, passage = euler
    f = case.flow
    flow = EulerFlowConditions(inlet_angle_deg=section.inlet_angle, exit_mach_is=f.exit_mach, p01=f.total_pressure,
                               T01=f.total_temperature, gamma=f.gamma, gas_constant=f.gas_constant,
                               exit_angle_guess_deg=section.exit_angle)
    settings = dataclasses.replace(case.solver.settings_for("euler"), progress=False)
    try:
        return solve_euler_coupled(mesh, flow, conditions, EulerCouplingSettings(InteractionSettings(n_crit=n_crit)),
                                   settings, inviscid, layer_base(section, ends), passage).coupled
    except (InteractionError, ValueError) as error:
        raise CaseError(f"{case.source}: [viscous]: the coupled Euler solution cannot be made: {error}") from None
