"""Bad inputs get a CaseError naming the field, the value and what is allowed; the fit is
deterministic; the trailing-edge detector finds a rounding."""

from __future__ import annotations

import numpy as np
import pytest

from bladegen.app.run.writers import export_points, selig_points
from bladegen.errors import CaseError
from bladegen.fit import BladePoints, fit_blade, rounding_start


@pytest.fixture(scope="module")
def a1_points(paper_blades, paper_cases):
    loop = selig_points(paper_blades["A1"], export_points(paper_blades["A1"], 120))
    cascade = paper_cases["A1"].blade.cascade
    return dict(suction=loop[:120][::-1], pressure=loop[119:], pitch=cascade.resolved_pitch,
                inlet_angle=cascade.inlet_angle, exit_angle=cascade.exit_angle)


@pytest.mark.parametrize("change, match", [
    (dict(suction=np.zeros((5, 2))), r"suction points = 5 points: at least 12"),
    (dict(pressure=np.ones((30, 3))), r"pressure points = shape \(30, 3\)"),
    (dict(pitch=-1.0), r"pitch = -1.0: expected S/b > 0"),
    (dict(inlet_angle=95.0), r"inlet_angle = 95.0: expected an angle"),
    (dict(exit_angle=10.0), r"exit_angle = 10.0: expected below inlet_angle"),
    (dict(throat=2.0), r"throat = 2.0: expected o/b in \(0, 1.1547"),
    (dict(trailing_edge_start=(3, 100)), r"trailing_edge_start \(suction\) = 3"),
])
def test_bad_points(a1_points, change, match):
    with pytest.raises(CaseError, match=match):
        BladePoints(**{**a1_points, **change})


def test_leading_edge_must_be_the_origin(a1_points):
    shifted = a1_points["suction"] + np.array([0.01, 0.0])
    with pytest.raises(CaseError, match=r"suction points\[0\] = \(0.01, 0\).*origin"):
        BladePoints(**{**a1_points, "suction": shifted})


@pytest.mark.parametrize("tolerance", [0.0, 1e-12, 0.5, float("nan")])
def test_tolerance_out_of_range(a1_points, tolerance):
    with pytest.raises(CaseError, match=r"--tolerance = .*: expected a number of axial chords in \[1e-09, 0.01\]"):
        fit_blade(BladePoints(**a1_points), tolerance=tolerance)


@pytest.mark.parametrize("nodes", [2, 13, (4,), 4.5])
def test_nodes_out_of_range(a1_points, nodes):
    with pytest.raises(CaseError, match=r"--nodes = .*: expected a whole number of nodes per surface in 3..12"):
        fit_blade(BladePoints(**a1_points), nodes=nodes)


def test_too_few_points_for_the_nodes(a1_points):
    with pytest.raises(CaseError, match=r"suction points: 20 points to fit; 10 nodes need at least 46"):
        fit_blade(BladePoints(**{**a1_points, "suction": a1_points["suction"][::6]}), nodes=10)


@pytest.mark.slow
def test_deterministic(a1_points):
    first, second = (fit_blade(BladePoints(**a1_points), nodes=4) for _ in range(2))
    assert first.case_toml("A1") == second.case_toml("A1")
    assert first.to_json() == second.to_json()


def test_rounding_found_where_the_curvature_falls():
    """A blade whose trailing edge is a circle of radius r tangent to both surfaces: the rounding
    begins at the tangent points (the detector's 5 % level lies at the first point beyond)."""
    r, n = 0.02, 200
    angle = np.linspace(0.5 * np.pi, -0.5 * np.pi, 41)  # round the edge, top to bottom
    arc = np.column_stack([1.0 - r + r * np.cos(angle), r * np.sin(angle)])
    x = np.linspace(0.0, 1.0 - r, n)[1:-1]
    top = np.column_stack([x, r * np.sqrt(x / (1.0 - r))])
    bottom = np.column_stack([x, -r * np.sqrt(x / (1.0 - r))])
    suction = np.vstack([[0.0, 0.0], top, arc[:21]])
    pressure = np.vstack([[0.0, 0.0], bottom, arc[20:][::-1]])
    i_s, i_p = rounding_start(suction, pressure)
    assert abs(suction[i_s, 0] - (1.0 - r)) <= 0.01 and abs(pressure[i_p, 0] - (1.0 - r)) <= 0.01
    assert i_s < suction.shape[0] - 5 and i_p < pressure.shape[0] - 5


def test_rounding_needs_a_common_trailing_edge(a1_points):
    pressure = a1_points["pressure"].copy()
    pressure[-1] += [0.0, 0.01]
    with pytest.raises(CaseError, match="blunt trailing edge"):
        rounding_start(a1_points["suction"], pressure)
