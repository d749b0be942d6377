"""Transition against XFOIL 6.99 with the inviscid part taken out (validation/transition_xfoil.py),
on the two pressure-side points of issue 21 where the coupled solution's transition is late
(NACA 4412 at Re 1e6, 0 deg and Re 3e6, 2 deg), and the coupled vector-mean angle of the
isolated-airfoil model (solver.interaction.isolated).

- The amplification model is XFOIL's: N integrated with envelope_rate (DAMPL) and interval_rate
  (AXSET) on XFOIL's own dumped states reaches N_crit = 9 where XFOIL says transition is. The
  bound, 0.003 chord, is a quarter of XFOIL's station spacing there (0.011); measured 0.0005 and
  0.0015 (XFOIL places the point inside its interval on interpolated states, TRCHEK2; here N is
  linear between stations).
- The coupled equations (stations, closures, transition inside Newton) on XFOIL's edge speed put
  transition where XFOIL does: within 0.01 chord, a little below bladegen's station spacing there
  (0.012); measured 0.0015 and 0.0027. So the coupled solution's 0.026-0.031 chord before XFOIL's
  trailing-edge condition was the edge speed's (its lift was 4.8-5.7 % above XFOIL's), not the
  transition model's; with the condition it is 0.001 and 0.002 chord (lift within 0.1-0.4 %).
- The upper side's trailing-edge layer is that sensitive to the last panel's deceleration: with
  XFOIL's edge speed but the trailing-edge stations' speed extrapolated from upstream as the coupled
  solution's was (solver.interaction.layout.sharp_trailing_edge), its delta* is 17 % and 24 % thinner
  (measured; bound 10 %) and the drag 6 % and 9 % lower.
- The trailing-edge station's speed with XFOIL's own mass defect (bladegen's panel method and
  source influence D, 81 and 161 nodes a side): the panel method's node value is an outlier,
  0.977-1.014 V_m, 16-20 % above XFOIL's 0.841-0.848 (bound 12 %), and more with more nodes (the
  sources' influence there grows with the node count), though its inviscid value keeps the wedge's
  deceleration (0.72-0.78, 0.08-0.10 below the extrapolation; bound 0.05); extrapolated from
  upstream (the treatment before) 0.4 % below to 2.7 % above XFOIL's (bound 3.5 %); by XFOIL's
  sharp trailing-edge condition (the coupled solution's) 0.5-1.2 % below it (bound 1.5 %).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "validation"))

import transition_xfoil as harness  # noqa: E402 - after sys.path.insert

POINTS = [("4412", 1e6, 0.0), ("4412", 3e6, 2.0)]


def xfoil_xtr(designation: str, reynolds: float, alpha: float, surface: str) -> float:
    return float(harness.coupled_xfoil.polars()[(designation, reynolds, alpha)][f"xtr_{surface[:3]}"])


@pytest.mark.parametrize("point", POINTS, ids=lambda p: f"{p[0]}-{p[1]:.0e}-{p[2]:g}")
def test_envelope_on_xfoil_states_reaches_n_crit_at_xfoils_transition(point):
    side = harness.dump(*point)["bottom"]
    rt = point[1] * side["ue"] * side["theta"]
    _, n = harness.amplification(side["xi"], side["H"], side["theta"], rt)
    assert np.all(np.diff(n) >= 0.0)
    assert harness.crossing_x(side["x"], n) == pytest.approx(xfoil_xtr(*point, "bottom"), abs=0.003)


@pytest.mark.slow
@pytest.mark.parametrize("point", POINTS, ids=lambda p: f"{p[0]}-{p[1]:.0e}-{p[2]:g}")
def test_coupled_equations_on_xfoil_edge_speed_transition_where_xfoil_does(point):
    solution = harness.on_xfoil_edge_speed(*point, harness.dump(*point))
    assert solution.converged, solution.message
    layers = solution.boundary_layers
    assert layers.pressure.transition_x == pytest.approx(xfoil_xtr(*point, "bottom"), abs=0.01)
    assert layers.suction.transition_x == pytest.approx(xfoil_xtr(*point, "top"), abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("point", POINTS, ids=lambda p: f"{p[0]}-{p[1]:.0e}-{p[2]:g}")
def test_extrapolated_trailing_edge_speed_thins_the_upper_layer(point):
    xfoil = harness.dump(*point)
    exact = harness.on_xfoil_edge_speed(*point, xfoil)
    extrapolated = harness.on_xfoil_edge_speed(*point, xfoil, "extrapolated")
    assert exact.converged and extrapolated.converged
    thin = extrapolated.boundary_layers.suction.delta_star_te / exact.boundary_layers.suction.delta_star_te
    assert thin < 0.9
    assert extrapolated.drag_coefficient < exact.drag_coefficient


@pytest.mark.parametrize("point", POINTS, ids=lambda p: f"{p[0]}-{p[1]:.0e}-{p[2]:g}")
def test_trailing_edge_speed_on_xfoils_mass_defect(point):
    xfoil = harness.dump(*point)
    coarse, fine = (harness.trailing_edge_speeds(*point, xfoil, n) for n in (81, 161))
    for te in (coarse, fine):
        assert te.inviscid_node < te.inviscid_extrapolated - 0.05
        assert te.viscous_node > 1.12 * te.xfoil
        assert te.viscous_extrapolated == pytest.approx(te.xfoil, rel=0.035)
        assert te.viscous_condition == pytest.approx(te.xfoil, rel=0.015)
    assert fine.viscous_node > coarse.viscous_node
