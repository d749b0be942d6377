"""Public entry: the coupled viscous-inviscid solution of a cascade (or isolated airfoil).

    from solver.interaction import InteractionSettings, solve_coupled
    result = solve_coupled(suction_xy, pressure_xy, inlet_angle, pitch, conditions, settings)

suction, pressure: (N, 2) points LE -> TE with the suction surface on top (the panel method's
convention, solver.panel.geometry); pitch None for an isolated airfoil. conditions: the
boundary layer's ViscousConditions (Re on the exit state, Tu, exit Mach for the Karman-Tsien edge
velocity, the trailing-edge thickness and base pressure for the loss). separation: for a trailing edge
closed by a dead-air wedge (bladegen.closure), the arc lengths [b] from the leading edge along the
suction and the pressure surface of the separation points where the wedge begins, the surfaces
running on to its tip (solver.interaction.panelling.blade_contour): the layers end there, the
wedge is the base region's displacement, the Kutta point its tip, where the wake starts with
theta = theta_s + theta_p and delta* = delta*_s + delta*_p; the loss adds Denton's base terms of
the conditions' trailing_edge_thickness.

Edge velocity: the panel method's incompressible speed r = V/V2 goes through the Karman-Tsien
correction about the exit state to the edge velocity the closures see, in XFOIL's velocity form
(Drela 1989; XFOIL applies it about the free stream):
    ue_c/u2 = r (1 - lam) / (1 - lam r^2),   lam = M2^2 / (1 + sqrt(1 - M2^2))^2,
exactly 1 at r = 1 and linear, ue_c ~ (1 - lam) r, at the stagnation point. It agrees with the
pressure form of solver.panel.compressible (isentropic Mach of the corrected Cp) to 0.1 % for
r >= 0.6 at M2 = 0.3 (0.4 % at r = 2), but not at low speed: there the pressure form puts p above
p0 and its speed is 0 below r_c = 0.0295 and 18 % of the incompressible one at r = 0.03, so the
first stations of A1 and A2_redesigned (r 0.02-0.04 at the start, less as Newton thickened the
layer there) saw an edge nearly or fully at rest, their similarity residual grew to 1e4-1e7 and Newton's steps, scaled down to move no delta* by more than MAX_CHANGE,
stalled (issue 21). The range check stays the panel method's: where surface_mach is undefined the
solution is refused. The mass defect is m = V delta* with the incompressible speed, as in XFOIL.

Start (before Newton): Thwaites' laminar theta (solver.boundary_layer.laminar.thwaites: theta^2 =
0.45/(Re ue^6) int ue^5 dxi, H of lambda), transition where the envelope e^N first reaches N_crit
or at Thwaites' separation, a turbulent power-law growth beyond it (Hk = 1.5, S = 0.07), and a
wake carrying theta_l + theta_u with Hk relaxing from the trailing-edge value to 1.05. These are
kinematic shape factors; delta* takes H = Hk (1 + 0.113 Me^2) + 0.290 Me^2 (Whitfield, the
closures' relation) at the edge Mach number of the start. Why: taken as H, the turbulent 1.5 is
Hk 1.16 at Me 0.9, a step from the floor Hk 1.06 (newton.HK_FLOOR); on the Euler edge of A2 at
exit Mach 0.8 (coarse mesh) the stations behind the suction transition (x 0.26-0.35) then sat on
the floor and Newton's residual grew to 1e7 in 60 steps; with H from Hk it converged in 26
(measured). The coupled panel solutions of A1, A2 and A2_redesigned at exit Mach 0.3 (medium
points, Re 8e5 and 3e6, Tu 1 %) keep their Y to 5 digits and take 10-28 Newton iterations
instead of 11-30 (measured).

Drag (isolated airfoil): Squire & Young (1938) at the end of the wake, where the pressure is
nearly the free stream's: CD = 2 theta_end (ue_end/V_inf)^((H_end + 5)/2) (XFOIL's CD).
"""

from __future__ import annotations

import time

import numpy as np

from solver.boundary_layer.closures.compressible import shape_from_kinematic
from solver.boundary_layer.edge import EdgeGas
from solver.boundary_layer.inputs import ViscousConditions
from solver.boundary_layer.laminar.thwaites import shear_and_shape
from solver.boundary_layer.transition.en import critical_n, envelope_rate
from solver.panel.compressible import corrected_pressure
from solver.panel.geometry import check_flow

from .errors import InteractionError
from .influence import source_panels
from .layout import LOWER, UPPER, build_layout, inviscid_stagnation
from .layout import WAKE as WAKE_BRANCH
from .newton import Coupling, Iterate, iterate_with_retry
from .panelling import blade_contour
from .results import CoupledSolution, collect
from .settings import InteractionSettings
from .stations import LAMINAR, TURBULENT, WAKE


