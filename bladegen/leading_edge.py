"""The leading edge (the paper's eqs. 20-21): thickness on parabolic construction lines.

Each side has a construction parabola from the origin, x = w, p(w) = e1 w + e2 w^2, with
e1 = tan(beta_c) and e2 = (Yc - e1 Xc) / Xc^2 so that it passes through (Xc, Yc). A thickness
    T(w) = delta sqrt(w) + c1 w + c2 w^2 + c3 w^3 + c4 w^4
is laid along the unit normal N(w) = side (-p'(w), 1) / sqrt(1 + p'(w)^2) (side = +1 above the
line for the suction surface, -1 below it for the pressure surface):
    P(w) = (w, p(w)) + T(w) N(w),  0 <= w <= w1,
where w1 is the foot of the perpendicular from P1 to the parabola. c1..c4 make T and its first
three w-derivatives equal those of the normal distance d(w) of the spline from the parabola at
w1, so the leading-edge curve and the spline touch to third order at P1: position, tangent,
curvature and slope of curvature are continuous there. d(w) and its derivatives are computed
exactly with jets (truncated Taylor series), not by finite differences.

Round noses (the case key `three_halves_thickness` nu per side; default 0, the paper's T
exactly): the thickness gets one more term,
    T(w) = delta sqrt(w) + nu w^(3/2) + c1 w + c2 w^2 + c3 w^3 + c4 w^4,
c1..c4 matched at P1 as before. A circle of radius R on a straight construction line has the
thickness sqrt(2 R w - w^2) = delta sqrt(w) - w^(3/2) / (2 delta) + O(w^(5/2)), delta = sqrt(2 R);
an ellipse of semi-axes a along the line and b across it b sqrt(2 w / a - w^2 / a^2) =
delta sqrt(w) - delta w^(3/2) / (4 a) + O(w^(5/2)), delta = b sqrt(2 / a). The paper's T has no
w^(3/2) term to match, so it leaves such a nose within a few nose radii; nu = -1 / (2 delta)
(circle) or -delta / (4 a) (ellipse) follows it to O(w^(5/2)) instead.

The curve is evaluated in u = sqrt(w / w1) in [0, 1], in which it is polynomial except for the
smooth factor 1/sqrt(1 + p'^2), so it stays regular at the nose: r_u(0) = delta sqrt(w1) N(0).
Nose curvature magnitude 2 / (delta^2 cos beta_c), radius delta^2 cos(beta_c) / 2, with any nu
(nu w^(3/2) = nu w1^(3/2) u^3 enters r_uuu(0) only).

Noses joined with slope continuity only (the case keys `shoulder_thickness` mu and
`shoulder_width` w0 per side; default mu = 0, no term): a real blade's circular nose often meets
its surfaces with a jump of curvature (a grafted circle of 118 1/b going on into a surface of
26-43), which a curve whose every term acts over the whole of [0, w1] spreads over about 0.01 b.
A continuous curvature that falls by dC over an arc length L departs from the jumping one by
about dC L^2 / 24 (3.5e-5 b for dC = 92 1/b, L = 0.003 b), so a G3 curve can follow the jump if it
may change over such a short length. The shoulder
    mu w^(5/2) / (w0 + w)^2  =  (mu / w0^2) w^(5/2) + O(w^(7/2))   for w << w0,
                             =  mu sqrt(w) - 2 mu w0 / sqrt(w) + ... for w >> w0,
changes the root thickness from delta at the nose to delta + mu beyond about w0 from it. Being
O(w^(5/2)) (u^5) it leaves the nose to delta and nu: the curvature 2 / (delta^2 cos beta_c) and its
first two derivatives along the curve at the front, so that a circular nose (nu = -1 / (2 delta)
on a straight line) stays one to that order on both sides while each side takes its own thickness
root after it. c1..c4 still match the spline to third order at P1. In u (w = w1 u^2, a = w0 / w1)
it is mu sqrt(w1) f(u), f = A B with A = u^5, B = s^(-2), s = a + u^2, whose u-derivatives are
B1 = -4 u s^(-3), B2 = -4 s^(-3) + 24 u^2 s^(-4), B3 = 72 u s^(-4) - 192 u^3 s^(-5) (Leibniz).

A nose circle run on along a side (the case key `circle_width` wc per side; default none): a grafted
circle that goes on along one side, beyond the front, up to a jump of curvature (A1's and A2's with the
0.008 b circle: along the pressure side to x = 0.0052 b) is not followed by the thickness above, whose
c1 w (fixed by P1, 0.1 b away) and the construction parabola's bend (nu w^(3/2) is the circle's only on
a straight line: e2 adds a w term -side e2 delta^2 / k^2 and moves the higher ones) bend the side
away from the circle right after the front. With a run the thickness is
    T(w) = S(w) + g(w) (T_paper(w) - S(w)),   g(w) = w^n / (wc^n + w^n),  n = GATE_POWER,
where T_paper is the thickness above (delta, nu, the shoulder, c1..c4) and S(w) = sum_m b_m w^(m/2)
(m <= SERIES_ORDER) lays the circle of the nose curvature, radius R = delta^2 / (2 k), k =
sqrt(1 + e1^2), centre R (1, e1) / k, along the normals of the construction parabola to O(w^4)
(`circle_series`). Up to about wc / 2 the side is that circle (g = O(w^n)), beyond about 2 wc the
paper's thickness; c1..c4 are matched at P1 as before, on the basis g w^k, so the side still touches
the spline to third order at P1, and the nose curvature stays 2 / (delta^2 cos beta_c). In u,
g = A / s, A = u^(2n), s = (wc / w1)^n + A: 1/s has the u-derivatives -A1 / s^2, 2 A1^2 / s^3 - A2 / s^2,
-6 A1^3 / s^4 + 6 A1 A2 / s^3 - A3 / s^2 (Ak the k-th of A), and g and T follow by Leibniz. Measured
(validation/fit_nose_curvature.py): A1's and A2's pressure sides with the 0.008 b circle, its largest
curvature within 0.01 b of the front from 144 / 146 1/b (+22 / +24 % of the circle's, without a run)
to 119.2 / 119.5 (+1.3 / +1.2 %).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property
from math import comb, perm

import numpy as np

from .errors import LeadingEdgeError
from .jets import Jet, polyval


@dataclass(frozen=True)
class ConstructionParabola:
    """y = e1 w + e2 w^2 through the origin with slope e1 = tan(beta_c) there."""

    e1: float
    e2: float

    @classmethod
    def through(cls, angle_deg: float, point) -> ConstructionParabola:
        xc, yc = float(point[0]), float(point[1])
        e1 = float(np.tan(np.radians(angle_deg)))
        return cls(e1, (yc - e1 * xc) / xc**2)

    def foot(self, point) -> float:
        """Parameter w of the point of the parabola nearest to `point` (w > 0).

        Stationary distance: 2 e2^2 w^3 + 3 e1 e2 w^2 + (1 + e1^2 - 2 e2 py) w - (px + e1 py) = 0.
        """
        px, py = float(point[0]), float(point[1])
        e1, e2 = self.e1, self.e2
        roots = np.roots([2 * e2**2, 3 * e1 * e2, 1 + e1**2 - 2 * e2 * py, -(px + e1 * py)])
        real = roots[np.abs(roots.imag) < 1e-9 * (1 + np.abs(roots.real))].real
        real = real[real > 0]
        if real.size == 0:
            raise LeadingEdgeError(f"P1 = ({px}, {py}) has no perpendicular foot on the construction parabola")
        distance = np.hypot(px - real, py - (e1 * real + e2 * real**2))
        return float(real[np.argmin(distance)])

    def feet(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """`foot` of a batch of parabolas (e1, e2 arrays (M,)) and points (M, 2) at once: (w (M,),
        whether each has a foot); the cubics' roots as the eigenvalues of their companion matrices,
        laid as numpy.roots lays them, so w is `foot`'s."""
        px, py = points[:, 0], points[:, 1]
        e1, e2 = np.asarray(self.e1, dtype=float), np.asarray(self.e2, dtype=float)
        cubic = np.stack([2 * e2**2, 3 * e1 * e2, 1 + e1**2 - 2 * e2 * py, -(px + e1 * py)], axis=-1)
        if not np.all(cubic[:, [0, -1]] != 0.0):  # a lower degree or a zero root somewhere: one by one
            w, ok = np.ones(px.size), np.ones(px.size, dtype=bool)
            for i in range(px.size):
                try:
                    w[i] = ConstructionParabola(float(e1[i]), float(e2[i])).foot(points[i])
                except LeadingEdgeError:
                    ok[i] = False
            return w, ok
        companion = np.zeros((px.size, 3, 3))
        companion[:, [1, 2], [0, 1]] = 1.0
        companion[:, 0, :] = -cubic[:, 1:] / cubic[:, :1]
        roots = np.linalg.eigvals(companion)
        real = roots.real
        usable = (np.abs(roots.imag) < 1e-9 * (1 + np.abs(real))) & (real > 0)
        distance = np.where(usable, np.hypot(px[:, None] - real, py[:, None] - (e1[:, None] * real + e2[:, None] * real**2)),
                            np.inf)
        ok = np.any(usable, axis=1)
        w = np.take_along_axis(real, np.argmin(distance, axis=1)[:, None], axis=1)[:, 0]
        return np.where(ok, w, 1.0), ok

    def frame(self, w: Jet, side: float) -> tuple[Jet, Jet, Jet, Jet]:
        """Base point (w, p(w)) and unit normal N(w) (above for side = +1) as jets."""
        p = w * self.e1 + w * w * self.e2
        return (w, p) + self.normal(w * (2.0 * self.e2) + self.e1, side)

    @staticmethod
    def normal(slope: Jet, side: float) -> tuple[Jet, Jet]:
        """Unit normal N = side (-p', 1) / sqrt(1 + p'^2) from the slope p'(w) as a jet (`frame`'s)."""
        inverse_norm = (slope * slope + 1.0).power(-0.5)
        return -slope * inverse_norm * side, inverse_norm * side


