"""The Euler solver coupled with the integral boundary layers: transpiration on the blade,
quasi-simultaneous iteration with the panel method's source influence, corrected, as the
interaction law.

    from solver.interaction.euler_coupling import solve_euler_coupled
    result = solve_euler_coupled(mesh, flow, conditions)
    result.coupled.boundary_layers.profile_loss, result.converged, result.euler

Method. The displacement of the layers enters the Euler flow as transpiration: through each blade
wall face the mass flux rho_w v_n = d(rho_e ue delta*)/ds (solver.euler.bcs.transpiration; the
faces of a side inject its trailing-edge rho_e ue delta*, solver.interaction.euler_transfer). The
boundary layers, the wake and their transition are those of the coupled panel solution, imported
from it (the station layout, the integral equations and Newton's method of solver.interaction),
with the edge speed given by Veldman's quasi-simultaneous interaction law (Veldman 1981, "New,
quasi-simultaneous method to calculate interacting boundary layers", AIAA J. 19(1); 2009,
"A simple interaction law for viscous-inviscid interaction", J. Eng. Math. 65): at outer step k

    ue = ue_E(m_k) + D (m - m_k),

ue_E(m_k) the Euler edge speed with the transpiration of the mass defects m_k of the previous
step and D the interaction law (solver.interaction.euler_law: the panel method's source
influence, Prandtl-Glauert scaled about the exit state and corrected by the Euler responses
measured at the steps before), which Newton solves simultaneously with the integral equations,
as in the panel coupling: a laminar bubble, where the layers' response to a prescribed ue is
singular, does not blow up the iteration as it would the direct one (ue = ue_E(m_k)). D only
steers the iteration: once m_{k+1} = m_k the edge speed is the Euler one. The wake's
displacement is not blown into the Euler mesh (it has no wake boundary): its effect is the panel
sources' of the wake, D_w m_w, on top of ue_E, the Euler speed sampled along the panel wake line
(its direction, the mean of the trailing-edge bisector and the exit flow, is the panel
coupling's). Each Euler solve after the first starts from the previous Euler solution (warm
start, WARM_CFL from its first step: the change is small) on the same solve.Passage (face mesh,
discretisation and LU factors kept: the inviscid solve's own where it is handed over), to WARM_ORDERS below its first residual (fewer once the
interface residual is small, warm_orders); each Newton solution (to EARLY_NEWTON_TOLERANCE in
the early outer steps) from the previous layers (and, where that fails, once more from the march's start,
solver.interaction.solve.initial_iterate), the first from the march's start on the Euler speed.

Converged when the Euler edge speed with the transpiration of the last layers (plus the wake's
D_w m_w), at every station, differs from the layers' own ue by less than ``tolerance`` x V2 (the
interface residual), the last Newton solution (to the settings' tolerance) and the last Euler
solve converged. Otherwise flagged;
a Newton solution of the layers that does not converge ends the iteration at once.
Units: the layers' speeds and mass defects are in the panel method's units (V1 = 1, m = ue
delta*); a speed ue/u2 of the Euler wall is V2 ue/u2 there, V2 = cos(alpha1)/cos(alpha2) of the
panel solution (the edge map of the Newton iteration is then the identity, no Karman-Tsien).
A trailing edge closed by a dead-air wedge (``separation``) couples as on the panel method (the layers
end at the separation points; the wedge's wall faces take no flux, euler_transfer).
Measured (A2, Re 8e5, Tu 1 %, coarse mesh): at exit Mach 0.8, with a supersonic pocket on the
suction surface (peak 1.037), 4 outer steps; 0.85 (peak 1.094) 8 (7 before the trailing-edge
row of the law, euler_law); 0.9 (peak 1.197) 18 (the default max_outer 25: not within 12, Y
0.03910; before that row, and with XFOIL's trailing-edge condition, the 9th step's Newton solution
did not converge in 120 iterations; 8 steps before that condition); at 0.95 (peak 1.241) the first
Newton solution of the layers did not converge in 120 iterations: the range
bladegen.app.viscous.coupled.SONIC_EDGE_MACH allows is up to 1.2.
Not done: a cascade that turns the flow counter-clockwise (InteractionError), a blunt (open)
trailing edge.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np

from solver.boundary_layer.edge import EdgeGas
from solver.boundary_layer.inputs import ViscousConditions
from solver.boundary_layer.transition.en import critical_n
from solver.euler.bcs.transpiration import TranspirationWall
from solver.euler.conditions import EulerSettings, EulerFlowConditions
from solver.euler.solve import EulerResult, Passage, solve_passage, state_from_result
from solver.panel.adapter import contour_turns_counter_clockwise
from solver.panel.geometry import check_flow

from .errors import InteractionError
from .euler_transfer import contour_gamma, face_mass_flux, panel_sources, wake_weights, wall_places
from .euler_law import InteractionLaw
from .influence import TrailingEdgeSpeed, source_panels
from .layout import LOWER, UPPER, build_layout, inviscid_stagnation
from .layout import WAKE as WAKE_BRANCH
from .newton import Coupling, Iterate, iterate_with_retry
from .panelling import blade_contour
from .results import CoupledSolution, collect
from .settings import InteractionSettings
from .solve import initial_iterate, single_threaded

WARM_CFL = 1e4
"""CFL number of the first pseudo-time step of a warm-started Euler solve."""
WARM_ORDERS = 2.0
"""Residual drop [orders] of a warm-started Euler solve, from its first residual, which is that
of the last step's change of the transpiration: the Euler error left is 1 % of that change. A2 at
exit Mach 0.8, coarse mesh, the law D/beta: 4 outer steps with 2 orders as with 4, the interface
residuals within 15 % of each other, Y 0.02811 against 0.02810, 3-4 Euler iterations a step
instead of 6-7 (measured). The converged coupling's last Euler solution is then taken further
on the same transpiration (polished, POLISH_ROUNDS), so the flow it reports conserves mass as a 4-order
solve does: to the 1e-8 of the inflow the 2-order solves leave at 1e-8-1e-7 (measured), where
its mass balance is not already within POLISH_BALANCE."""
EARLY_NEWTON_TOLERANCE = 1e-4
EARLY_FACTOR = 10.0
"""The layers' Newton solution of the first outer step, and of a step after one whose interface
residual was EARLY_FACTOR times the tolerance or more, stops at EARLY_NEWTON_TOLERANCE (the largest
relative change of a step; the settings' when that is looser) instead of the settings' 1e-6: its
layers only set the next transpiration, changed again by the next step (Newton's last steps
of 1e-4-1e-7 cost 1-2 iterations; A2 medium at exit Mach 0.8: 38 Newton iterations over its 5
steps instead of 43, the same interface residuals and Y; measured). Such a step does not end the
coupling: one whose residual meets the tolerance is followed by a step solved to the settings'."""
MIN_WARM_ORDERS = 1.0
"""The fewest orders of a warm solve after a small interface residual (warm_orders)."""
POLISH_BALANCE = 1e-8
"""|(outflow - inflow - injected) / inflow| of the converged coupling's last Euler solution below
which it is not polished: the polish moves the interface residual by less than 1e-3 of itself (A2
medium at exit Mach 0.8: 1.933e-4 V2 before and after; measured) and takes 6-14 Euler iterations."""
POLISH_ORDERS = 0.25
POLISH_ROUNDS = 8
"""The polish is solves of POLISH_ORDERS each (from each one's first residual) until the mass
balance is within POLISH_BALANCE, at most POLISH_ROUNDS of them: the error left is a slow mode
that the defect correction takes down at some 0.05 orders an iteration while the balance falls
some 4.5 orders for each order of the residual. One solve of WARM_ORDERS instead ran to its
outputs' stationarity: A2 medium at exit Mach 0.8 (local law, 3 outer steps) 13 iterations from
a balance of 1.2e-7 to 4.8e-11; two rounds 8 (2.2e-8, then -3.5e-9; measured)."""


@dataclass(frozen=True)
class EulerCouplingSettings:
    """Settings of the outer iteration; ``interaction`` those of the layers' Newton solutions."""

    interaction: InteractionSettings = InteractionSettings()
    max_outer: int = 25
    """Outer steps at most: A2 coarse at exit Mach 0.9 (peak 1.197, within SONIC_EDGE_MACH) takes 18
    (module docstring); 12 left it flagged."""
    tolerance: float = 1e-3
    """Interface residual [V2] (module docstring)."""

    def __post_init__(self):
        if not isinstance(self.max_outer, int) or not 1 <= self.max_outer <= 100:
            raise InteractionError(f"max_outer={self.max_outer!r} must be an integer in [1, 100]")
        if not (isinstance(self.tolerance, float) and 1e-6 <= self.tolerance <= 1e-1):
            raise InteractionError(f"tolerance={self.tolerance!r} must be a number in [1e-6, 1e-1]")


@dataclass(frozen=True)
class OuterStep:
    """One outer step: the Newton solution of the layers, then the Euler solve with their transpiration."""

    newton_iterations: int
    newton_converged: bool
    euler_iterations: int
    euler_converged: bool
    interface_residual: float
    """max |ue_E + D_w m_w - ue| over the stations after the Euler solve [V2] (module docstring);
    after a Newton solution that failed (the coupling stops there, flagged, without an Euler
    solve), the residual of its own interaction law."""
    injected: float
    """Mass flow through the blade wall into the passage [non-dimensional, rho01 sqrt(R T01) b]."""
    newton_tolerance: float
    """The tolerance the layers' Newton solution was converged to (EARLY_NEWTON_TOLERANCE or the settings')."""


@dataclass(frozen=True, eq=False)
class EulerCoupledSolution:
    """The coupled layers (converged, iterations = outer steps, residual = interface residual,
    message: of the whole coupling), the Euler solution with their transpiration, the inviscid one."""

    coupled: CoupledSolution
    euler: EulerResult
    inviscid: EulerResult
    steps: tuple[OuterStep, ...]
    mass_balance_error: float
    """(outflow - inflow - injected) / inflow of the last Euler solution."""
    injected_fraction: float
    """Injected mass flow / inflow."""
    wall_s: float
    polish_iterations: int
    """Euler iterations of the last solution's polish (0: not polished, POLISH_BALANCE)."""

    @property
    def converged(self) -> bool:
        return self.coupled.converged

    def to_json(self) -> dict:
        return {**self.coupled.to_json(), "method": "euler, transpiration, quasi-simultaneous (Veldman)",
                "outer_steps": [dataclasses.asdict(s) for s in self.steps],
                "euler_iterations": int(sum(s.euler_iterations for s in self.steps) + self.inviscid.iterations
                                        + self.polish_iterations),
                "polish_iterations": self.polish_iterations,
                "mass_balance_error": self.mass_balance_error, "injected_fraction": self.injected_fraction,
                "inviscid_wall_s": self.inviscid.wall_s}


def _copy(it: Iterate) -> Iterate:
    """An iterate of its own (Newton changes its arrays in place)."""
    return Iterate(c3=it.c3.copy(), theta=it.theta.copy(), mass=it.mass.copy(), ue=it.ue.copy(), kind=it.kind.copy())


def identity_edge(r):
    """The Newton iteration's edge map (ue_c, d ue_c/dr) for Euler speeds: ue_c = ue/V2 (module docstring)."""
    return r, np.ones_like(r)


class EulerSampler:
    """The Euler solution in the coupling's terms: gamma on the contour and the velocity at the
    wake points ``wake`` (complex, the panel wake's nodes after its first)."""

    def __init__(self, mesh, blade_faces, contour, gas: EdgeGas, v2: float, flow: EulerFlowConditions,
                 wake: np.ndarray, centres: np.ndarray):
        self.places = wall_places(mesh, blade_faces, contour)
        self.wake_weights = wake_weights(wake, centres, float(mesh.pitch))
        self.contour, self.gas, self.v2 = contour, gas, v2
        self.u2 = gas.q2 * math.sqrt(flow.gamma * flow.gas_constant * flow.T01)
        """Isentropic exit speed [m/s]: the Euler result's velocities over it are ue/u2."""

    def gamma(self, result: EulerResult) -> np.ndarray:
        return contour_gamma(self.places, result.wall.mach_is, result.u + 1j * result.v, self.contour, self.gas,
                             self.v2)

    def node_mach(self, gamma: np.ndarray) -> np.ndarray:
        """The isentropic Mach number at the contour nodes of the vortex density ``gamma`` (panel
        units): the edge state's (EdgeGas.state) at ue/u2 = |gamma| / V2."""
        return np.sqrt(self.gas.state(np.abs(gamma) / self.v2)[0])

    def wake(self, result: EulerResult) -> np.ndarray:
        """u - i v at the wake points in panel units (the SourcePanels convention)."""
        return np.conj(self.wake_weights.velocity(result.u + 1j * result.v)) * self.v2 / self.u2

    def panels(self, base, gamma: np.ndarray, wake: np.ndarray, sigma: np.ndarray):
        """The panel solution whose inviscid speeds are the Euler ones (gamma, the wake velocity)
        less the influence G sigma of the blade sources sigma of the last layers (G: ``base``'s); a
        point trailing edge's speed is the Euler flow's there (the mean of both sides' samples), its
        law the panel method's trailing-edge condition (solver.interaction.influence.trailing_edge_speed)."""
        n = sigma.size
        te = base.trailing_edge
        if te is not None:
            te = TrailingEdgeSpeed(0.5 * float(gamma[0] - gamma[-1]) - float(te.speed_sigma[:n] @ sigma), te.speed_sigma)
        return dataclasses.replace(base, gamma=gamma - base.gamma_sigma[:, :n] @ sigma,
                                   wake_velocity=wake - base.wake_sigma[:, :n] @ sigma, trailing_edge=te)

    def euler_mass(self, ue_c: np.ndarray, dstar: np.ndarray) -> np.ndarray:
        """rho_e ue delta* in Euler units (rho01, sqrt(R T01), b) from ue/u2 (isentropic edge)."""
        q = ue_c * self.gas.q2
        t_ratio = 1.0 - self.gas.gm1h * q * q
        return t_ratio ** self.gas.inv_gm1 * q * math.sqrt(self.gas.gamma) * dstar


def solve_euler_coupled(mesh, flow: EulerFlowConditions, conditions: ViscousConditions,
                        settings: EulerCouplingSettings | None = None,
                        euler_settings: EulerSettings = EulerSettings(progress=False),
                        inviscid: EulerResult | None = None,
                        separation: tuple[float, float] | None = None,
                        passage: Passage | None = None) -> EulerCoupledSolution:
    """The coupled solution (module docstring) on the passage ``mesh`` (axial chords, blade
    ``surface_nodes``); ``inviscid``: the inviscid Euler solution of the same mesh and flow when it
    is at hand; ``separation``: a closed trailing edge's separation points (solver.interaction.solve_coupled's);
    ``passage``: the Passage that inviscid solution was solved on, with its LU factors (solver.euler.
    sequencing's ``keep_passage``), for the warm solves (Passage.adopt: ValueError if it was built for
    another mesh, flow or discretisation), instead of a new one.
    Raises InteractionError for input it cannot take; a coupling that does not converge
    is returned flagged."""
    start = time.perf_counter()
    settings = settings or EulerCouplingSettings()
    suction = mesh.points[np.asarray(mesh.surface_nodes["suction"])]
    pressure = mesh.points[np.asarray(mesh.surface_nodes["pressure"])]
    if contour_turns_counter_clockwise(suction, pressure):
        raise InteractionError("the Euler coupling takes cascades that turn the flow clockwise (suction surface "
                               "above); this one turns it counter-clockwise")
    check_flow(flow.inlet_angle_deg, float(mesh.pitch), None, conditions.gamma)
    contour, te_gap = blade_contour(suction, pressure, settings.interaction.panel_points, separation)
    if inviscid is None:
        inviscid = solve_passage(mesh, flow, euler_settings)
    # one BLAS thread for the dense solves (D's, Newton's: solver.interaction.solve.single_threaded)
    with single_threaded(), np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        base = source_panels(contour, flow.inlet_angle_deg, float(mesh.pitch), settings.interaction.wake_points)
        gas = EdgeGas(conditions)
        v2 = float(np.cos(np.radians(flow.inlet_angle_deg)) / np.cos(np.radians(base.exit_angle_deg)))
        # the warm solves stop at warm_orders (each solve's tolerance_orders; the settings' stay those
        # the passage's stepper was built with)
        warm = dataclasses.replace(euler_settings, cfl_start=max(WARM_CFL, euler_settings.cfl_start))
        passage = _warm_passage(passage, mesh, flow, warm)
        sampler = EulerSampler(mesh, passage.fm.boundaries["blade"], contour, gas, v2, flow, base.wake[1:],
                               passage.fm.centres)
        n_crit = (settings.interaction.n_crit if settings.interaction.n_crit is not None
                  else critical_n(conditions.turbulence_intensity))
        euler, steps, sigma, polish = inviscid, [], np.zeros(contour.nodes.size - 1), 0
        gamma = sampler.gamma(euler)
        law = InteractionLaw(base, conditions.exit_mach, sampler.node_mach(gamma))
        panels = sampler.panels(law.base(), gamma, sampler.wake(euler), sigma)
        try:
            s0 = inviscid_stagnation(panels.gamma, contour)
        except ValueError as error:
            raise InteractionError(f"the Euler solution: {error}") from None
        coupling = Coupling(panels, contour, build_layout(panels, contour, s0), gas, n_crit, te_gap, identity_edge, v2)
        it = initial_iterate(coupling, coupling.set_xi(coupling.layout.xi.copy()), conditions.reynolds)
        layout = coupling.layout
        for _ in range(settings.max_outer):
            newton_tolerance = settings.interaction.tolerance
            if not steps or steps[-1].interface_residual >= EARLY_FACTOR * settings.tolerance:
                newton_tolerance = max(newton_tolerance, EARLY_NEWTON_TOLERANCE)
            # from the previous layers; where that fails, from the march's start (newton.RETRY_CAPS)
            report, xi, solved, layers = iterate_with_retry(
                coupling, _copy(it), lambda c: initial_iterate(c, c.set_xi(c.layout.xi.copy()), conditions.reynolds),
                settings.interaction.max_iterations, newton_tolerance, start_is_fresh=not steps)
            it, layout = layers, solved.layout
            if not report.converged:    # its layers are not to be blown into the Euler flow: flagged here
                mismatch = float(np.max(np.abs(solved.speed_residual(it))) / v2)
                steps.append(OuterStep(report.iterations, False, 0, euler.converged, mismatch, 0.0, newton_tolerance))
                break
            ue_c, dstar = it.ue / v2, it.mass / it.ue
            flux = face_mass_flux(sampler.places, layout, contour, sampler.euler_mass(ue_c, dstar))
            euler = solve_passage(mesh, flow, warm, initial=state_from_result(euler),
                                  boundary_conditions={"blade": TranspirationWall(flux)}, passage=passage,
                                  tolerance_orders=min(warm_orders(steps, settings.tolerance), warm.tolerance_orders))
            # the next step's interaction law about these layers; its speed residual at them is the
            # interface residual (ue_E(m) + D_w m_w - ue, the first stations by Hiemenz's ue ~ xi)
            sigma, speeds = panel_sources(layout, contour, it.mass), (sampler.gamma(euler),
                                                                      sampler.wake(euler))
            law.record(sigma, *speeds)
            panels = sampler.panels(law.base(), *speeds, sigma)
            coupling = Coupling(panels, contour, build_layout(panels, contour, layout.s0), gas, n_crit, te_gap,
                                identity_edge, v2)
            coupling.xi(it)
            mismatch = float(np.max(np.abs(coupling.speed_residual(it))) / v2)
            steps.append(OuterStep(report.iterations, report.converged, euler.iterations, euler.converged,
                                   mismatch, float(flux @ sampler.places.length), newton_tolerance))
            if _converged(steps[-1], settings):
                for _ in range(POLISH_ROUNDS):     # polished in rounds of POLISH_ORDERS to POLISH_BALANCE
                    if abs(mass_balance(euler, steps[-1].injected)[0]) < POLISH_BALANCE:
                        break
                    euler = solve_passage(mesh, flow, warm, initial=state_from_result(euler),
                                          boundary_conditions={"blade": TranspirationWall(flux)}, passage=passage,
                                          tolerance_orders=min(POLISH_ORDERS, warm.tolerance_orders))
                    polish += euler.iterations
                break
        coupled = collect(solved, it, xi, report, conditions, solved.panels, time.perf_counter() - start)
    return _finish(coupled, euler, inviscid, steps, sampler, base, layout, contour, settings, conditions,
                   time.perf_counter() - start, polish)


def _warm_passage(passage: Passage | None, mesh, flow: EulerFlowConditions, warm: EulerSettings) -> Passage:
    """The warm solves' face mesh, discretisation and LU factors: ``passage`` (the inviscid solve's)
    taking the warm settings, or new ones (ValueError for a passage of another mesh or flow)."""
    if passage is None:
        return Passage(mesh, flow, warm)
    if passage.mesh is not mesh or passage.conditions != flow:
        raise ValueError("solve_euler_coupled: the passage given was built for another mesh or flow than this one's")
    passage.adopt(warm)
    return passage


def warm_orders(steps: list[OuterStep], tolerance: float) -> float:
    """The residual drop [orders] of the next warm Euler solve: WARM_ORDERS, or after an interface
    residual r below 10 x the tolerance log10(10 r / tolerance), at least MIN_WARM_ORDERS, unless
    the next step is predicted to be the last (_predicted_last: WARM_ORDERS). The
    Euler error left, 10^-orders of the step's change of the Euler speed (about r), is then a tenth
    of the tolerance, as an inexact Newton method's forcing term: 2 orders below a small change
    only spent iterations on the slow end of the defect correction (A2 medium at exit Mach 0.8:
    the 5th step's solve took 12 iterations for 2 orders, 6 for 1.34, the interface residual
    4.3e-4 instead of 1.9e-4 V2, Y 0.030785 against 0.030784; measured)."""
    if not steps or _predicted_last(steps, tolerance):
        return WARM_ORDERS
    return float(np.clip(np.log10(10.0 * steps[-1].interface_residual / tolerance), MIN_WARM_ORDERS, WARM_ORDERS))


def _predicted_last(steps: list[OuterStep], tolerance: float) -> bool:
    """Whether the next step is predicted to end the coupling: its interface residual, extrapolated
    from the last two at their rate (r_k^2 / r_k-1), below the tolerance. Its warm solve then goes
    WARM_ORDERS, so that its flow needs no polish (POLISH_BALANCE): the fewer orders of warm_orders
    left A2 medium at exit Mach 0.8 (local law) at a mass balance of 1.2e-7 and a polish of 8
    iterations after 12; with this 15 and none; A2 coarse at 0.8 14 and none, with this 15 + 3
    (measured: the Y of both the same to 7 digits)."""
    if len(steps) < 2:
        return False
    return steps[-1].interface_residual ** 2 / steps[-2].interface_residual < tolerance


def _converged(step: OuterStep, settings: EulerCouplingSettings) -> bool:
    """The test of the module docstring on the outer step just taken."""
    return (step.interface_residual < settings.tolerance and step.newton_converged and step.euler_converged
            and step.newton_tolerance <= settings.interaction.tolerance)


def _finish(coupled, euler, inviscid, steps, sampler, base, layout, contour, settings, conditions, wall_s, polish):
    """The result: the layers' inviscid speed is the inviscid Euler one; the flags and message of the whole coupling."""
    inviscid_panels = sampler.panels(base, sampler.gamma(inviscid), sampler.wake(inviscid),
                                     np.zeros(contour.nodes.size - 1))
    ue_inv = build_layout(inviscid_panels, contour, layout.s0).ue_inviscid / sampler.v2
    layers = coupled.boundary_layers
    sides = {}
    for name, b in (("suction", UPPER), ("pressure", LOWER)):
        sides[name] = dataclasses.replace(getattr(layers, name), ue_inviscid_over_u2=ue_inv[layout.branch == b])
    wake = dataclasses.replace(coupled.wake, ue_inviscid_over_u2=ue_inv[layout.branch == WAKE_BRANCH])
    last = steps[-1]
    converged = _converged(last, settings)
    if converged:
        message = (f"coupled with the Euler solver in {len(steps)} outer steps (interface residual "
                   f"{last.interface_residual:.1e} V2)")
    else:
        why = [f"interface residual {last.interface_residual:.1e} V2 (tolerance {settings.tolerance:g})"]
        if not last.newton_converged:
            why.append(f"the layers' last Newton solution: {coupled.message}")
        if not last.euler_converged:
            why.append(f"the last Euler solve: {euler.reason}")
        if last.newton_tolerance > settings.interaction.tolerance:
            why.append(f"the layers' last Newton solution was an early step's (to {last.newton_tolerance:g})")
        message = f"not converged in {len(steps)} outer steps: " + "; ".join(why)
    methods = {**layers.methods, "interaction": "euler, transpiration, quasi-simultaneous (Veldman)"}
    layers = dataclasses.replace(layers, suction=sides["suction"], pressure=sides["pressure"], methods=methods)
    coupled = dataclasses.replace(coupled, boundary_layers=layers, wake=wake, converged=converged,
                                  iterations=len(steps), residual=last.interface_residual, message=message,
                                  wall_s=wall_s)
    fed = next((step for step in reversed(steps) if step.euler_iterations), None)   # the step of the last Euler solve
    balance, injected = mass_balance(euler, fed.injected if fed else 0.0)
    return EulerCoupledSolution(coupled, euler, inviscid, tuple(steps), balance, injected, wall_s, polish)


def mass_balance(euler: EulerResult, injected: float) -> tuple[float, float]:
    """((outflow - inflow - injected) / inflow, injected / inflow) of an Euler solution whose blade
    injects ``injected`` (non-dimensional, OuterStep.injected)."""
    c = euler.conditions
    rho01 = c.p01 / (c.gas_constant * c.T01)
    fed = injected * rho01 * math.sqrt(c.gas_constant * c.T01)
    inflow = euler.mass_flow_in
    return float((euler.mass_flow_out - inflow - fed) / inflow), float(fed / inflow)
