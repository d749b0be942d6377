"""The stations of the coupled solution: both sides of the blade from the stagnation point, then
the wake, and the linear maps from the station mass defects m to the sources and the edge speed.

Stations are the panel nodes: the lower branch (contour nodes k0, k0-1, ..., its trailing edge),
the upper branch (k0+1, ..., its trailing edge) and the wake nodes 0..K; the stagnation point lies
on the panel k0 -> k0+1, where the vortex density gamma changes sign, at the linear interpolation of gamma (XFOIL's STFIND), or at its node when it is within AT_NODE of it. xi is the arc length from it
(the wake continues the upper branch's xi). The closure panels of a blunt trailing edge carry no
stations and no sources (the closure is the base region), nor do the dead-air wedge panels of a
closed trailing edge, beyond the sides' last nodes (solver.interaction.panelling.blade_contour):
its trailing-edge stations are the separation points, whose speeds are the panel method's own.

Sources (solver.interaction.influence): on a blade panel between two stations of one branch
sigma = (m_far - m_near)/L, on the stagnation panel (m_k0 + m_k0+1)/L (m = 0 at the stagnation
point), at the wake nodes dm/dxi of the piecewise-linear m (one-sided at the ends, the mean of
the two sides' slopes between). Edge speed: ue = -gamma on the upper branch, +gamma on the lower (gamma, counter-clockwise
positive, is minus the speed along the contour's direction);
at a point trailing edge, whose node value is an outlier of the panel method with sources
(solver.panel.solve), XFOIL's sharp trailing-edge condition, the same speed on both sides (the
Kutta condition: one speed leaves the trailing edge; solver.interaction.influence.
trailing_edge_speed; the Euler coupling's panels carry the Euler flow's own speed there with the
condition's source influence): it keeps the deceleration over the last panel that the linear
extrapolation from upstream (sharp_trailing_edge, the treatment before, now a diagnostic) leaves
out; at wake node 0 (the trailing edge) the mean of the two trailing-edge stations'; at the other
wake nodes the speed there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.panel.geometry import Contour

from .influence import SourcePanels

LOWER, UPPER, WAKE = 0, 1, 2
AT_NODE = 0.25
"""A stagnation point within this fraction of its panel from a node is taken at the node, which
then carries no station (its speed is nearly 0)."""


@dataclass(frozen=True, eq=False)
class Layout:
    """Station order: lower branch, upper branch, wake. All arrays (N,)."""

    branch: np.ndarray
    node: np.ndarray
    """Contour node of a blade station, -1 in the wake."""
    previous: np.ndarray
    """The station upstream along the same branch, -1 at a branch's first station (and at wake 0,
    which joins both trailing edges)."""
    xi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    ue_inviscid: np.ndarray
    """Inviscid edge speed over V1."""
    influence: np.ndarray
    """(N, N) D: d ue / d m, speeds over V1."""
    stagnation: complex
    k0: int
    trailing_edges: tuple[int, int]
    """Station indices of the lower and upper trailing edges."""
    place: tuple[int, float]
    """(k0, w) of placement()."""
    s0: float
    """Arc length of the stagnation point along the contour."""

    @property
    def first(self) -> np.ndarray:
        """The first station of each blade branch (the similarity stations)."""
        return np.flatnonzero((self.previous < 0) & (self.branch != WAKE))

    @property
    def wake_start(self) -> int:
        return int(np.flatnonzero(self.branch == WAKE)[0])


def inviscid_stagnation(gamma: np.ndarray, contour: Contour) -> float:
    """Arc length along the contour (from node 0) of the inviscid stagnation point: where gamma
    changes sign from + to - on a panel (linear interpolation, XFOIL's STFIND), the crossing
    nearest the geometric leading edge."""
    lo, hi = int(contour.pressure[-1]), int(contour.suction[-1])
    k = np.arange(lo, hi)
    crossing = k[(gamma[k] >= 0.0) & (gamma[k + 1] < 0.0)]
    if crossing.size == 0:
        raise ValueError("the panel solution has no stagnation point on the blade")
    le = int(contour.suction[0])
    k0 = int(crossing[np.argmin(np.abs(crossing - le))])
    g0, g1 = gamma[k0], gamma[k0 + 1]
    w = -g0 / (g1 - g0)
    arc = contour_arc(contour.nodes)
    return float(arc[k0] + w * (arc[k0 + 1] - arc[k0]))


def contour_arc(nodes: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.abs(np.diff(nodes)))])


def placement(nodes: np.ndarray, s0: float) -> tuple[int, float]:
    """(k0, w) of the stagnation point at arc length s0: on panel k0 at fraction w, w = 0 or 1
    when it is within AT_NODE of a node (that node then carries no station)."""
    arc = contour_arc(nodes)
    k0 = int(np.clip(np.searchsorted(arc, s0) - 1, 0, nodes.size - 2))
    w = (s0 - arc[k0]) / (arc[k0 + 1] - arc[k0])
    if w < AT_NODE:
        return k0, 0.0
    if w > 1.0 - AT_NODE:
        return k0, 1.0
    return k0, float(w)


def sharp_trailing_edge(values: np.ndarray, te: tuple[int, int]) -> None:
    """In place: the rows ``te`` (station indices of the lower and upper trailing edges) of a point
    trailing edge extrapolated linearly from the two stations upstream on each side, then both set
    to the mean of the two (the Kutta condition: one speed leaves a point trailing edge; XFOIL's TE
    nodes carry equal and opposite gamma). Two independent extrapolations let an antisymmetric mode
    (one TE layer thicker, the other thinner, the circulation and the stagnation point with them)
    cycle in Newton (NACA 4412, 2 deg). The extrapolation leaves out the deceleration over the last
    panel that XFOIL's trailing-edge node keeps (validation/transition_xfoil.py: with XFOIL's own
    edge speed so extrapolated, 0.866 instead of 0.848 on NACA 4412 at Re 1e6 and 0 deg, the upper
    side's trailing-edge delta* is 17 % thinner, 24 % at Re 3e6 and 2 deg): the treatment before
    XFOIL's condition (build_layout), kept as a diagnostic."""
    for t in te:
        values[t] = 2.0 * values[t - 1] - values[t - 2]
    values[list(te)] = values[list(te)].mean(axis=0)


TRAILING_EDGES = ("condition", "extrapolated", "node")
"""A point trailing edge's speed: XFOIL's condition (panels.trailing_edge; the extrapolation where
the panels have none), the linear extrapolation from upstream, or the panel method's node values
(the last two are diagnostics: validation/transition_xfoil.py)."""


def build_layout(panels: SourcePanels, contour: Contour, s0: float, trailing_edge: str = "condition") -> Layout:
    """Stations, xi and D with the stagnation point at arc length s0 along the contour; trailing_edge
    one of TRAILING_EDGES."""
    nodes = panels.nodes
    p_end, s_end = int(contour.pressure[-1]), int(contour.suction[-1])
    k0, w = placement(nodes, s0)
    lower = np.arange(k0, p_end - 1, -1)
    upper = np.arange(k0 + 1, s_end + 1)
    if w == 0.0:                  # the stagnation point is node k0: it carries no station
        lower = lower[1:]
    elif w == 1.0:
        upper = upper[1:]
    arc = contour_arc(nodes)
    stagnation = nodes[k0] + w * (nodes[k0 + 1] - nodes[k0])
    s0 = arc[k0] + w * (arc[k0 + 1] - arc[k0])
    n_l, n_u, n_w = lower.size, upper.size, panels.wake.size
    count = n_l + n_u + n_w
    branch = np.concatenate([np.full(n_l, LOWER), np.full(n_u, UPPER), np.full(n_w, WAKE)])
    node = np.concatenate([lower, upper, np.full(n_w, -1)])
    wake_distance = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(panels.wake)))])
    xi_upper = arc[upper] - s0
    xi = np.concatenate([s0 - arc[lower], xi_upper, xi_upper[-1] + wake_distance])
    z = np.concatenate([nodes[lower], nodes[upper], panels.wake])
    previous = np.arange(count) - 1
    previous[[0, n_l, n_l + n_u]] = -1
    te = (n_l - 1, n_l + n_u - 1)

    # sigma = G m over P = n blade panels + wake nodes
    n_panels = nodes.size - 1
    g = np.zeros((n_panels + n_w, count))
    length = np.abs(np.diff(nodes))
    station_of = {int(k): i for i, k in enumerate(node[: n_l + n_u])}
    for j in range(p_end, s_end):
        a, b = station_of.get(j), station_of.get(j + 1)
        if a is None or b is None:   # next to a stagnation node (m = 0 there)
            g[j, a if b is None else b] = 1.0 / length[j]
        elif branch[a] != branch[b]:
            g[j, [a, b]] = 1.0 / length[j]
        elif branch[a] == LOWER:     # xi grows towards node j
            g[j, a], g[j, b] = 1.0 / length[j], -1.0 / length[j]
        else:
            g[j, b], g[j, a] = 1.0 / length[j], -1.0 / length[j]
    wake_ids = np.arange(n_l + n_u, count)
    spacing = np.diff(wake_distance)
    slope = np.zeros((n_w - 1, count))
    slope[np.arange(n_w - 1), wake_ids[1:]] = 1.0 / spacing
    slope[np.arange(n_w - 1), wake_ids[:-1]] = -1.0 / spacing
    g[n_panels] = slope[0]
    g[n_panels + n_w - 1] = slope[-1]
    g[n_panels + 1:n_panels + n_w - 1] = 0.5 * (slope[:-1] + slope[1:])

    sign = np.where(branch[: n_l + n_u] == UPPER, -1.0, 1.0)
    blade_nodes = node[: n_l + n_u]
    dgamma = panels.gamma_sigma @ g
    influence = np.zeros((count, count))
    influence[: n_l + n_u] = sign[:, None] * dgamma[blade_nodes]
    ue = np.zeros(count)
    ue[: n_l + n_u] = sign * panels.gamma[blade_nodes]
    sharp = contour.suction[-1] == nodes.size - 1 and contour.pressure[-1] == 0
    if trailing_edge not in TRAILING_EDGES:
        raise ValueError(f"trailing_edge={trailing_edge!r}: must be one of {TRAILING_EDGES}")
    if sharp and trailing_edge == "condition" and panels.trailing_edge is not None:
        ue[list(te)] = panels.trailing_edge.speed
        influence[list(te)] = panels.trailing_edge.speed_sigma @ g
    elif sharp and trailing_edge != "node":   # the node value is an outlier: extrapolate from upstream
        sharp_trailing_edge(ue, te)
        sharp_trailing_edge(influence, te)
    speed = np.abs(panels.wake_velocity)
    dwake = panels.wake_sigma @ g
    influence[wake_ids[1:]] = (np.conj(panels.wake_velocity)[:, None] * dwake).real / speed[:, None]
    ue[wake_ids[1:]] = speed
    influence[wake_ids[0]] = 0.5 * (influence[te[0]] + influence[te[1]])
    ue[wake_ids[0]] = 0.5 * (ue[te[0]] + ue[te[1]])
    return Layout(branch, node, previous, xi, z.real, z.imag, ue, influence, complex(stagnation), k0, te,
                  (k0, w), float(s0))