def spline_distance_jet(parabola: ConstructionParabola, side: float, segment: np.ndarray, w1: float, order: int = 3) -> Jet:
    """Normal distance d(w1 + h) of the first spline segment from the parabola, as a jet in h.

    The spline point Q(t) with foot w satisfies g(t, w) = (Q(t) - F(w)) . F'(w) = 0; t(w) is found
    by Newton's method in jet arithmetic, then
    d = (Q(t(w)) - F(w)) . N(w). segment: coefficients (5, 2) of the segment starting at P1.
    """
    w = Jet.variable(w1, order)
    t = Jet.constant(np.zeros(np.shape(w1)), order)
    dq = segment[..., 1:, :] * np.arange(1, segment.shape[-2])[:, None]
    slope = w * (2.0 * parabola.e2) + parabola.e1
    base_y = w * parabola.e1 + w * w * parabola.e2
    for passes in range(3):  # t(w1) = 0 exactly; each pass doubles the exact orders: 1, 3, 7 >= order
        if passes == 0:  # at t = 0 the polynomials are their constant terms
            q, q_t = ([Jet.constant(a[..., 0, d], order) for d in (0, 1)] for a in (segment, dq))
        else:
            q, q_t = (_xy_polyval(a, t) for a in (segment, dq))
        g = (q[0] - w) + (q[1] - base_y) * slope
        g_t = q_t[0] + q_t[1] * slope
        t = t - g / g_t
    nx, ny = ConstructionParabola.normal(slope, side)  # frame's normal, on the same slope
    q = _xy_polyval(segment, t)
    return (q[0] - w) * nx + (q[1] - base_y) * ny


