"""The point trailing edge's stations (solver.interaction.layout): extrapolated from upstream (the
coupled solution's, sharp_trailing_edge), or the panel method's own node values ("node", the diagnostic of validation/transition_xfoil.py), checked against the panel solution they
come from, exactly (to rounding)."""

from __future__ import annotations

import numpy as np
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
