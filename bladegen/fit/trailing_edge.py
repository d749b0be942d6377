"""Where a rounded trailing edge begins on each surface, from the curvature of the points.

As in bladegen.closure: the rounding ends where the curvature has fallen to SEPARATION_FRACTION
of its value at the trailing-edge point. Here the curve is the quintic interpolant
(bladegen.fit.interpolation) of the points round the trailing edge, the last ROUNDING_SHARE of
each surface: suction points (LE -> TE), then the pressure points back upstream, so that the
trailing-edge point, the last point of both surfaces, is an interior point. Walking from it
along each side, the first parameter where |C| = SEPARATION_FRACTION |C_TE| (sampled
SAMPLES_PER_INTERVAL times per interval, then Brent's method) is the end of the rounding; the data point
nearest to it is where the surface's trailing-edge region begins.
"""

from __future__ import annotations

import numpy as np
from dataclasses import dataclass

from ..roots import bracketed_root

from bladegen.closure import SEPARATION_FRACTION
from bladegen.errors import CaseError

from .interpolation import PointCurve

ROUNDING_SHARE = 0.25  # the rounding must end within this share of each surface's points
SAMPLES_PER_INTERVAL = 8
CIRCLE_SIGNIFICANCE = 0.01
"""A rounding is taken for a circle unless its residuals would arise by the points' scatter alone with
less than this probability (RoundingFit.not_a_circle). Measured (chi-square N RMS^2 / sigma^2 with N - 3
degrees of freedom, sigma the larger surface's scatter, bladegen.fit.scatter): the real A1, A2 and B2
files of tests/helpers/real_blade.py (a circle of r = 0.01 b, 0.01 mm decimals) 8.0, 12.9, 10.7 (p = 0.43,
0.23, 0.30: 11, 13 and 12 points), B2 with a circular and an elliptic nose (1e-5 mm) 1.9 and 2.7 (p = 0.98, 0.95); the Kiock blade's trailing edge
(../shared/validation/kiock: 7 points of a cut hand-smoothed by the digitiser, r = 0.030 b, RMS 5.1e-4 b
against the scatter 1.4e-4 b) 90.7 with 4 degrees of freedom, p = 1e-18: no circle."""


def rounding_start(suction: np.ndarray, pressure: np.ndarray) -> tuple[int, int]:
    """Indices of the suction and pressure points where the rounded trailing edge begins.

    Both surfaces are ordered LE -> TE and end at the same trailing-edge point; raises CaseError
    when they do not or when the curvature does not fall off within ROUNDING_SHARE of a side.
    """
    if np.linalg.norm(suction[-1] - pressure[-1]) > 1e-12 * max(1.0, float(np.ptp(suction[:, 0]))):
        raise CaseError(f"fit input: the surfaces end at different points ({suction[-1].tolist()} and "
                        f"{pressure[-1].tolist()}): a blunt trailing edge, not a rounding; fit to the ends")
    counts = [max(3, int(ROUNDING_SHARE * points.shape[0])) for points in (suction, pressure)]
    around = np.vstack([suction[-counts[0]:], pressure[-counts[1]:-1][::-1]])
    curve = PointCurve(around)
    t_te = curve.t[counts[0] - 1]
    level = SEPARATION_FRACTION * abs(float(curve.curvature(t_te)))
    ends = []
    for name, stop in (("suction", curve.t[0]), ("pressure", curve.t[-1])):
        samples = SAMPLES_PER_INTERVAL * (counts[0] if name == "suction" else counts[1])
        walk = np.linspace(t_te, stop, samples + 1)
        below = np.nonzero(np.abs(curve.curvature(walk)) < level)[0]
        if below.size == 0:
            raise CaseError(f"fit input: the trailing edge of the {name} surface shows no rounding ending within "
                            f"the last {ROUNDING_SHARE:.0%} of its points (the curvature stays above "
                            f"{SEPARATION_FRACTION:.0%} of its value at the trailing-edge point)")
        k = below[0]
        ends.append(bracketed_root(lambda t: abs(float(curve.curvature(t))) - level, walk[k - 1], walk[k]))
    nearest = [int(np.argmin(np.abs(curve.t - t))) for t in ends]
    s_index = suction.shape[0] - counts[0] + nearest[0]
    p_index = pressure.shape[0] - 1 - (nearest[1] - (counts[0] - 1))
    return s_index, p_index


