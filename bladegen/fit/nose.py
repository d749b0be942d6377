"""The points' nose circle: the largest run of points round the leading edge that is a circle.

A file's circular nose that meets its surfaces with a jump of curvature (a grafted circle) is fixed
by the points on the circle, whichever side they lie on; the leading-edge curve's own nose
curvature 2 / (delta^2 cos beta_c) (bladegen.leading_edge) is fixed by the front alone, where one
side may have no point but the leading edge itself. So the circle is read off the points: of the
runs origin + the first k_s suction and k_p pressure points (k_s, k_p = 0..RUN_POINTS, at least 4
points, so that the circle has a degree of freedom to test), the longest whose least-squares circle
(bladegen.fit.trailing_edge.fit_rounding) passes the chi-square test of its residuals against the
points' scatter (RoundingFit.not_a_circle, as the trailing edge's rounding; ties: the smaller RMS),
whose centre lies on the blade's side (between the first points of the sides, seen from the
origin) and which both sides leave outwards (the first point after the run on each side outside the
circle): without these a straight or gently curved run on one surface, exact points, passes too.
Measured: A1 with a grafted circle of radius 0.008 b (tests/helpers/real_blade.py, 1e-5 mm), the
origin and 3 pressure points, the suction side leaving the circle before its first point.
Where a side has points on the circle, the held leading edge lays the circle along it up to about
`run_width` (bladegen.leading_edge, the circle's run): halfway between its last point on the circle
and the next.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bladegen.errors import CaseError
from bladegen.parse import SHOULDER_WIDTH_RANGE

from .trailing_edge import RoundingFit, fit_rounding

RUN_POINTS = 8
"""Most points per side tried after the leading edge."""
MIN_POINTS = 4
"""A circle through 3 points always fits; 4 leave one degree of freedom for the test."""
OUTSIDE_SIGMAS = 3.0
"""How far inside the circle [sigma] a point after the run may lie (its scatter)."""


@dataclass(frozen=True)
class NoseCircle:
    """The points' nose circle and where each side leaves it."""

    circle: RoundingFit
    """The least-squares circle of the run (centre, radius [b], residuals)."""
    on_circle: tuple[int, int]
    """(k_s, k_p): points of the suction and the pressure side on it after the leading edge."""
    run_widths: tuple[float | None, float | None] = (None, None)
    """wc [b] where each side leaves the circle (`run_width`), None where no point of it is on the circle."""

    @property
    def direction(self) -> float:
        """Angle [deg] of the centre seen from the origin: the construction line of a leading-edge
        curve that osculates the circle at the front (its normal there points to the centre)."""
        return float(np.degrees(np.arctan2(self.circle.centre[1], self.circle.centre[0])))


def nose_circle(suction: np.ndarray, pressure: np.ndarray, sigma: float) -> NoseCircle | None:
    """The nose circle of the surfaces' points (N, 2) (both from the leading edge, the origin, first)
    whose scatter is `sigma` [b] (module text), or None where no run of MIN_POINTS is a circle."""
    best, best_key = None, None
    for k_s in range(min(RUN_POINTS, suction.shape[0] - 1) + 1):
        for k_p in range(min(RUN_POINTS, pressure.shape[0] - 1) + 1):
            if 1 + k_s + k_p < MIN_POINTS:
                continue
            try:
                circle = fit_rounding(suction[:k_s + 1], pressure[:k_p + 1][::-1])  # the origin once
            except CaseError:
                continue
            if (not np.isfinite(circle.radius) or circle.not_a_circle(sigma) is not None
                    or not _inside(circle.centre, suction[1], pressure[1])
                    or not _left_outward(circle, (suction[k_s + 1:k_s + 2], pressure[k_p + 1:k_p + 2]), sigma)):
                continue
            key = (circle.points, -circle.rms)
            if best_key is None or key > best_key:
                best, best_key = NoseCircle(circle, (k_s, k_p)), key
    if best is None:
        return None
    widths = tuple(run_width(points, count, best.circle.centre) for points, count in zip((suction, pressure), best.on_circle))
    return NoseCircle(best.circle, best.on_circle, widths)


def run_width(points: np.ndarray, count: int, centre: np.ndarray) -> float | None:
    """wc [b] of a side whose first `count` points after the origin lie on the nose circle of `centre`:
    halfway between the last of them and the next, measured along the direction of the centre from the
    origin (the construction line of a held nose, along which the leading edge's w runs: a point of the
    construction parabola at w lies w sqrt(1 + e1^2) along it, so w = (p . t0) cos(beta_c)); None for
    count = 0, no point after the run or a width outside the case key's range (0, 0.1] b."""
    if count == 0 or count + 1 >= points.shape[0]:
        return None
    along = centre / np.linalg.norm(centre)
    middle = 0.5 * (points[count] + points[count + 1])
    width = float(np.dot(middle, along) * along[0])
    return width if width in SHOULDER_WIDTH_RANGE else None


def _inside(centre: np.ndarray, suction: np.ndarray, pressure: np.ndarray) -> bool:
    """Whether `centre` is seen from the origin between the first suction and pressure points (the
    blade's side of its nose; the suction side above, counter-clockwise from the pressure side)."""
    return bool(pressure[0] * centre[1] - pressure[1] * centre[0] >= 0.0
                and centre[0] * suction[1] - centre[1] * suction[0] >= 0.0)


def _left_outward(circle: RoundingFit, following: tuple[np.ndarray, ...], sigma: float) -> bool:
    """Whether the first point after the run on each side (arrays of 0 or 1 points) lies outside the
    circle, less OUTSIDE_SIGMAS sigma: a surface leaves its nose circle outwards (the nose is where it
    bends most), which a circle through a run on one surface alone, the other side inside it, is not."""
    return all(np.linalg.norm(point - circle.centre) >= circle.radius - OUTSIDE_SIGMAS * sigma
               for points in following for point in points)