SERIES_ORDER = 7
"""Powers w^(m/2), m <= SERIES_ORDER, of the nose circle's thickness series (`circle_series`)."""


def circle_series(e1, e2, delta, side: float) -> np.ndarray:
    """Coefficients b_0..b_7 (last axis) of the thickness T_c(w) = sum_m b_m w^(m/2) that lays the circle
    of the nose curvature, radius R = delta^2 / (2 k), k = sqrt(1 + e1^2), centre R (1, e1) / k, along the
    normals of the construction parabola (module text), to O(w^4). With D = B - c, the tangent
    and normal t, N of the parabola and the angle theta from its slope at the origin,
    T_c = -D.N + sqrt(R^2 - (D.t)^2) = -D.N + sqrt(w) sqrt((R + D.t) / w (R - D.t)), where
    (R + D.t) / w = B.t / w + R sin(theta) (sin(theta) / w) / (1 + cos(theta)) is regular at w = 0,
    so the series comes out of jets in u = sqrt(w) at u = 0 (order SERIES_ORDER). Fields broadcast."""
    e1, e2, delta = (np.asarray(v, dtype=float) for v in (e1, e2, delta))
    u = Jet.variable(np.zeros(np.broadcast_shapes(e1.shape, e2.shape, delta.shape)), SERIES_ORDER)
    w = u * u
    k = np.sqrt(1.0 + e1 * e1)
    radius = delta * delta / (2.0 * k)
    q = w * (2.0 * e2) + e1
    g = (q * q + 1.0).power(-0.5)
    along_w = (q * (w * e2 + e1) + 1.0) * g  # B.t / w
    sin_w = g * (2.0 * e2 / k)  # sin(theta) / w
    cos = (q * e1 + 1.0) * g / k
    inner = (along_w + (w * sin_w) * sin_w * (cos + 1.0).power(-1.0) * radius) * ((cos + 1.0) * radius - w * along_w)
    normal = (w * w * g) * (-side * e2) + w * sin_w * (side * radius)  # D.N = B.N - R t0.N: B.N = -side e2 w^2 g,
    # t0.N = -side w sin(theta) / w
    return (u * inner.sqrt() - normal).c


