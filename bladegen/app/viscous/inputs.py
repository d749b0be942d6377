"""The boundary layers of a flow solution (``[viscous]``): inputs, trailing-edge region, summary.

Inputs. ``solver.boundary_layer`` works in axial chords b. Each surface's points (in the blade's
unit of length, leading edge to trailing edge) are scaled by the section's axial chord and
measured from its leading edge: s/b, (x - x_LE)/b, (y - y_LE)/b; the edge velocity comes from
the isentropic surface Mach number of the solution (p/p01). The conditions are Re and Tu of
[viscous]; the isentropic exit Mach number M2, gamma and T01 of [flow] (Re is defined on that
exit state); the solution's exit flow angle alpha2 (the mixing width w = S cos(alpha2)); the
pitch S/b and the trailing-edge thickness t/b of the section: 0 for a designed blade (a wedge) or
a coordinate blade's point trailing edge, and for a rounded or blunt trailing edge closed by
bladegen.closure the base thickness d between its separation points (where the surfaces leave
the rounding, or the corners of a blunt base): the march ends there (the wedge beyond models the
dead-air base region, whose loss is Denton's base-pressure term -Cpb t/w).

Trailing-edge region. The inviscid velocity of a wedge trailing edge falls towards the
stagnation point the wedge has in inviscid flow; a viscous flow leaves the trailing edge without
it. On the paper's blades (Euler, exit Mach 0.8, Re 8e5, Tu 1 %) both surfaces decelerate over
the last 1.5-2 % of the chord (the pressure-side Mach number peaks at x = 0.981-0.985), and the
layers there separate at x = 0.995-0.996 (suction, turbulent) and 0.997-0.998 (pressure,
laminar) on the coarse, medium and fine meshes alike, so it is the inviscid model, not the mesh.
The march still runs to the trailing edge, so theta_te and delta*_te are Denton's trailing-edge
values: the profile loss is mesh-independent there (A1 0.0317-0.0318, A2 0.0312 on all three
meshes), while stopping the march 1 % or 2 % of the chord earlier gives A2 0.026-0.027 and
0.023. A separation within TRAILING_EDGE_REGION of a surface's
trailing edge is reported apart, as ``trailing_edge_separation_x``; ``separation_x`` is the
first separation upstream of it (a laminar bubble included: its reattachment is reported too).
"""

from __future__ import annotations

from collections.abc import Mapping
import dataclasses
from dataclasses import dataclass

import numpy as np

from bladegen.errors import CaseError
from bladegen.section import BladeSection
from solver.boundary_layer import (
    BoundaryLayerInputError,
    BoundaryLayerSolution,
    SurfaceBoundaryLayer,
    SurfaceDistribution,
    ViscousConditions,
    solve_boundary_layers,
)
from solver.boundary_layer.loss import profile_loss
from solver.interaction import CoupledSolution
from solver.interface import SURFACE_NAMES, FlowSummary, SurfaceFlow
from solver.solvers import SOLVERS

from bladegen.app.case import Case, ViscousSpec
from bladegen.app.viscous.coupled import (
    can_couple,
    coupled_solution,
    coupling_closure,
    coupling_note,
    euler_coupled_solution,
)
from bladegen.app.viscous.summary import SKIPPED_KEY

TRAILING_EDGE_REGION = 0.02
"""Length of the trailing-edge region, upstream of each surface's trailing edge [b] (module
docstring)."""
SEPARATED_LIMIT = 0.1
"""Largest separated part of a surface (upstream of its trailing-edge region, by x) that the
result carries without a warning [-]: a short laminar bubble (A2 at Re 5e4, Tu 1 %, coupled:
x = 0.255..0.346) is resolved; a longer bubble or an open separation (A2 at Re 5e3: 20 % of the
suction side) gets a warning, as the integral method only estimates its loss."""
SUMMARY_KEYS = ("transition_x", "transition_kind", "transition_criterion", "separation_x", "theta_te",
                "delta_star_te", "profile_loss", "boundary_layer")
"""The keys the boundary layers add to summary.json."""
STAGE_KEYS = SUMMARY_KEYS + (SKIPPED_KEY,)
"""Every key the boundary-layer stage may add to summary.json (and removes when it runs again)."""


class EdgeVelocityUndefined(CaseError):
    """The flow solution has no edge velocity where the boundary layer needs one (the panel
    method's Karman-Tsien Mach number out of its range): no boundary layer can stand on it. A run
    goes on without the boundary layers and says why; `bladegen bl` refuses."""


