"""The point trailing edge's stations (solver.interaction.layout): XFOIL's sharp trailing-edge
condition (the coupled solution's), extrapolated from upstream (sharp_trailing_edge, the Euler
coupling's), or the panel method's own node values ("node", the diagnostic of
validation/transition_xfoil.py), checked against the panel solution they come from, exactly (to
rounding)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers.naca import naca

from solver.interaction.influence import source_panels
from solver.interaction.layout import build_layout, inviscid_stagnation
from solver.interaction.panelling import repanel
from solver.panel.geometry import build_contour


def layouts():
    upper, lower = naca("4412", 81)
    contour = build_contour(*repanel(upper, lower, 41))
    panels = source_panels(contour, 2.0, 20.0, 12)
    s0 = inviscid_stagnation(panels.gamma, contour)
    return panels, build_layout(panels, contour, s0, "extrapolated"), build_layout(panels, contour, s0, "node")


def test_node_values_are_the_panel_solutions_and_the_extrapolation_is_linear_then_the_kutta_mean():
    panels, extrapolated, node = layouts()
    lo, up = node.trailing_edges
    # node values: the vortex density at the trailing-edge node, both sides (Kutta: gamma_0 = -gamma_n)
    assert node.ue_inviscid[up] == abs(panels.gamma[-1]) == node.ue_inviscid[lo]
    np.testing.assert_allclose(node.influence[up], node.influence[lo], rtol=0, atol=1e-12 * np.abs(node.influence).max())
    # extrapolated: each side linear from its two upstream stations, then both the mean of the two
    expected = 0.5 * sum(2.0 * node.ue_inviscid[t - 1] - node.ue_inviscid[t - 2] for t in (lo, up))
    assert extrapolated.ue_inviscid[lo] == extrapolated.ue_inviscid[up]
    np.testing.assert_allclose(extrapolated.ue_inviscid[up], expected, rtol=1e-14)
    rows = 0.5 * sum(2.0 * node.influence[t - 1] - node.influence[t - 2] for t in (lo, up))
    np.testing.assert_allclose(extrapolated.influence[up], rows, rtol=0, atol=1e-12 * np.abs(rows).max())
    # the wake's first station is the trailing edge's; nothing else differs
    w0 = extrapolated.wake_start
    assert extrapolated.ue_inviscid[w0] == extrapolated.ue_inviscid[up]
    assert node.ue_inviscid[w0] == node.ue_inviscid[up]
    others = np.setdiff1d(np.arange(node.xi.size), [lo, up, w0])
    assert np.array_equal(node.ue_inviscid[others], extrapolated.ue_inviscid[others])
    assert np.array_equal(node.influence[others], extrapolated.influence[others])


def bisector_velocity(panels, contour_nodes, gamma, sigma_blade, inlet_angle, pitch):
    """The velocity along the trailing-edge bisector at XFOIL's interior point, evaluated
    independently: the onset flow, the vortex panels and the blade's source panels (kernel
    sums, the cascade's far-field terms), the wake's sources left out."""
    from solver.interaction.influence import BISECTOR_OFFSET
    from solver.panel.kernel import nodal_from_panels, panel_influence

    nodes = contour_nodes
    out_s, out_p = nodes[-1] - nodes[-2], nodes[0] - nodes[1]
    b = out_s / abs(out_s) + out_p / abs(out_p)
    b /= abs(b)
    point = nodes[-1] - BISECTOR_OFFSET * min(abs(out_s), abs(out_p)) * b
    ca, cb = panel_influence(np.array([point]), nodes[:-1], nodes[1:], pitch)
    length = np.abs(np.diff(nodes))
    circulation = 0.5 * float(np.sum(length * (gamma[:-1] + gamma[1:])))
    q = float(length @ sigma_blade)
    w = (np.exp(-1j * np.radians(inlet_angle)) - 1j * circulation / (2.0 * pitch) + q / (2.0 * pitch)
         + (nodal_from_panels(ca, cb) @ gamma)[0] + (1j * (ca + cb) @ sigma_blade)[0])
    return float((np.conj(w) * np.conj(b)).real)


def test_condition_speed_zeroes_the_interior_velocity_on_the_bisector():
    """XFOIL's sharp trailing-edge condition (solver.interaction.influence.trailing_edge_speed) holds
    exactly (to rounding) for the inviscid solution and for any sources: with the trailing-edge
    pair set to +-ue_te and the other nodes' gamma the panel solution's, the fluid at the interior
    point does not move along the bisector (the wake's sources enter through the other nodes'
    gamma only, as in XFOIL: the random sources include theirs)."""
    panels, _, _ = layouts()
    te = panels.trailing_edge
    n = panels.nodes.size - 1
    rng = np.random.default_rng(7)
    for sigma in (np.zeros(panels.gamma_sigma.shape[1]), rng.normal(0.0, 0.05, panels.gamma_sigma.shape[1])):
        gamma = panels.gamma + panels.gamma_sigma @ sigma
        ue_te = te.speed + te.speed_sigma @ sigma
        gamma[0], gamma[-1] = ue_te, -ue_te
        along = bisector_velocity(panels, panels.nodes, gamma, sigma[:n], 2.0, 20.0)
        assert abs(along) < 1e-12
    # the inviscid value keeps the wedge's deceleration: well below the extrapolation from upstream
    _, extrapolated, _ = layouts()
    assert te.speed < extrapolated.ue_inviscid[extrapolated.trailing_edges[1]] - 0.03


def test_condition_is_the_default_and_the_euler_panels_extrapolate():
    panels, extrapolated, _ = layouts()
    contour = build_contour(*repanel(*naca("4412", 81), 41))
    s0 = inviscid_stagnation(panels.gamma, contour)
    condition = build_layout(panels, contour, s0)
    lo, up = condition.trailing_edges
    assert condition.ue_inviscid[lo] == condition.ue_inviscid[up] == panels.trailing_edge.speed
    np.testing.assert_array_equal(condition.influence[lo], condition.influence[up])
    without = dataclasses.replace(panels, trailing_edge=None)   # as the Euler coupling's panels
    again = build_layout(without, contour, s0)
    np.testing.assert_array_equal(again.ue_inviscid, extrapolated.ue_inviscid)
    with pytest.raises(ValueError, match="trailing_edge='kutta'"):
        build_layout(panels, contour, s0, "kutta")


@pytest.mark.parametrize("alpha", [0.0, 4.0])
def test_condition_gives_the_exact_trailing_edge_speed_of_a_joukowski_airfoil(alpha):
    """Exact answer: a Joukowski airfoil (Karman-Trefftz map with a zero trailing-edge angle,
    solver.panel.exact) has a cusped trailing edge whose exact speed is finite, the limit of
    |dW/dzeta| / |dz/dzeta| at the circle's trailing-edge point (0.92087 V1 at 0 deg, 0.91387 at
    4 deg, isolated). With 81 nodes a side, XFOIL's condition gives it to 0.04 % and 0.17 %
    (41 and 161 nodes: within 0.18 %; bound 0.3 %), the extrapolation from upstream is 3.6 % and
    0.95 % high, the panel method's node value an outlier (+220 % and +67 %; measured)."""
    from solver.panel.exact import KarmanTrefftz

    airfoil = KarmanTrefftz(tau_deg=0.0)
    flow = airfoil.flow(800, alpha)
    te = airfoil.mu + airfoil.radius * np.exp(1j * (np.angle(1.0 - airfoil.mu) + 1e-7))
    exact = abs(airfoil.dw(te, alpha)[0]) / abs(airfoil.dz(te))
    contour = build_contour(*repanel(flow.suction, flow.pressure, 81))
    panels = source_panels(contour, alpha, None, 30)
    assert panels.trailing_edge.speed == pytest.approx(exact, rel=3e-3)
    extrapolated = build_layout(panels, contour, inviscid_stagnation(panels.gamma, contour), "extrapolated")
    assert extrapolated.ue_inviscid[extrapolated.trailing_edges[1]] > exact * 1.005
