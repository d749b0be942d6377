"""Throat placement: the throat is the shortest distance to the suction surface, perpendicular."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from bladegen.throat import ThroatError, place_throat_node


@pytest.mark.parametrize("name", ["A1", "A2", "B1", "B2"])
def test_nearest_suction_point_is_at_distance_o(paper_cases, paper_blades, name):
    blade = paper_blades[name]
    o = paper_cases[name].blade.cascade.resolved_throat
    centre = blade.throat.centre
    surface = blade.suction
    tau = np.linspace(0.0, surface.parts, 40001)
    d = np.linalg.norm(surface.point(tau) - centre, axis=-1)
    i = int(np.argmin(d))
    best = minimize_scalar(
        lambda t: np.linalg.norm(surface.point(np.array([t]))[0] - centre),
        bounds=(tau[max(i - 1, 0)], tau[min(i + 1, tau.size - 1)]), method="bounded", options={"xatol": 1e-12},
    )
    assert abs(best.fun - o) < 1e-9
    # the nearest point is the placed node
    assert np.linalg.norm(surface.point(np.array([best.x]))[0] - blade.throat.point) < 1e-5


@pytest.mark.parametrize("name", ["A1", "A2", "B1", "B2"])
def test_suction_spline_perpendicular_to_throat_line(paper_blades, name):
    blade = paper_blades[name]
    k = blade.throat.node_index
    g = blade.suction.geometry(np.array([1.0 + k]))  # node k (0-based) sits at tau = 1 + k
    radial = g["point"][0] - blade.throat.centre
    error = np.degrees(np.arcsin(abs(np.dot(g["tangent"][0], radial)) / np.linalg.norm(radial)))
    assert error < 1e-8
    assert np.linalg.norm(radial) == pytest.approx(blade.throat.radius, abs=1e-12)


def test_solved_node_is_near_the_printed_guess(paper_blades):
    moved = {name: blade.throat.moved_by for name, blade in paper_blades.items()}
    assert all(0.0 < d < 0.03 for d in moved.values()), moved


def test_no_perpendicular_point_is_a_clear_error():
    nodes = np.array([[0.1, 0.07], [0.2856, 0.02], [0.5617, -0.2211], [1.0, -1.0]])
    with pytest.raises(ThroatError, match="no point on the throat circle"):
        place_throat_node(nodes, 2, np.array([1.0, 0.1547]), 5.0, 4.8, -3.5994, -65.0)


def test_throat_node_must_be_interior():
    nodes = np.array([[0.1, 0.07], [0.5, -0.2], [1.0, -1.0]])
    with pytest.raises(ThroatError, match="interior node"):
        place_throat_node(nodes, 0, np.array([1.0, 0.15]), 0.5, 4.8, -3.6, -65.0)