def _series_jet(b: np.ndarray, root: Jet) -> Jet:
    """sum_m b_m w^(m/2) as a jet of root = sqrt(w) (b: coefficients on the last axis, batch axes first)."""
    out = root * 0.0
    for m in range(b.shape[-1] - 1, 0, -1):
        out = (out + b[..., m]) * root
    return out


GATE_POWER = 4
"""n of the circle run's gate g(w) = w^n / (wc^n + w^n) (module text)."""


def _gate_jet(w: Jet, wc) -> Jet:
    """The circle run's gate g(w) = w^n / (wc^n + w^n) as a jet; wc broadcasts against w's value."""
    wn = w.power(float(GATE_POWER))
    return wn * (wn + np.asarray(wc, dtype=float) ** GATE_POWER).power(-1.0)


def _shoulder_jet(w: Jet, w0) -> Jet:
    """w^(5/2) / (w0 + w)^2 as a jet (the shoulder's shape, module text); w0 broadcasts against w's value."""
    return w.sqrt() * w * w * (w + w0).power(-2.0)


def _run_system(w: Jet, root: Jet, d: np.ndarray, target: np.ndarray, series: np.ndarray, circle_width):
    """The P1 system (basis (..., 4, 4), target (..., 4)) of c1..c4 with a circle run (module text):
    T = S + g (T_paper - S), so basis g w^k and target d - S - g (d - target - S), where d - target is
    the paper's thickness less sum c_k w^k (delta sqrt(w) + nu w^(3/2) + the shoulder) as a jet."""
    gate = _gate_jet(w, circle_width)
    nose = _series_jet(series, root)
    basis = np.stack([(gate * w.power(k)).c for k in range(1, 5)], axis=-1)
    return basis, d - nose.c - (gate * (Jet(d - target) - nose)).c


