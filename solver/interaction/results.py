"""Typed results of the coupled solution, and their form as the one-way march's results
(solver.boundary_layer.results), so that everything that reads a boundary layer reads this one.

Transition is where N reaches N_crit in the transition interval; a layer still laminar at the
trailing edge is made turbulent there (kind 'trailing-edge', x the trailing edge). A laminar
separation bubble on a side runs from the first laminar station with Cf < 0 (linear
interpolation of Cf) to where Cf is positive again (reattachment, laminar or turbulent, linear
interpolation of Cf: the definition of validation/xfoil/bubbles.csv); a turbulent separation is
the first turbulent station with Cf < 0 after attached turbulent flow, reported with its extent
to the trailing edge (open separation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.boundary_layer.edge import StagnationPoint
from solver.boundary_layer.inputs import ViscousConditions
from solver.boundary_layer.loss import profile_loss
from solver.boundary_layer.results import BoundaryLayerSolution, SurfaceBoundaryLayer

from .equations import W_MAX, transition_start
from .layout import LOWER, UPPER
from .layout import WAKE as WAKE_BRANCH
from .newton import Coupling, Iterate, NewtonReport
from .stations import LAMINAR, evaluate

WIDE_PITCH = 5.0
"""Pitch [b] from which a cascade is an isolated airfoil for its drag coefficient: at 20 chords
the cascade is within 0.6 % of the isolated airfoil (issue 21)."""


@dataclass(frozen=True, eq=False)
class WakeLayer:
    """The wake from the trailing edge: xi [b] from the stagnation point (continuing the upper
    side), x, y, edge velocities over V2, theta, delta*, H."""

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    ue_over_u2: np.ndarray
    ue_inviscid_over_u2: np.ndarray
    theta: np.ndarray
    delta_star: np.ndarray
    H: np.ndarray
    re_theta: np.ndarray


@dataclass(frozen=True, eq=False)
class CoupledSolution:
    """The boundary layers (suction = the upper branch, pressure = the lower), the wake, the drag
    and how the coupling went."""

    boundary_layers: BoundaryLayerSolution
    wake: WakeLayer
    drag_coefficient: float | None
    """Squire-Young at the end of the wake, on V1 and the axial chord b; None for a cascade of pitch
    below WIDE_PITCH, where it does not describe the loss (the profile loss does)."""
    bubbles: dict
    """{side: (start x, end x) or None}: laminar separation and reattachment."""
    converged: bool
    iterations: int
    change: float
    residual: float
    message: str
    wall_s: float
    exit_flow_angle_deg: float
    """Inviscid exit flow angle of the panel solution."""

    def to_json(self) -> dict:
        return {"converged": self.converged, "iterations": self.iterations, "last_change": self.change,
                "residual": self.residual, "message": self.message, "wall_s": self.wall_s,
                "drag_coefficient": self.drag_coefficient,
                "bubbles": {k: None if v is None else {"start_x": v[0], "end_x": v[1]} for k, v in self.bubbles.items()}}


def _state(kind, cf) -> tuple[str, ...]:
    return tuple("separated" if c < 0.0 else ("laminar" if k == LAMINAR else "turbulent") for k, c in zip(kind, cf))


def _side(name, ids, st, kind, x, y, xi, ue_c, ue_inv_c, converged, message, c3, n_crit, gas):
    cf = np.asarray(st.cf.real if np.iscomplexobj(st.cf) else st.cf)[ids]
    k = kind[ids]
    xs = x[ids]
    laminar = np.flatnonzero(k == LAMINAR)
    itr = laminar[-1] + 1 if laminar.size and laminar[-1] + 1 < ids.size else None
    w_tr = 1.0
    if itr is not None:
        a, b = ids[itr - 1], ids[itr]
        w_tr, _, _ = transition_start(st.take(np.array([a])), st.take(np.array([b])), c3[[a]], n_crit, gas,
                                      np.array([itr == ids.size - 1]))
        w_tr = float(np.real(w_tr[0]))
    transition_x = None if itr is None else float(xs[itr - 1] + w_tr * (xs[itr] - xs[itr - 1]))
    transition_s = None if itr is None else float(xi[ids][itr - 1] + w_tr * (xi[ids][itr] - xi[ids][itr - 1]))
    sep = next((j for j in laminar if cf[j] < 0.0), None)
    lam_sep = None if sep is None else float(xs[sep - 1] + cf[sep - 1] / (cf[sep - 1] - cf[sep]) * (xs[sep] - xs[sep - 1])) \
        if sep > 0 else (None if sep is None else float(xs[sep]))
    reattach = None
    if sep is not None:
        reattach = next((j for j in range(sep, ids.size) if cf[j] > 0.0), None)
    reattach_x = None
    if reattach is not None:
        j = reattach
        reattach_x = float(xs[j - 1] + cf[j - 1] / (cf[j - 1] - cf[j]) * (xs[j] - xs[j - 1])) if cf[j - 1] < 0.0 \
            else float(xs[j])
    turb_sep = None
    attached = False
    start = reattach if reattach is not None else (itr if itr is not None else ids.size)
    for j in range(start, ids.size):
        if cf[j] < 0.0 and attached:
            turb_sep = j
            break
        attached = attached or cf[j] > 0.0
    turbulent_x = None if turb_sep is None else float(xs[turb_sep])
    separations = [v for v in (lam_sep, turbulent_x) if v is not None]
    theta = st.theta[ids]
    dstar = st.delta_star[ids]
    return SurfaceBoundaryLayer(
        surface=name, s=xi[ids], x=xs, y=y[ids], ue_over_u2=ue_c[ids], ue_inviscid_over_u2=ue_inv_c[ids],
        theta=theta, delta_star=dstar, H=dstar / theta, Hk=st.hk[ids], cf=cf, re_theta=st.rt[ids],
        state=_state(k, cf), transition_x=transition_x, transition_s=transition_s,
        transition_kind=None if itr is None else (
            "trailing-edge" if itr == ids.size - 1 and w_tr >= W_MAX else
            "separation-induced" if sep is not None and sep <= itr else "natural"),
        transition_criterion=None if itr is None else "en",
        laminar_separation_x=lam_sep, reattachment_x=reattach_x,
        turbulent_separation_x=turbulent_x, separation_x=separations[0] if separations else None,
        theta_te=float(theta[-1]), delta_star_te=float(dstar[-1]), converged=converged, message=message)


def collect(coupling: Coupling, it: Iterate, xi, report: NewtonReport, conditions: ViscousConditions, panels,
            wall_s: float) -> CoupledSolution:
    lay = coupling.layout
    ue, ue_c, _, dstar = coupling.state(it)
    ue_inv_c, _ = coupling.edge_speed(lay.ue_inviscid / coupling.v2)
    st = evaluate(xi, it.theta, dstar, ue_c, it.c3, it.kind, coupling.gas)
    sides = {}
    for name, b in (("suction", UPPER), ("pressure", LOWER)):
        ids = np.flatnonzero(lay.branch == b)
        sides[name] = _side(name, ids, st, it.kind, lay.x, lay.y, xi, ue_c, ue_inv_c, report.converged,
                            report.message, it.c3, coupling.n_crit, coupling.gas)
    w = np.flatnonzero(lay.branch == WAKE_BRANCH)
    wake = WakeLayer(s=xi[w], x=lay.x[w], y=lay.y[w], ue_over_u2=ue_c[w], ue_inviscid_over_u2=ue_inv_c[w],
                     theta=it.theta[w], delta_star=dstar[w], H=dstar[w] / it.theta[w], re_theta=st.rt[w])
    end = w[-1]
    h_end = dstar[end] / it.theta[end]
    wide = conditions.pitch >= WIDE_PITCH
    cd = float(2.0 * it.theta[end] * ue[end] ** (0.5 * (h_end + 5.0))) if wide else None
    stag = lay.stagnation
    stagnation = StagnationPoint("suction", 0.0, float(stag.real), float(stag.imag))
    methods = {"interaction": "panel, simultaneous (Newton)", "laminar": "two_equation", "transition": "en",
               "n_crit": coupling.n_crit, "turbulent": "lag_entrainment"}
    solution = BoundaryLayerSolution(sides["suction"], sides["pressure"],
                                     profile_loss(sides["suction"], sides["pressure"], conditions), stagnation, methods)
    bubbles = {name: None if s.laminar_separation_x is None else (s.laminar_separation_x, s.reattachment_x)
               for name, s in sides.items()}
    return CoupledSolution(solution, wake, cd, bubbles, report.converged, report.iterations, report.change,
                           report.residual, report.message, wall_s, panels.exit_angle_deg)
