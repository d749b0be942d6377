"""Starting parameters of a fit, read off the data points.

- Node layout (n nodes per surface, the trailing-edge point last): P1 at the data point nearest
  x = LEADING_EDGE_EXTENT (the paper's P1 in all four Table-1 blades, where their noses of
  radius 0.005 are long past) or NOSE_RADII nose radii if that is more, so that the
  leading-edge curve holds the whole nose (Kiock's radius is about 0.06 b), the throat node of the
  suction surface at the throat point, the other nodes at equal arc-length steps of the data
  polyline between their neighbours; on the suction surface the first free node goes between P1
  and the throat node (the paper's layout, P3s of four the throat node) and any more are shared
  between the two stretches in proportion to their lengths.
- Surface angles and C(P1): local least-squares cubics y(x) in the frame of the local chord,
  over the data points within LOCAL_WINDOW of arc length (one-sided at the trailing edge): a
  cubic is unbiased in the curvature to first order in dC/ds, and the window averages noise.
- Leading edge: beta_c and delta from a linear thickness fit to the nose points (`nose`);
  straight construction lines (e2 = 0) until bladegen.fit.strategy scans e2.
- A big nose (`_big_nose`): where that nose puts P1 at or beyond the throat (or the trailing edge),
  the points' nose circle (bladegen.fit.nose), when they show one, is held instead: beta_c the
  direction of its centre, delta its radius R (bladegen.fit.model.held_root_thickness; both fixed in
  every later solve, so that the fitted nose curvature is 1 / R), P1 at NOSE_RADII R or
  LEADING_EDGE_EXTENT but at most ROOM_SHARE of the way to the throat. Where the points show no circle
  the start refuses the nose (ValueError naming P1's x and the throat's). Measured on the Mark II vane
  of NASA CR-168015 (cases/MARKII with its corner facet, before task LE: R = 0.187 b, the throat point at
  x = 0.435 b; one fit each, so subject to the run-to-run spread of docs/fitting.md, "A big nose"; `nose` gave
  beta_c = -17.7 deg, delta = 1.86, P1 at x = 6.57 b): ROOM_SHARE 0.3 fits it (7 / 6 nodes, 5.3e-4 /
  2.4e-4 b at most), 0.5 too but worse (7 / 5 nodes, 6.9e-4 / 8.4e-4 b), 0.2, 0.4 and 0.7 build no start
  (a spline segment turning back in x, or nearly stopping). The nose fitted free from the circle's
  start instead (beta_c and delta in the solves): 0.566 at ROOM_SHARE 0.5, nose curvature +17 % of
  the circle's, 0.750 at 0.3, -34 % (docs/fitting.md, "A big nose").
  Its construction parabolas are bounded, |e2| <= BIG_NOSE_E2_BOUND (bladegen.fit.model.LeadingEdgeParameters
  .e2_bound: beyond it no blade is built, so the solves retreat): with P1 inside the nose circle (the Mark II's
  suction P1 at x = 0.06-0.13 b, R = 0.187 b) the parabola turning to vertical approaches a limit shape, the
  misfit flattens towards e2 -> -infinity, and the unbounded solves ran away along it (e2 = -7.7e39, the case's
  construction point y -3e38 b, issue 24), which round-off then steered differently from run to run. The bound is
  the extent of the e2 scan (bladegen.fit.strategy, E2_STEP E2_STEPS = 30 1/b). Measured on cases/MARKII (one fit
  each, one BLAS thread; docs/fitting.md, "A big nose", 2026-12-21 late): with 30 the suction e2 ends at -2.06 1/b,
  inside the bound, 7.24e-4 / 2.39e-4 b at most, the same bytes run after run; 15 and 20 end on the bound (20:
  5.80e-4 / 2.44e-4 b), 3 and 10 inside it but the pressure side at 3.47e-4 b.
  Its last spline segment, where shorter than the one before it, keeps a speed |r'(u)| of at least
  BIG_NOSE_SPEED_RATIO times its chord (bladegen.fit.model.irregularity, short_ratio; every segment keeps
  MIN_SPEED_RATIO = 0.25 as for every fit): the last segment leaves its node at about the speed of the longer one
  before (r' is continuous in the parameter) and ends at the scale of its own length (bladegen.quartic), so a
  short one slows within itself. On cases/MARKII the pressure side's last segment (0.13 b after 0.48 b) sat on the
  0.25 guard with |dC/ds| up to 508 1/b^2 within 0.02 b of the corner (points 0.06 b apart; issue 24); the
  fair fit could not leave it. Measured (one fit each, one BLAS thread; docs/fitting.md, "A big nose", 2026-12-21
  night): a guard on every segment at 0.30 / 0.35 only lowered the spike to 181 / 64 (the fit leans on it); on the
  last segment at 0.4 / 0.5 / 0.7 no spike (last segment 1.36 / 0.24 / 1.89 1/b^2), suction 5 / 7 / 5 nodes at
  7.0e-4 / 1.46e-4 / 6.6e-4 b, pressure 6 / 5 / 6 nodes at 3.56e-4 / 3.35e-4 / 2.35e-4 b: 0.5 kept. Which node
  counts the refinement reaches changes with the constant (another path of trials), so the suction side's
  1.46e-4 b is this constant's path, not a property of the guard.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from .model import BladeParameters, LeadingEdgeParameters, SplineParameters, held_root_thickness
from .nose import MIN_POINTS as MIN_CIRCLE_POINTS, nose_circle
from .scatter import scatter

LEADING_EDGE_EXTENT = 0.1  # [b] x of P1 to start from ...
NOSE_RADII = 4.0  # ... or this many nose radii, if more
LOCAL_WINDOW = 0.05  # [b] half-width in arc length of the local cubic fits
NOSE_EXTENT = 0.05  # [b] the nose fit takes the points with w below this
NOSE_DEGREE = 4
NOSE_SEARCH = 30.0  # [deg] beta_c is sought within this of the inlet angle
MIN_LOCAL_POINTS = 5
ROOM_SHARE = 0.3
"""A big nose's P1 lies at most this share of the way to the throat (module text)."""
BIG_NOSE_E2_BOUND = 30.0
"""[1/b] |e2| of a big nose's construction parabolas at most this (bladegen.fit.model.LeadingEdgeParameters.e2_bound;
module text)."""
BIG_NOSE_SPEED_RATIO = 0.5
"""[-] a big nose's last spline segment, where shorter than the one before it, keeps a speed |r'(u)| of at least
this times its chord (bladegen.fit.model.LeadingEdgeParameters.speed_ratio; module text)."""


