"""The panel method with sources: inviscid edge velocity and its source influence, ue = ue_inv + D m.

The displacement of the boundary layers and the wake is modelled by a source sheet of density
sigma = d(ue delta*)/dxi = dm/dxi on the blade (constant on each panel, Delta m / L) and along the
wake (linear between the wake nodes; a sheet, since the wake has no thickness of its own). The
fluid inside the blade is kept at rest (Lighthill 1958, the equivalent-source model of the
displacement effect; XFOIL, Drela 1989): zero normal velocity just inside each panel's midpoint,

    Re[(conj(V_m) + sum K gamma + sum S sigma) n_i] - sigma_i / 2 = 0,

where S is the source kernel, i times the vortex kernel (u - i v = sigma / (2 pi (z - z0)), so
the periodic row kernel coth is the same, solver.panel.kernel), and the principal value on the
panel itself leaves out its own normal jump sigma_i / 2, which is the term above. The outside
normal velocity is then sigma (the transpiration of the displacement), the outside tangential
speed is still the vortex density gamma, and the Kutta condition is unchanged. In a cascade
the sources add a net outflow Q = int sigma ds per blade, so the onset flow gets + Q / (2 S) in
u to keep the inlet velocity V1; far downstream u grows by Q / S (the displacement's blockage).
Everything is linear in sigma, so with sigma = G m (the differences of m along each side and the
wake), gamma = gamma_inv + (d gamma / d m) m.

The wake is a straight line from the trailing-edge point (a closed trailing edge: the closure's
tip) along the mean of the trailing-edge bisector and the inviscid exit-flow direction, one axial
chord long (WAKE_LENGTH), its nodes spaced geometrically from the trailing-edge panel length: a
stated simplification of XFOIL's wake, which follows the inviscid streamline. Its edge speed is
the magnitude of the velocity at the wake nodes, linearised as Re[conj(W) dW]/|W| (W = u - i v).
The wake nodes are evaluated a distance 1e-9 of the local spacing off the line, where the log
singularities of the adjacent linear source panels cancel (the line is straight) and the normal
jump does not enter the speed along it.

A point trailing edge's speed (trailing_edge_speed): the node value of gamma there is poorly
determined by the midpoint conditions, worst with sources (NACA 4412, XFOIL's own mass defect: 0.99
V_m on 81 nodes a side, 1.04 on 241, growing with the node count, where XFOIL's is 0.848). As
XFOIL's sharp trailing edge (GGCALC: the fluid inside at rest along the bisector at a point
BISECTOR_OFFSET of the shorter trailing-edge panel inside the edge, the wake's sources left out of
that condition, QDCALC), the trailing-edge pair gamma_0 = -gamma_n = ue_te is the value that makes
the velocity along the bisector vanish there, the other nodes' gamma the panel solution's:
    Re[b W(P)] = 0,  W(P) = e^(-i a1) + sum_k K_k(P) gamma_k + sum_blade S_j(P) sigma_j,
linear in gamma_inv and sigma, so ue_te = speed + speed_sigma @ sigma. On XFOIL's mass defect it
gives 0.840 (81 nodes a side) and 0.843 (161) for XFOIL's 0.848, with the panel method's
inviscid 0.769 and 0.744 (XFOIL's inviscid node 0.741 on its 240 nodes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from solver.panel.geometry import Contour
from solver.panel.kernel import nodal_from_panels, nodal_influence, panel_influence
from solver.panel.solve import vorticity_system

WAKE_LENGTH = 1.0
"""Length of the wake [b] (XFOIL: one chord)."""
WAKE_OFFSET = 1e-9
BISECTOR_OFFSET = 0.1
"""XFOIL's BWT: the interior point of the point trailing edge's condition lies this fraction of
the shorter trailing-edge panel inside the edge, on its bisector (module docstring)."""


@dataclass(frozen=True, eq=False)
class TrailingEdgeSpeed:
    """A point trailing edge's speed over V1 (module docstring): ue_te = speed + speed_sigma @ sigma,
    speed_sigma (P,) per unit source (the wake's through the other nodes' gamma only)."""

    speed: float
    speed_sigma: np.ndarray


@dataclass(frozen=True, eq=False)
class SourcePanels:
    """The inviscid solution and the linear influence of the sources on it.

    gamma: (n+1,) nodal vortex densities of the inviscid flow (V1 = 1); gamma_sigma: (n+1, P)
    their change per unit source, P = n blade panels + K+1 wake nodes; wake: (K+1,) complex
    wake nodes from the trailing-edge point; wake_velocity: (K,) complex u - i v of the inviscid
    flow at wake nodes 1..K; wake_sigma: (K, P) its change per unit source; exit_angle_deg:
    the inviscid exit flow angle; trailing_edge: below.
    """

    nodes: np.ndarray
    gamma: np.ndarray
    gamma_sigma: np.ndarray
    wake: np.ndarray
    wake_velocity: np.ndarray
    wake_sigma: np.ndarray
    exit_angle_deg: float
    trailing_edge: TrailingEdgeSpeed | None = None
    """A point trailing edge's speed (module docstring); None for a blunt or closed edge. The Euler
    coupling's panels carry the Euler flow's own speed there (EulerSampler.panels)."""


def wake_nodes(contour: Contour, direction: complex, count: int) -> np.ndarray:
    """K+1 = count points from the TE point along ``direction``, WAKE_LENGTH long, the first
    spacing the mean TE panel length, growing geometrically."""
    nodes = contour.nodes
    first = 0.5 * (abs(nodes[1] - nodes[0]) + abs(nodes[-1] - nodes[-2]))
    k = count - 1
    if first * k >= WAKE_LENGTH:
        ratio = 1.0
    else:  # first (r^k - 1)/(r - 1) = WAKE_LENGTH, by bisection on r in (1, 2)
        lo, hi = 1.0 + 1e-12, 2.0
        for _ in range(80):
            r = 0.5 * (lo + hi)
            lo, hi = (r, hi) if first * (r**k - 1.0) / (r - 1.0) < WAKE_LENGTH else (lo, r)
        ratio = 0.5 * (lo + hi)
    steps = first * ratio ** np.arange(k)
    distance = np.concatenate([[0.0], np.cumsum(steps)])
    return nodes[0] + direction * distance


def wake_direction(contour: Contour, exit_angle_deg: float) -> complex:
    """Unit direction: the mean of the TE bisector and the exit-flow direction."""
    nodes = contour.nodes
    out_s = nodes[-1] - nodes[-2]
    out_p = nodes[0] - nodes[1]
    bisector = out_s / abs(out_s) + out_p / abs(out_p)
    bisector /= abs(bisector)
    flow = np.exp(1j * np.radians(exit_angle_deg))
    mean = bisector + flow
    return mean / abs(mean)


def trailing_edge_speed(nodes: np.ndarray, inlet_angle_deg: float, pitch: float | None, gamma: np.ndarray,
                        gamma_sigma: np.ndarray, wake_count: int) -> TrailingEdgeSpeed:
    """The point trailing edge's speed (module docstring) for the solution gamma (n+1,) and its
    change per unit source gamma_sigma (n+1, P), P = n blade panels + wake_count wake nodes."""
    out_s, out_p = nodes[-1] - nodes[-2], nodes[0] - nodes[1]
    bisector = out_s / abs(out_s) + out_p / abs(out_p)
    bisector /= abs(bisector)
    point = np.array([nodes[-1] - BISECTOR_OFFSET * min(abs(out_s), abs(out_p)) * bisector])
    length = np.abs(np.diff(nodes))
    ca, cb = panel_influence(point, nodes[:-1], nodes[1:], pitch)
    vortex = nodal_from_panels(ca, cb)[0]
    source = np.concatenate([1j * (ca + cb)[0], np.zeros(wake_count)])   # the wake's left out
    if pitch is not None:   # the circulation's and the blade sources' far-field terms
        weights = np.zeros(nodes.size)
        weights[:-1] += 0.5 * length
        weights[1:] += 0.5 * length
        vortex = vortex - 1j * weights / (2.0 * pitch)
        source[:length.size] += length / (2.0 * pitch)
    along = (vortex * bisector).real          # Re[b W]: the velocity's component along b
    pair = along[-1] - along[0]               # gamma_n = -ue_te, gamma_0 = ue_te
    along[[0, -1]] = 0.0
    onset = float((np.exp(-1j * np.radians(inlet_angle_deg)) * bisector).real)
    return TrailingEdgeSpeed((onset + along @ gamma) / pair, (along @ gamma_sigma + (source * bisector).real) / pair)


def source_panels(contour: Contour, inlet_angle_deg: float, pitch: float | None, wake_count: int) -> SourcePanels:
    """Solve the inviscid flow and the flow of each unit source (module docstring)."""
    nodes = contour.nodes
    dz = np.diff(nodes)
    length = np.abs(dz)
    normal = -1j * dz / length
    mid = 0.5 * (nodes[:-1] + nodes[1:])
    n = dz.size
    ca, cb = panel_influence(mid, nodes[:-1], nodes[1:], pitch, self_panel=np.arange(n))
    matrix, rhs, weights = vorticity_system(nodes, inlet_angle_deg, pitch, (ca, cb))
    factors = lu_factor(matrix)
    gamma = lu_solve(factors, rhs)
    circulation = float(weights @ gamma)
    a1 = np.radians(inlet_angle_deg)
    if pitch is None:
        exit_angle = float(inlet_angle_deg)
    else:
        exit_angle = float(np.degrees(np.arctan(np.tan(a1) + circulation / (pitch * np.cos(a1)))))
    direction = wake_direction(contour, exit_angle)
    wake = wake_nodes(contour, direction, wake_count)
    spacing = np.abs(np.diff(wake))
    wake_weights = np.zeros(wake.size)
    wake_weights[:-1] += 0.5 * spacing
    wake_weights[1:] += 0.5 * spacing

    # u - i v per unit source: blade panels (constant), wake nodes (linear)
    blade_on_blade = 1j * (ca + cb)
    wake_on_blade = 1j * nodal_influence(mid, wake, pitch)
    normal_sigma = np.hstack([(blade_on_blade * normal[:, None]).real + 0.5 * np.eye(n),
                              (wake_on_blade * normal[:, None]).real])
    strength = np.concatenate([length, wake_weights])       # Q = strength @ sigma
    if pitch is not None:
        normal_sigma += normal.real[:, None] * strength[None, :] / (2.0 * pitch)
    rhs_sigma = np.zeros((n + 1, n + wake.size))
    rhs_sigma[:n] = -normal_sigma
    gamma_sigma = lu_solve(factors, rhs_sigma)

    points = wake[1:] + 1j * direction * WAKE_OFFSET * spacing
    ca, cb = panel_influence(points, nodes[:-1], nodes[1:], pitch)
    vortex = nodal_from_panels(ca, cb)
    onset = np.exp(-1j * a1) + (0.0 if pitch is None else -1j * circulation / (2.0 * pitch))
    wake_velocity = onset + vortex @ gamma
    direct = np.hstack([1j * (ca + cb), 1j * nodal_influence(points, wake, pitch)])
    if pitch is not None:
        direct += strength[None, :] / (2.0 * pitch)
        vortex = vortex - 1j * weights[None, :] / (2.0 * pitch)   # the circulation's far-field term
    wake_sigma = direct + vortex @ gamma_sigma
    sharp = contour.suction[-1] == n and contour.pressure[-1] == 0
    te = trailing_edge_speed(nodes, inlet_angle_deg, pitch, gamma, gamma_sigma, wake.size) if sharp else None
    return SourcePanels(nodes, gamma, gamma_sigma, wake, wake_velocity, wake_sigma, exit_angle, te)