@dataclass(frozen=True, eq=False)
class ViscousResult:
    """The boundary layers of one flow solution, with what the application adds to them."""

    conditions: ViscousConditions
    solution: BoundaryLayerSolution
    trailing_edge_start: Mapping[str, float]
    """x where each surface's trailing-edge region starts [b]."""
    warnings: tuple[str, ...]
    """About the inviscid answer it stands on and the march itself; empty when there is nothing to say."""
    coupled: CoupledSolution | None = None
    """The coupled viscous-inviscid solution the layers come from (bladegen.app.viscous.coupled);
    None for the one-way march."""

    @property
    def method(self) -> str:
        """'coupled (panel)', 'coupled (euler)' or 'one-way march'."""
        if self.coupled is None:
            return "one-way march"
        return "coupled (euler)" if self.coupled.boundary_layers.methods["interaction"].startswith("euler") \
            else "coupled (panel)"

    @property
    def converged(self) -> bool:
        """False when the march flagged a station or the coupling did not converge."""
        return self.solution.converged and (self.coupled is None or self.coupled.converged)

    def surface(self, name: str) -> SurfaceBoundaryLayer:
        return getattr(self.solution, name)

    def _separations(self, name: str) -> list[float]:
        layer = self.surface(name)
        return sorted(x for x in (layer.laminar_separation_x, layer.turbulent_separation_x) if x is not None)

    def separation_x(self, name: str) -> float | None:
        """First separation upstream of the trailing-edge region [b], None when none."""
        return next((x for x in self._separations(name) if x < self.trailing_edge_start[name]), None)

    def separated_fraction(self, name: str) -> float:
        """The part of a surface's axial extent upstream of its trailing-edge region over which the
        layer is separated (reversed wall shear, Cf < 0, at either end of an interval; by x) [-]."""
        layer = self.surface(name)
        x, end = np.asarray(layer.x), self.trailing_edge_start[name]
        separated = np.asarray(layer.cf) < 0.0
        inside = np.minimum(x[1:], end) - np.minimum(x[:-1], end)
        length = end - float(x[0])
        return float(np.sum(np.abs(inside) * (separated[1:] | separated[:-1]))) / length if length > 0 else 0.0

    def trailing_edge_separation_x(self, name: str) -> float | None:
        """First separation inside the trailing-edge region [b], None when none."""
        return next((x for x in self._separations(name) if x >= self.trailing_edge_start[name]), None)

    @property
    def profile_loss(self) -> float:
        """Mixed-out total-pressure loss coefficient Y = (p01 - p02)/(p01 - p2) [-]."""
        return self.solution.profile_loss.total_pressure_loss

    def _per_surface(self, value) -> dict:
        """{"suction": value("suction"), "pressure": value("pressure")}."""
        return {name: value(name) for name in SURFACE_NAMES}

    def _field(self, key: str) -> dict:
        """A field of SurfaceBoundaryLayer per surface."""
        return self._per_surface(lambda name: getattr(self.surface(name), key))

    def summary(self) -> dict:
        """The keys added to summary.json (SUMMARY_KEYS): per-surface figures as
        {"suction": ..., "pressure": ...}, None where there is none."""
        per, field, c = self._per_surface, self._field, self.conditions
        return {
            "transition_x": field("transition_x"),
            "transition_kind": field("transition_kind"),
            "transition_criterion": field("transition_criterion"),
            "separation_x": per(self.separation_x),
            "theta_te": field("theta_te"),
            "delta_star_te": field("delta_star_te"),
            "profile_loss": self.profile_loss,
            "boundary_layer": {
                "reynolds": c.reynolds, "turbulence_intensity": c.turbulence_intensity,
                "methods": dict(self.solution.methods), "exit_mach": c.exit_mach, "exit_flow_angle_deg": c.exit_angle,
                "trailing_edge_thickness": c.trailing_edge_thickness,
                "base_pressure_coefficient": c.base_pressure_coefficient,
                "loss": self.solution.profile_loss.to_json(),
                "laminar_separation_x": field("laminar_separation_x"),
                "reattachment_x": field("reattachment_x"),
                "turbulent_separation_x": field("turbulent_separation_x"),
                "trailing_edge_region": TRAILING_EDGE_REGION,
                "trailing_edge_separation_x": per(self.trailing_edge_separation_x),
                "separated_fraction": per(self.separated_fraction),
                "stagnation": self.solution.stagnation.to_json(),
                "converged": self.converged,
                "warnings": list(self.warnings),
                "interaction": None if self.coupled is None else self.coupled.to_json(),
                "interaction_method": self.method,
            },
        }


def march_ends(section: BladeSection) -> dict[str, float | None]:
    """Arc length from the leading edge where each surface's march ends: the separation points
    of a closed trailing edge; None (the trailing edge) otherwise."""
    closure = section.closure
    if closure is None:
        return dict.fromkeys(SURFACE_NAMES)
    ends = {}
    for surface, point in zip(section.upper_and_lower(), closure.separation):
        ends[surface.name] = float(surface.arc_length(np.array(surface.nearest_parameter(point))))
    return ends