@dataclass(frozen=True)
class RoundingFit:
    """The circle fitted to a file's rounded trailing edge, as the fitted case's [trailing_edge]."""

    centre: np.ndarray
    """(2,) c [b]."""
    radius: float
    """r [b]; the case's thickness is t = 2 r."""
    rms: float
    """RMS distance of the rounding's points from the circle [b]."""
    max_deviation: float
    """Largest distance of a rounding point from the circle [b]."""
    points: int
    """Points of the rounding fitted (both surfaces' trailing-edge regions, the TE point once)."""

    @property
    def thickness(self) -> float:
        return 2.0 * self.radius

    def tip(self, suction_angle: float, pressure_angle: float) -> np.ndarray:
        """P = c + r e, e the bisector of the end directions: the case's trailing-edge point, so that
        bladegen.trailing_edge lays this circle (its centre P - r e) again."""
        d = [np.array([np.cos(np.radians(a)), np.sin(np.radians(a))]) for a in (suction_angle, pressure_angle)]
        e = (d[0] + d[1]) / np.linalg.norm(d[0] + d[1])
        return self.centre + self.radius * e

    def not_a_circle(self, scatter: float) -> str | None:
        """Why the rounding's points are no circle, or None: the chi-square test of its residuals against
        the points' scatter sigma = ``scatter`` [b], X = N RMS^2 / sigma^2 with N - 3 degrees of freedom
        (the circle's centre and radius fitted), refused where X exceeds its 1 - CIRCLE_SIGNIFICANCE
        quantile; with 3 points every circle fits them (no test)."""
        from scipy.stats import chi2

        freedom = self.points - 3
        if freedom < 1 or scatter <= 0.0:
            return None
        statistic = self.points * self.rms**2 / scatter**2
        limit = float(chi2.ppf(1.0 - CIRCLE_SIGNIFICANCE, freedom))
        if statistic <= limit:
            return None
        return (f"the rounding's {self.points} points lie {self.rms:.2g} b RMS (at most {self.max_deviation:.2g} b) "
                f"from their fitted circle of radius {self.radius:.3g} b, {self.rms / scatter:.2g} times the points' "
                f"scatter {scatter:.2g} b (chi-square {statistic:.3g} above {limit:.3g}, its "
                f"{1.0 - CIRCLE_SIGNIFICANCE:.0%} point with {freedom} degrees of freedom): no circle; the rounding "
                f"is left out and the surfaces end where it begins")

    def report(self) -> dict:
        return {"shape": "circle", "thickness": self.thickness, "centre": self.centre.tolist(),
                "rms_deviation": self.rms, "max_deviation": self.max_deviation, "points": self.points}


def fit_rounding(suction_region: np.ndarray, pressure_region: np.ndarray) -> RoundingFit:
    """Least-squares circle through the rounding's points: the algebraic (Kasa) circle,
    x^2 + y^2 + D x + E y + F = 0 linear in (D, E, F), as the start of Gauss-Newton on the
    geometric distances |p_i - c| - r. Each region holds the points after the last fitted one (the
    rounding's start, nearest to where |C| has fallen to 5 %, lies on the surface: with it the
    circle of A2_real (tests/helpers/real_blade.py, r = 0.01) had an RMS of 6.1e-4 b and r = 0.0120,
    without it 5.8e-5 b, the 0.01 mm rounding's) up to the trailing-edge point, common to both."""
    points = np.vstack([suction_region, pressure_region[:-1]])
    if points.shape[0] < 3:
        raise CaseError(f"fit input: the rounded trailing edge has {points.shape[0]} points; a circle needs 3")
    design = np.column_stack([points, np.ones(points.shape[0])])
    d, e, f = np.linalg.lstsq(design, -np.sum(points**2, axis=1), rcond=None)[0]
    centre = -0.5 * np.array([d, e])
    radius = float(np.sqrt(max(centre @ centre - f, 0.0)))
    for _ in range(50):
        offset = points - centre
        distance = np.linalg.norm(offset, axis=1)
        residual = distance - radius
        jacobian = np.column_stack([-offset / distance[:, None], -np.ones(points.shape[0])])
        step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
        centre, radius = centre + step[:2], radius + float(step[2])
        if np.max(np.abs(step)) < 1e-15 * max(1.0, radius):
            break
    residual = np.linalg.norm(points - centre, axis=1) - radius
    return RoundingFit(centre, radius, float(np.sqrt(np.mean(residual**2))), float(np.max(np.abs(residual))),
                       points.shape[0])