def single_threaded():
    """One BLAS thread for the dense solves (threadpoolctl, a core dependency): on the 2 shared
    cores a 690 x 690 solve took 0.32 s with two OpenBLAS threads and 0.055 s with one (measured
    under load)."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1)


def edge_speed_map(conditions: ViscousConditions):
    """ue_c(r) and d ue_c/dr for the incompressible speed ratio r = V/V2 (module docstring)."""
    m2, g = conditions.exit_mach, conditions.gamma
    lam = m2**2 / (1.0 + np.sqrt(1.0 - m2**2)) ** 2

    def apply(r):
        r = np.asarray(r, dtype=float)
        defined = corrected_pressure(r, m2, g)[1]     # where surface_mach is finite
        if not np.all(defined):
            raise InteractionError(
                f"exit_mach={m2!r}: the Karman-Tsien edge velocity is undefined at {int((~defined).sum())} "
                f"station(s) (speed ratio V/V2 up to {float(np.max(r)):.3f}); lower the exit Mach number")
        denominator = 1.0 - lam * r * r
        return r * (1.0 - lam) / denominator, (1.0 - lam) * (1.0 + lam * r * r) / denominator**2

    return apply


def initial_iterate(coupling: Coupling, xi, reynolds: float) -> Iterate:
    """The start of Newton's iteration (module docstring)."""
    lay = coupling.layout
    ue = np.maximum(lay.ue_inviscid / coupling.v2, 1e-3)
    n = xi.size
    theta = np.zeros(n)
    hk = np.full(n, 1.5)
    c3 = np.zeros(n)
    kind = np.where(lay.branch == WAKE_BRANCH, WAKE, TURBULENT)
    for b in (LOWER, UPPER):
        ids = np.flatnonzero(lay.branch == b)
        x, u = xi[ids], ue[ids]
        u5 = u**5
        integral = np.concatenate([[u5[0] * x[0] / 6.0], 0.5 * (u5[1:] + u5[:-1]) * np.diff(x)]).cumsum()
        th = np.sqrt(0.45 * integral / (reynolds * u**6))
        grad = np.gradient(u, x)
        lam = th * th * reynolds * grad
        shape = np.array([shear_and_shape(v)[1] for v in lam])
        rt = reynolds * u * th
        rate = envelope_rate(shape, th, np.maximum(rt, 1.0))
        n_amp = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(x))])
        ends = np.flatnonzero((n_amp >= coupling.n_crit) | (lam < -0.09))
        itr = int(ends[0]) if ends.size else ids.size - 1
        itr = max(itr, 1)
        theta[ids[:itr]] = th[:itr]
        hk[ids[:itr]] = shape[:itr]
        c3[ids[:itr]] = n_amp[:itr]
        kind[ids[:itr]] = LAMINAR
        t = th[itr - 1]
        for k in range(itr, ids.size):
            dx = x[k] - x[k - 1]
            rt_k = max(reynolds * u[k] * t, 200.0)
            t = max(t + dx * (0.0128 * rt_k ** -0.25 - 3.5 * t * (u[k] - u[k - 1]) / (dx * u[k])), 0.8 * t)
            theta[ids[k]] = t
        c3[ids[itr:]] = 0.07
    lo, up = lay.trailing_edges
    wake = np.flatnonzero(lay.branch == WAKE_BRANCH)
    theta[wake] = theta[lo] + theta[up]
    distance = xi[wake] - xi[wake[0]]
    h_te = (hk[lo] * theta[lo] + hk[up] * theta[up]) / theta[wake[0]] + coupling.te_gap / theta[wake[0]]
    hk[wake] = 1.05 + (h_te - 1.05) * np.exp(-distance / 0.2)
    c3[wake] = 0.05
    ue = np.maximum(lay.ue_inviscid, 1e-3)
    msq = coupling.gas.state(coupling.edge_speed(ue / coupling.v2)[0])[0]
    return Iterate(c3=c3, theta=theta, mass=shape_from_kinematic(hk, msq) * theta * ue, ue=ue, kind=kind)


def solve_coupled(suction, pressure, inlet_angle: float, pitch: float | None, conditions: ViscousConditions,
                  settings: InteractionSettings | None = None,
                  separation: tuple[float, float] | None = None) -> CoupledSolution:
    """The coupled solution (module docstring; ``separation``: a closed trailing edge's separation points).
    Raises InteractionError (a ValueError) for input the method cannot take; a solution that did
    not converge is returned flagged."""
    start = time.perf_counter()
    settings = settings or InteractionSettings()
    check_flow(inlet_angle, pitch, None, conditions.gamma)
    with single_threaded():  # the panel solutions, D and Newton's solves (one scan of the libraries: 3 ms)
        contour, te_gap = blade_contour(suction, pressure, settings.panel_points, separation)
        panels = source_panels(contour, inlet_angle, pitch, settings.wake_points)
        try:
            s0 = inviscid_stagnation(panels.gamma, contour)
        except ValueError as error:
            raise InteractionError(str(error)) from None
        layout = build_layout(panels, contour, s0)
        a1 = np.radians(inlet_angle)
        v2 = 1.0 if pitch is None else float(np.cos(a1) / np.cos(np.radians(panels.exit_angle_deg)))
        gas = EdgeGas(conditions)
        n_crit = settings.n_crit if settings.n_crit is not None else critical_n(conditions.turbulence_intensity)
        coupling = Coupling(panels, contour, layout, gas, n_crit, te_gap, edge_speed_map(conditions), v2)

        def fresh_start(c: Coupling) -> Iterate:
            return initial_iterate(c, c.set_xi(c.layout.xi.copy()), conditions.reynolds)

        # the closures evaluate both sides of each branch (closures/select.py): the unused side may be
        # inf or NaN, harmlessly
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            report, xi, coupling, it = iterate_with_retry(coupling, fresh_start(coupling), fresh_start,
                                                          settings.max_iterations, settings.tolerance)
            return collect(coupling, it, xi, report, conditions, panels, time.perf_counter() - start)