def _xy_polyval(coefficients: np.ndarray, t: Jet) -> tuple[Jet, Jet]:
    """x(t) and y(t) of a polynomial curve of coefficients (..., n, 2) as jets. A batch of jets
    (t of shape (M, K + 1)) takes both components in one Horner pass over a stacked axis (the same
    products and sums per entry); a single jet one by one, since stacking would move its products
    from np.convolve to the batch's sums, which round differently."""
    if t.c.ndim == 1:
        return polyval(coefficients[..., 0], t), polyval(coefficients[..., 1], t)
    xy = polyval(np.swapaxes(coefficients, -1, -2), Jet(t.c[..., None, :])).c
    return Jet(xy[..., 0, :]), Jet(xy[..., 1, :])


def _leibniz(a: np.ndarray, b: np.ndarray, first: int) -> np.ndarray:
    """The Leibniz sums sum_i C(m, i) a_i b_(m-i) (i = 0..m, added in that order) for m = first..K, from the
    derivatives a_0..a_K and b_0..b_K stacked on the first axis (broadcasting): one product per i for
    all m at once, each entry's products and sums those of the sums written out one by one (a factor
    C(m, i) = 1 is left out: 1 a_i is a_i)."""
    order = a.shape[0] - 1
    out = a[0] * b[first:]
    for low, i, binomials in _leibniz_plan(order, first, a.ndim):
        out[low - first:] += (a[i] if binomials is None else binomials * a[i]) * b[low - i:order + 1 - i]
    return out


@cache
def _leibniz_plan(order: int, first: int, ndim: int) -> tuple[tuple[int, int, np.ndarray | None], ...]:
    """(low, i, C(m, i) for m = low..order shaped to broadcast over `ndim` - 1 trailing axes, or None where
    all are 1) of `_leibniz`'s terms i = 1..order, low = max(i, first) (read-only)."""
    plan = []
    for i in range(1, order + 1):
        low = max(i, first)
        binomials = np.array([comb(m, i) for m in range(low, order + 1)], dtype=float).reshape((-1,) + (1,) * (ndim - 1))
        binomials.flags.writeable = False
        plan.append((low, i, None if np.all(binomials == 1.0) else binomials))
    return tuple(plan)