def trailing_edge_thickness(section: BladeSection) -> float:
    """t [blade units]: the base thickness of a closed trailing edge, else 0 (module docstring)."""
    return 0.0 if section.closure is None else float(section.closure.thickness)


def flagged(summary: FlowSummary) -> list[str]:
    """Warnings about the inviscid answer the boundary layer is computed on."""
    notes = []
    if not summary.converged:
        notes.append(f"the {summary.solver} solution did not converge ({summary.reason}): the boundary layer is "
                     f"computed on a flagged inviscid answer")
    if not summary.within_range:
        notes.append(f"the {summary.solver} solution is partly outside its method's range ("
                     f"{'; '.join(summary.warnings)}): the boundary layer there rests on an edge velocity that "
                     f"is not to be trusted")
    return notes


def refuse_singular_trailing_edge(case: Case, surfaces: Mapping[str, SurfaceFlow], summary: FlowSummary,
                                  ends: Mapping[str, float | None]) -> None:
    """CaseError when the march would end on a solver's singular trailing-edge speed.

    A march that runs to the trailing-edge point (no closure: a wedge or an unclosed rounding)
    takes the solution's speed there. The panel method's is its Kutta point's, finite and
    mesh-dependent where the inviscid flow stagnates: on A2 at exit Mach 0.5, ue/u2 jumps from 0.90
    to 3.19 at x = 1, theta falls from 6.2e-3 to 4.8e-4 in that last step and Y comes out 0.0021
    where Euler gives 0.0309 (issue 23). The one-way march has no cure for it (a viscous-inviscid
    coupling, interaction = true, does), so it is refused."""
    if SOLVERS.get(summary.solver).resolves_trailing_edge:
        return
    sharp = [name for name in SURFACE_NAMES if ends[name] is None]
    if not sharp:
        return
    flow = surfaces[sharp[0]]
    last = f"{flow.mach_is[-1]:.3f}" if np.isfinite(flow.mach_is[-1]) else "undefined"
    jump = f"M_is {flow.mach_is[-2]:.3f} -> {last} at its last point"
    raise CaseError(
        f"{case.source}: [viscous]: the {summary.solver} solution's speed at the trailing edge is the singular speed of "
        f"its Kutta point ({sharp[0]} surface: {jump}), and the boundary layer marched onto it gives a wrong "
        f"theta_te and profile loss: couple the layers to the flow ([viscous] interaction = true, the default), "
        f"solve with the Euler solver ([solver] name = \"euler\" or --solver euler), or give a coordinate "
        f"blade's rounded or blunt trailing edge a [blade] trailing_edge_closure")


def distributions(case: Case, section: BladeSection, surfaces: Mapping[str, SurfaceFlow],
                  summary: FlowSummary, march: bool = True) -> dict[str, SurfaceDistribution]:
    """The boundary-layer inputs of both surfaces, in axial chords from the leading edge; for a
    one-way ``march``, refused on a singular trailing-edge speed (the coupled solution is not)."""
    chord, origin = section.axial_chord, section.leading_edge
    ends = march_ends(section)
    if march:
        refuse_singular_trailing_edge(case, surfaces, summary, ends)
    out = {}
    for name in SURFACE_NAMES:
        flow = surfaces[name]
        keep = np.ones(flow.s.size, dtype=bool) if ends[name] is None else flow.s <= ends[name]
        bad = keep & ~np.isfinite(flow.mach_is)
        if bad.any():
            x = (flow.x[bad] - origin[0]) / chord
            raise EdgeVelocityUndefined(
                f"{case.source}: [viscous]: the {summary.solver} solution's {name}-surface Mach number is not "
                f"defined at {int(bad.sum())} point{'s' if bad.sum() > 1 else ''} (x = {x.min():.3f}..{x.max():.3f})"
                f"{': ' + '; '.join(summary.warnings) if summary.warnings else ''}. The boundary layer needs "
                f"an edge velocity everywhere: solve with the Euler solver ([solver] name = \"euler\" or "
                f"--solver euler) or at a lower [flow] exit_mach")
        out[name] = SurfaceDistribution(name, flow.s[keep] / chord, (flow.x[keep] - origin[0]) / chord,
                                        (flow.y[keep] - origin[1]) / chord, flow.mach_is[keep])
    return out


