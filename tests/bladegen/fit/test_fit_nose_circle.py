"""The points' nose circle (bladegen.fit.nose) and the leading edge held to it
(bladegen.fit.model.LeadingEdgeParameters.with_held_nose), against exact answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bladegen.fit.model import LeadingEdgeParameters, held_root_thickness
from bladegen.fit.nose import nose_circle
from bladegen.leading_edge import ConstructionParabola, LeadingEdgeSide

RADIUS = 0.0085  # [b]
TILT = -4.2  # [deg] direction of the centre from the origin
SIGMA = 1e-7  # [b] the points' scatter (1e-5 mm at 50 mm per b is 2e-7 b, uniform: 5.8e-8)


def _nose_points(on_suction: int, on_pressure: int) -> tuple[np.ndarray, np.ndarray]:
    """Points of a circle of RADIUS through the origin, centre at TILT, `on_*` points per side on it
    after the origin (every 0.0025 b of arc), then each side going on straight along its tangent
    (curvature jumping to 0)."""
    centre = RADIUS * np.array([math.cos(math.radians(TILT)), math.sin(math.radians(TILT))])
    front = math.atan2(-centre[1], -centre[0])  # angle of the origin seen from the centre
    sides = []
    for sign, count in ((-1.0, on_suction), (1.0, on_pressure)):  # suction above (clockwise from the front)
        angles = front + sign * 0.0025 / RADIUS * np.arange(count + 1)
        arc = centre + RADIUS * np.column_stack([np.cos(angles), np.sin(angles)])
        tangent = sign * np.array([-math.sin(angles[-1]), math.cos(angles[-1])])
        straight = arc[-1] + 0.0025 * np.arange(1, 8)[:, None] * tangent
        sides.append(np.vstack([arc, straight]))
    sides[0][0] = sides[1][0] = 0.0
    return sides[0], sides[1]


@pytest.mark.parametrize("on_suction, on_pressure", [(0, 4), (2, 3), (3, 3)])
def test_nose_circle_is_the_run_on_the_circle(on_suction, on_pressure):
    """The run found is the points on the circle, its radius and centre direction those drawn (to the
    Gauss-Newton circle's round-off; the points are exact)."""
    circle = nose_circle(*_nose_points(on_suction, on_pressure), SIGMA)
    assert circle is not None
    assert circle.on_circle == (on_suction, on_pressure)
    assert circle.circle.radius == pytest.approx(RADIUS, rel=1e-9)
    assert circle.direction == pytest.approx(TILT, abs=1e-7)


@pytest.mark.parametrize("on_suction, on_pressure", [(0, 4), (2, 3)])
def test_run_widths_where_the_points_leave_the_circle(on_suction, on_pressure):
    """Each side with points on the circle gets the circle's run to halfway between its last point on it
    and the next, measured along the centre's direction times cos(beta_c) (the construction parameter
    w of a held nose); a side with none gets no run."""
    suction, pressure = _nose_points(on_suction, on_pressure)
    circle = nose_circle(suction, pressure, SIGMA)
    along = np.array([math.cos(math.radians(TILT)), math.sin(math.radians(TILT))])
    for points, count, width in zip((suction, pressure), (on_suction, on_pressure), circle.run_widths):
        if count == 0:
            assert width is None
            continue
        expected = float(np.dot(0.5 * (points[count] + points[count + 1]), along)) * math.cos(math.radians(TILT))
        assert width == pytest.approx(expected, rel=1e-9)
        assert np.dot(points[count], along) < width / math.cos(math.radians(TILT)) < np.dot(points[count + 1], along)


def test_no_nose_circle_where_no_four_points_are_one():
    """A sharp-ish nose (a parabola y^2 = 2 R x bent over: no two points further than its vertex lie on
    one circle within 1e-7 b) gives none; three points always fit a circle, so none is claimed from them."""
    y = 0.0025 * np.arange(0, 8)
    suction = np.column_stack([y**2 / (2 * RADIUS) + 40.0 * y**3, y])  # curvature changing from the front on
    pressure = np.column_stack([y**2 / (2 * RADIUS) + 40.0 * y**3, -y])
    assert nose_circle(suction, pressure, SIGMA) is None


def test_held_nose_has_the_circle_curvature_and_direction():
    """The held leading edge's nose (bladegen.leading_edge, eq. 20 with nu and the shoulder) has the
    circle's radius at the front, by its own closed-form derivatives, and its normal there points
    along beta_c to the centre; solve's vector cannot move beta_c or delta."""
    free = LeadingEdgeParameters(1.3, 0.1532, (-3.0, 25.0), None, (-0.09, -0.08, math.log(1e-6), math.log(2e-3)))
    held = free.with_held_nose(RADIUS, TILT, (0.05, -0.07, math.log(3e-4), math.log(3e-3)), keep_x=(0.03, 0.02))
    assert held.root_thickness == pytest.approx(math.sqrt(2 * RADIUS) * (1 + math.tan(math.radians(TILT)) ** 2) ** 0.25,
                                                rel=1e-15)
    # each parabola keeps its height at P1's x: p(x) = e1 x + e2 x^2
    for k, x in enumerate((0.03, 0.02)):
        before = math.tan(math.radians(1.3)) * x + free.e2[k] * x**2
        after = math.tan(math.radians(TILT)) * x + held.e2[k] * x**2
        assert after == pytest.approx(before, abs=1e-15)
    moved = held.with_vector(np.array(held.vector()) + 0.01)
    assert (moved.construction_angle, moved.root_thickness) == (held.construction_angle, held.root_thickness)
    assert moved.e2 == pytest.approx(tuple(e + 0.01 for e in held.e2), abs=1e-15)
    assert moved.free_size == moved.size - 2
    for k, side in enumerate((1.0, -1.0)):
        le = LeadingEdgeSide(ConstructionParabola(math.tan(math.radians(TILT)), held.e2[k]), side,
                             held.root_thickness, np.array([0.01, -0.2, 0.5, 1.0]), 0.02, held.circular_nu(),
                             held.mu(k), held.w0(k))
        _, r_u, r_uu = le.derivatives(np.array([0.0]), order=2)
        cross = r_u[0, 0] * r_uu[0, 1] - r_u[0, 1] * r_uu[0, 0]
        assert abs(cross) / np.linalg.norm(r_u[0]) ** 3 == pytest.approx(1.0 / RADIUS, rel=1e-12)
        tangent = r_u[0] / np.linalg.norm(r_u[0])
        inward = r_uu[0] - (r_uu[0] @ tangent) * tangent  # the curvature vector points to the centre
        assert math.degrees(math.atan2(inward[1], inward[0])) == pytest.approx(TILT, abs=1e-9)


def test_held_root_thickness_inverts_the_nose_radius():
    for angle in (-30.0, 0.0, 12.5):
        le = LeadingEdgeSide(ConstructionParabola(math.tan(math.radians(angle)), 0.0), 1.0,
                             held_root_thickness(RADIUS, angle), np.zeros(4), 0.02)
        assert le.nose_radius == pytest.approx(RADIUS, rel=1e-14)