@dataclass(frozen=True)
class LeadingEdgeSide:
    """One side of the leading edge: P(u), u = sqrt(w / w1) in [0, 1], from the origin to P1."""

    parabola: ConstructionParabola
    side: float  # +1 suction (above its construction line), -1 pressure (below)
    delta: float  # root-thickness coefficient delta of sqrt(w) [b^(1/2)]
    c: np.ndarray  # c1..c4 of T(w)
    w1: float  # construction-line parameter of the foot of P1 [b]
    nu: float = 0.0  # coefficient nu of w^(3/2) in T(w) [b^(-1/2)]; 0 the paper's leading edge
    mu: float = 0.0  # the shoulder's change of root thickness mu [b^(1/2)] in mu w^(5/2) / (w0 + w)^2; 0: no term
    w0: float = 1.0  # the shoulder's width w0 [b] (> 0; unused with mu = 0)
    circle_width: float | None = None  # wc [b] of the nose circle's run (module text); None: no run

    @classmethod
    def build(cls, angle_deg: float, construction_point, delta: float, side: float, segment: np.ndarray, name: str,
              nu: float = 0.0, mu: float = 0.0, w0: float = 1.0, circle_width: float | None = None):
        """Construct the side from the first spline segment (coefficients (5, 2), starting at P1);
        nu: the coefficient of w^(3/2) in T(w) (0: the paper's T); mu, w0: the shoulder
        mu w^(5/2) / (w0 + w)^2 (mu = 0: none)."""
        parabola = ConstructionParabola.through(angle_deg, construction_point)
        w1 = parabola.foot(segment[0])
        d = spline_distance_jet(parabola, side, segment, w1).c  # d_m = d^(m)(w1) / m!
        if d[0] <= 0:
            raise LeadingEdgeError(
                f"{name} P1 lies on the wrong side of its construction parabola (signed distance {d[0]:.4g}); "
                f"the {name} leading-edge thickness would be negative"
            )
        w = Jet.variable(w1, 3)
        basis = np.stack([w.power(k).c for k in range(1, 5)], axis=-1)  # rows m, columns c_k
        root = w.sqrt()
        target = d - delta * root.c - nu * (root * w).c
        if mu != 0.0:
            target = target - mu * _shoulder_jet(w, w0).c
        if circle_width is not None:  # T = S + g (T_paper - S): basis g w^k, target d - S - g (T_paper - sum c_k w^k - S)
            basis, target = _run_system(w, root, d, target, circle_series(parabola.e1, parabola.e2, delta, side), circle_width)
        c = np.linalg.solve(basis, target)
        return cls(parabola, side, float(delta), c, w1, float(nu), float(mu), float(w0),
                   None if circle_width is None else float(circle_width))

    @classmethod
    def build_batch(cls, angles_deg: np.ndarray, construction_points: np.ndarray, deltas: np.ndarray, side: float,
                    segments: np.ndarray, nus: np.ndarray | None = None, mus: np.ndarray | None = None,
                    w0s: np.ndarray | None = None, circle_widths: np.ndarray | None = None) -> tuple[LeadingEdgeSide, np.ndarray]:
        """M sides at once, as `build` makes them one by one (angles, deltas, nus, mus, w0s (M,; None: nu
        and mu all 0, w0 all 1),
        points (M, 2), segments (M, 5, 2)): (a batched side whose `derivatives(u)` are (M, ...) and whose fields
        have a trailing unit axis, boolean (M,) whether each has a solution). The jets broadcast
        over the batch, so M sides cost about as much as one; a side without a solution (no
        perpendicular foot, negative thickness) gets NaN coefficients and False."""
        angles, deltas = np.asarray(angles_deg, dtype=float), np.asarray(deltas, dtype=float)
        nus = np.zeros(angles.size) if nus is None else np.asarray(nus, dtype=float)
        points = np.asarray(construction_points, dtype=float)
        e1 = np.tan(np.radians(angles))
        e2 = (points[:, 1] - e1 * points[:, 0]) / points[:, 0] ** 2
        w1, ok = ConstructionParabola(e1, e2).feet(segments[:, 0])
        d = spline_distance_jet(ConstructionParabola(e1, e2), side, segments, w1).c
        ok &= d[:, 0] > 0.0
        w = Jet.variable(w1, 3)
        basis = np.stack([w.power(k).c for k in range(1, 5)], axis=-1)
        root = w.sqrt()
        mus = np.zeros(angles.size) if mus is None else np.asarray(mus, dtype=float)
        w0s = np.ones(angles.size) if w0s is None else np.asarray(w0s, dtype=float)
        target = d - deltas[:, None] * root.c - nus[:, None] * (root * w).c
        if np.any(mus != 0.0):
            target = target - mus[:, None] * _shoulder_jet(w, w0s).c
        runs = None if circle_widths is None else np.asarray(circle_widths, dtype=float)  # None entries: NaN
        if runs is not None and np.all(np.isnan(runs)):
            runs = None
        if runs is not None:
            if np.any(np.isnan(runs)):
                raise ValueError("build_batch: every side of a batch has a circle run, or none has")
            basis, target = _run_system(w, root, d, target, circle_series(e1, e2, deltas, side), runs)
        c = np.linalg.solve(basis, target[..., None])[..., 0]
        c[~ok] = np.nan
        column = (slice(None), None)
        return cls(ConstructionParabola(e1[column], e2[column]), side, deltas[column], c[:, None, :],
                   w1[column], nus[column], mus[column], w0s[column], None if runs is None else runs[column]), ok

    def thickness(self, w) -> np.ndarray:
        """T(w) [b]."""
        w = np.asarray(w, dtype=float)
        shoulder = self.mu * w**2.5 / (self.w0 + w) ** 2 if self._shoulder else 0.0
        paper = (self.delta * np.sqrt(w) + self.nu * w**1.5 + shoulder
                 + sum(ck * w ** (k + 1) for k, ck in enumerate(self.c)))
        if self.circle_width is None:
            return paper
        nose = sum(b * w ** (m / 2) for m, b in enumerate(np.moveaxis(self._nose_series, -1, 0)))
        return nose + w**GATE_POWER / (self.circle_width**GATE_POWER + w**GATE_POWER) * (paper - nose)

    def derivatives(self, u, order: int = 3) -> list[np.ndarray]:
        """Position and u-derivatives up to `order` (<= 3), each (..., 2), in closed form.

        With w = w1 u^2 the thickness T = delta sqrt(w1) u + nu w1^(3/2) u^3 + sum_k c_k w1^k u^(2k), the base
        point B = (w, e1 w + e2 w^2) and the slope q = p'(w) = e1 + 2 e2 w1 u^2 are polynomials
        in u; the normal is N = side (-q, 1) g with g = h^(-1/2), h = 1 + q^2, whose u-derivatives
        are g1 = -h1/2 h^(-3/2), g2 = 3/4 h1^2 h^(-5/2) - h2/2 h^(-3/2) and
        g3 = -15/8 h1^3 h^(-7/2) + 9/4 h1 h2 h^(-5/2) - h3/2 h^(-3/2) (hk, gk the k-th
        derivatives); then P^(m) = B^(m) + sum_i C(m, i) T^(i) N^(m-i) (Leibniz). The fields may
        carry a batch axis (build_batch): the result is then (M, ...) for u (...).
        """
        u = np.asarray(u, dtype=float)
        coefficients = self._u_coefficients[:, :, : order + 1]  # (power, polynomial, derivative, *batch)
        batch = coefficients.shape[3:]
        coefficients = coefficients.reshape(coefficients.shape[:3] + (1,) * max(0, u.ndim - len(batch)) + batch)
        value = coefficients[-1] + 0.0 * u  # Horner's rule for all of them at once (in place: value is new)
        for a in coefficients[-2::-1]:
            value *= u
            value += a
        t, q = value[0], value[3]  # value[1:3]: the base point (x, y), derivative, ...
        if self._shoulder:
            t = t + self._shoulder_u(u, order)
        if self.circle_width is not None:
            t = self._run_u(u, t)
        r = (1.0 + q[0] ** 2) ** -0.5
        g = np.empty(q.shape)
        g[0] = r
        if order >= 1:
            h = _leibniz(q, q, 1)  # h_m, m >= 1, of h = 1 + q^2
            r3 = r**3
            g[1] = -0.5 * h[0] * r3
        if order >= 2:
            r5 = r**5
            g[2] = 0.75 * h[0] ** 2 * r5 - 0.5 * h[1] * r3
        if order >= 3:
            g[3] = -1.875 * h[0] ** 3 * r**7 + 2.25 * h[0] * h[1] * r5 - 0.5 * h[2] * r3
        normal = np.empty(q.shape + (2,))  # (derivative, ..., (x, y))
        normal[..., 0] = -self.side * _leibniz(q, g, 0)
        normal[..., 1] = self.side * g
        return list(np.moveaxis(value[1:3], 0, -1) + _leibniz(t[..., None], normal, 0))

    @cached_property
    def _shoulder(self) -> bool:
        """Whether the side has a shoulder (mu != 0; any of a batch)."""
        return bool(np.any(self.mu != 0.0))

    def _shoulder_u(self, u: np.ndarray, order: int) -> np.ndarray:
        """The shoulder mu sqrt(w1) f(u) and its u-derivatives up to `order` (module text),
        (derivative, ...) as `derivatives`' thickness."""
        s = self.w0 / self.w1 + u * u
        u2 = u * u
        a = [u2 * u2 * u, 5.0 * u2 * u2, 20.0 * u2 * u, 60.0 * u2]
        b = [s**-2, -4.0 * u * s**-3, -4.0 * s**-3 + 24.0 * u2 * s**-4, 72.0 * u * s**-4 - 192.0 * u2 * u * s**-5]
        scale = self.mu * np.sqrt(self.w1)
        return np.stack([scale * sum(comb(m, i) * a[i] * b[m - i] for i in range(m + 1)) for m in range(order + 1)])

    def _run_u(self, u: np.ndarray, t: np.ndarray) -> np.ndarray:
        """The thickness S + g (t - S) of a circle run and its u-derivatives (Leibniz), from those of
        the paper's thickness t (derivative, ...); S = sum_m b_m w1^(m/2) u^m, g = u^(2n) / (a^n + u^(2n)),
        a = wc / w1, whose derivatives are those of A / s with A = u^(2n), s = a^n + A."""
        n, order = GATE_POWER, t.shape[0] - 1
        b = np.moveaxis(self._nose_series, -1, 0)
        nose = [sum(b[p] * self.w1 ** (p / 2) * perm(p, m) * u ** max(p - m, 0) for p in range(m, SERIES_ORDER + 1))
                for m in range(order + 1)]
        a = [perm(2 * n, m) * u ** (2 * n - m) for m in range(4)]
        s = (self.circle_width / self.w1) ** n + a[0]
        r = [1.0 / s, -a[1] / s**2, 2.0 * a[1] ** 2 / s**3 - a[2] / s**2,
             -6.0 * a[1] ** 3 / s**4 + 6.0 * a[1] * a[2] / s**3 - a[3] / s**2][: order + 1]
        gate = [sum(comb(m, i) * a[i] * r[m - i] for i in range(m + 1)) for m in range(order + 1)]
        rest = [t[m] - nose[m] for m in range(order + 1)]
        return np.stack([nose[m] + sum(comb(m, i) * gate[i] * rest[m - i] for i in range(m + 1)) for m in range(order + 1)])

    @cached_property
    def _nose_series(self) -> np.ndarray:
        """b_0..b_SERIES_ORDER of the nose circle's thickness (`circle_series`; used with a circle run)."""
        return circle_series(self.parabola.e1, self.parabola.e2, self.delta, self.side)

    @cached_property
    def _u_coefficients(self) -> np.ndarray:
        """Coefficients a_i in u of T, B_x, B_y and q (see `derivatives`) and of their first three
        u-derivatives, (9 powers i, 4 polynomials, 4 derivatives, *batch), computed once per side.
        The lower degrees are padded with zeros at the top, which leaves Horner's sums bit for bit
        as they are without them (0 u + 0 stays +0, and +0 u + a_n is a_n + 0 u)."""
        e1, e2, w1 = self.parabola.e1, self.parabola.e2, self.w1
        c = np.asarray(self.c, dtype=float)
        zero = np.zeros(np.shape(w1))
        powers = 9
        out = np.zeros((powers, 4, 4) + zero.shape)
        value = out[:, :, 0]  # (power, polynomial, *batch): T, B_x, B_y, q; scalars, or arrays of the batch's shape
        value[1, 0] = self.delta * np.sqrt(w1)  # T = delta sqrt(w1) u + nu w1^(3/2) u^3 + sum_k c_k w1^k u^(2k)
        for k in range(4):
            value[2 * k + 2, 0] = c[..., k] * w1 ** (k + 1)
        value[3, 0] = self.nu * w1**1.5 + zero
        value[2, 1] = w1  # B_x = w1 u^2
        value[2, 2], value[4, 2] = e1 * w1, e2 * w1**2  # B_y = e1 w1 u^2 + e2 w1^2 u^4
        value[0, 3], value[2, 3] = e1, 2.0 * e2 * w1  # q = e1 + 2 e2 w1 u^2
        factors = np.arange(1, powers).reshape((powers - 1, 1) + (1,) * zero.ndim)
        for m in range(1, 4):  # a_(i-1) of the derivative = i a_i, as the one-by-one lists have it
            out[: powers - 1, :, m] = factors * out[1:, :, m - 1]
        out.flags.writeable = False
        return out

    @property
    def nose_radius(self) -> float:
        """Radius of curvature at the origin, delta^2 / (2 sqrt(1 + e1^2)) [b]."""
        return self.delta**2 / (2.0 * np.sqrt(1.0 + self.parabola.e1**2))