def boundary_layers(case: Case, section: BladeSection, surfaces: Mapping[str, SurfaceFlow], summary: FlowSummary,
                    spec: ViscousSpec | None = None, euler: tuple | None = None) -> ViscousResult:
    """March both surfaces of a flow solution (``spec``: the case's [viscous] unless given), or
    couple them (``euler``: an Euler case's (mesh, inviscid result or None, its Passage or None), which it couples on);
    a coupled Euler solution that does not converge gives way to the one-way march on the Euler
    solution, with a warning that says so (a coupled panel solution that does not converge stays,
    flagged); raises CaseError when the solution cannot carry a boundary layer."""
    spec = spec or case.viscous
    if spec is None:
        raise CaseError(f"{case.source}: no [viscous] table: add one with reynolds and turbulence_intensity "
                        f"to compute the boundary layers")
    chord = section.axial_chord
    why_not = can_couple(section, summary, euler, surfaces) if spec.interaction else None
    coupling = spec.interaction and why_not is None
    inputs = distributions(case, section, surfaces, summary, march=not coupling)
    own = coupling_closure(section) if coupling and summary.solver == "panel" else None
    conditions = ViscousConditions(
        reynolds=spec.reynolds, turbulence_intensity=spec.turbulence_intensity, exit_mach=case.flow.exit_mach,
        pitch=section.pitch / chord, exit_angle=summary.exit_flow_angle_deg, gamma=case.flow.gamma,
        total_temperature=case.flow.total_temperature,
        trailing_edge_thickness=(trailing_edge_thickness(section) if own is None else own.thickness) / chord,
        base_pressure_coefficient=spec.base_pressure_coefficient)
    warnings = flagged(summary)
    coupled = None
    if coupling and summary.solver == "euler":
        coupled = euler_coupled_solution(case, section, euler, conditions, spec.settings.n_crit, march_ends(section))
        if not coupled.converged:  # the Euler solution stands: its layers are marched one way, and that is said
            warnings.append(f"the coupled Euler solution did not converge ({coupled.message}): the boundary layers "
                            f"are marched one way on the inviscid Euler solution instead (method: one-way march)")
            coupled, coupling = None, False
            inputs = distributions(case, section, surfaces, summary, march=True)
    elif coupling:
        coupled = coupled_solution(case, section, surfaces, conditions, spec.settings.n_crit, march_ends(section),
                                   own)
    if coupled is not None:
        solution = coupled.boundary_layers
        if own is not None:  # the loss mixes out at the exit angle of the closed section the layers are coupled on
            conditions = dataclasses.replace(conditions, exit_angle=coupled.exit_flow_angle_deg)
            solution = dataclasses.replace(solution, profile_loss=profile_loss(solution.suction, solution.pressure,
                                                                               conditions))
        if not coupled.converged:
            warnings.append(f"the coupled viscous-inviscid solution did not converge ({coupled.message}): its "
                            f"boundary layers and loss are flagged")
    else:
        if why_not is not None and (summary.solver == "panel" or euler is not None):
            warnings.append(why_not)
        try:
            solution = solve_boundary_layers(inputs, conditions, spec.settings)
        except BoundaryLayerInputError as error:
            raise CaseError(f"{case.source}: [viscous]: the boundary layer cannot be marched on the "
                            f"{summary.solver} solution: {error}") from None
    if own is not None:
        warnings.append(coupling_note(section))
    elif section.rounded_trailing_edge:
        warnings.append("the trailing edge is rounded and not closed: the march follows the rounding to the file's "
                        "trailing-edge point and the base region is not modelled (t = 0); close it with [blade] "
                        "trailing_edge_closure")
    for name in SURFACE_NAMES:
        layer = getattr(solution, name)
        if not layer.converged:
            warnings.append(f"{name} boundary layer: {layer.message}; its values there are flagged")
    ends = inputs if own is None else {name: getattr(solution, name) for name in SURFACE_NAMES}  # own: the layers end at S
    te_start = {name: float(ends[name].x[-1]) - TRAILING_EDGE_REGION for name in SURFACE_NAMES}
    result = ViscousResult(conditions, solution, te_start, tuple(warnings), coupled)
    return dataclasses.replace(result, warnings=result.warnings + separation_warnings(result))


def separation_warnings(result: ViscousResult) -> tuple[str, ...]:
    """A warning for each surface separated over more than SEPARATED_LIMIT of its extent."""
    notes = []
    for name in SURFACE_NAMES:
        fraction = result.separated_fraction(name)
        if fraction > SEPARATED_LIMIT:
            notes.append(f"{name} boundary layer: separated over {100 * fraction:.0f} % of the surface upstream of "
                         f"the trailing-edge region (first at x = {result.separation_x(name):.3f}): the integral "
                         f"method only estimates the loss of so large a separation; take Y as an estimate")
    return tuple(notes)