def arc_length(points: np.ndarray) -> np.ndarray:
    """Cumulative polyline length from the first point [b]."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def _window(s: np.ndarray, centre: float, half_width: float) -> np.ndarray:
    """Indices of the points within half_width of arc length `centre`, at least MIN_LOCAL_POINTS."""
    distance = np.abs(s - centre)
    inside = np.nonzero(distance <= half_width)[0]
    if inside.size >= MIN_LOCAL_POINTS:
        return inside
    return np.sort(np.argsort(distance, kind="stable")[:MIN_LOCAL_POINTS])


def local_angle_curvature(points: np.ndarray, index: int) -> tuple[float, float]:
    """Tangent angle [deg] (direction of increasing index) and signed curvature [1/b] at point
    `index`, from a least-squares cubic y(x) over the window in the frame of the local chord."""
    s = arc_length(points)
    near = _window(s, s[index], LOCAL_WINDOW)
    chord = points[near[-1]] - points[near[0]]
    e = chord / np.linalg.norm(chord)
    local = (points[near] - points[index]) @ np.array([[e[0], -e[1]], [e[1], e[0]]])
    c = np.polynomial.polynomial.polyfit(local[:, 0], local[:, 1], 3)
    slope, second = c[1], 2.0 * c[2]
    angle = np.degrees(np.arctan2(e[1], e[0]) + np.arctan(slope))
    return float(angle), float(second / (1.0 + slope**2) ** 1.5)


def _thickness_misfit(suction: np.ndarray, pressure: np.ndarray, beta_c: float) -> tuple[float, float]:
    """(sum of squared thickness residuals [b^2], delta) of the straight-line nose model at beta_c [deg]."""
    beta = np.radians(beta_c)
    along, normal = np.array([np.cos(beta), np.sin(beta)]), np.array([-np.sin(beta), np.cos(beta)])
    blocks = []
    for side, points in ((1.0, suction[1:]), (-1.0, pressure[1:])):
        w = (points @ along) * np.cos(beta)
        near = (w > 0.0) & (w < NOSE_EXTENT)
        blocks.append((w[near], side * (points[near] @ normal)))
    degree = max(0, min(NOSE_DEGREE, min(w.size for w, _ in blocks) - 2))
    rows = sum(w.size for w, _ in blocks)
    matrix, thickness = np.zeros((rows, 1 + 2 * degree)), np.concatenate([t for _, t in blocks])
    row = 0
    for j, (w, _) in enumerate(blocks):
        matrix[row:row + w.size, 0] = np.sqrt(w)
        matrix[row:row + w.size, 1 + j * degree:1 + (j + 1) * degree] = w[:, None] ** np.arange(1, degree + 1)
        row += w.size
    coefficients = np.linalg.lstsq(matrix, thickness, rcond=None)[0]
    return float(np.sum((matrix @ coefficients - thickness) ** 2)), float(coefficients[0])


def nose(suction: np.ndarray, pressure: np.ndarray, guess: float) -> tuple[float, float]:
    """(beta_c [deg], delta [b^(1/2)]) of the nose, from the points with w < NOSE_EXTENT.

    With a straight construction line at beta_c (e2 = 0) the thickness of eq. 21 is linear in
    its coefficients: T(w) = delta sqrt(w) + sum_k c_k w^k, k = 1..NOSE_DEGREE, with one delta
    and c_k per side, w = (p . e) cos(beta_c) and T = +-p . N0 for a data point p
    (e = (cos beta_c, sin beta_c), N0 = (-sin beta_c, cos beta_c)). The least-squares misfit is
    minimised over beta_c within NOSE_SEARCH of `guess` [deg] (bounded Brent). The curved
    construction parabola of the fitted blade changes T by O(e2 w^2), which the c_k absorb
    here: on the Table-1 blades this gives beta_c to 0.15 deg and delta to 2 %.
    """
    found = minimize_scalar(lambda b: _thickness_misfit(suction, pressure, b)[0],
                            bounds=(guess - NOSE_SEARCH, guess + NOSE_SEARCH), method="bounded",
                            options={"xatol": 1e-6})
    return float(found.x), _thickness_misfit(suction, pressure, float(found.x))[1]


def _spread(s: np.ndarray, lo: float, hi: float, count: int) -> list[float]:
    """`count` arc lengths at equal steps strictly between lo and hi."""
    return list(np.linspace(lo, hi, count + 2)[1:-1])


def node_layout(points: np.ndarray, count: int, throat_index: int | None,
                first_x: float) -> tuple[np.ndarray, int | None]:
    """Indices of `count` data points as nodes (P1 ... TE) and the throat node's place among them.

    `throat_index`: the data point at the throat (suction surface), or None; `first_x`: x of P1.
    """
    s = arc_length(points)
    first = int(np.argmin(np.abs(points[:, 0] - first_x)))
    last = points.shape[0] - 1
    if throat_index is None:
        targets = [s[first]] + _spread(s, s[first], s[last], count - 2) + [s[last]]
        k = None
    else:
        free = count - 3
        before_len, after_len = s[throat_index] - s[first], s[last] - s[throat_index]
        before = min(free, max(1, round(free * before_len / (before_len + after_len)))) if free else 0
        targets = ([s[first]] + _spread(s, s[first], s[throat_index], before) + [s[throat_index]]
                   + _spread(s, s[throat_index], s[last], free - before) + [s[last]])
        k = 1 + before
    indices = np.array([int(np.argmin(np.abs(s - target))) for target in targets])
    if np.any(np.diff(indices) <= 0):
        raise ValueError(f"{count} nodes need more data points between the leading and the trailing edge")
    return indices, k


def start_spline(points: np.ndarray, indices: np.ndarray, throat_index: int | None) -> SplineParameters:
    """Spline parameters with nodes at the data points `indices` and locally fitted end values."""
    start_angle, start_curvature = local_angle_curvature(points, int(indices[0]))
    end_angle, _ = local_angle_curvature(points, int(indices[-1]))
    return SplineParameters(points[indices].copy(), start_angle, start_curvature, end_angle, throat_index)


def _big_nose(suction: np.ndarray, pressure: np.ndarray, room: float) -> tuple[LeadingEdgeParameters, float] | None:
    """(leading edge held to the points' nose circle, x of P1) for a nose too large for `nose` (module
    text), or None where the points show no nose circle (bladegen.fit.nose)."""
    circle = nose_circle(suction, pressure, max(scatter(suction), scatter(pressure)))
    if circle is None:
        return None
    radius, angle = circle.circle.radius, circle.direction
    first_x = min(max(LEADING_EDGE_EXTENT, NOSE_RADII * radius), ROOM_SHARE * room)
    return LeadingEdgeParameters(angle, held_root_thickness(radius, angle), (0.0, 0.0), held_nose=(radius, angle),
                                 e2_bound=BIG_NOSE_E2_BOUND, speed_ratio=BIG_NOSE_SPEED_RATIO), first_x


def start_parameters(suction: np.ndarray, pressure: np.ndarray, counts: tuple[int, int], throat_index: int,
                     inlet_angle: float) -> BladeParameters:
    """Starting parameters for `counts` nodes per surface (suction, pressure); raises ValueError for a
    nose that neither `nose` nor the points' nose circle can start (module text)."""
    beta_c, delta = nose(suction, pressure, inlet_angle)
    leading_edge = LeadingEdgeParameters(beta_c, delta, (0.0, 0.0))
    first_x = max(LEADING_EDGE_EXTENT, NOSE_RADII * 0.5 * delta**2 * np.cos(np.radians(beta_c)))
    room = min(suction[-1 if throat_index is None else throat_index, 0], pressure[-1, 0])  # P1 comes before it
    if not first_x < room:
        big = _big_nose(suction, pressure, room)
        if big is None:
            raise ValueError(f"the points' nose fits the paper's leading edge with radius delta^2/2 = {0.5 * delta**2:.3g} b "
                             f"(delta {delta:.3g}, beta_c {beta_c:.3g} deg), so P1 would lie at x = {first_x:.3g} b, "
                             f"{NOSE_RADII:g} nose radii back, beyond the "
                             f"{'throat' if throat_index is not None else 'trailing edge'} at x = {room:.3g} b, and "
                             f"the points show no nose circle to hold instead (bladegen.fit.nose: no run of "
                             f"{MIN_CIRCLE_POINTS} or more points round the front is a circle within their scatter): "
                             f"a nose this large is outside the leading-edge model")
        leading_edge, first_x = big
    s_indices, k = node_layout(suction, counts[0], throat_index, first_x)
    p_indices, _ = node_layout(pressure, counts[1], None, first_x)
    return BladeParameters(leading_edge, start_spline(suction, s_indices, k), start_spline(pressure, p_indices, None))
