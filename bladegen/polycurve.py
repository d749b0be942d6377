"""Piecewise-polynomial parametric curves: evaluation, curvature, slope of curvature, arc length.

A curve of m segments holds coefficients a[..., j, k, d] (segment j, power k of the local
parameter u in [0, 1], coordinate d = x, y): r_j(u) = sum_k a_jk u^k. Leading axes batch many
curves at once (the search routine evaluates thousands together).

Curvature and its slope from parameter derivatives r', r'', r''' (any parametrisation):
    C       = (x' y'' - y' x'') / |r'|^3                      (signed, + counter-clockwise)
    dC/du   = [(x' y''' - y' x''') |r'|^2 - 3 (x' y'' - y' x'') (r' . r'')] / |r'|^5
    dC/ds   = (dC/du) / |r'|,     dC/dx = (dC/du) / x'.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy._core.umath import clip  # the ufunc of np.clip, without its wrappers


def derivative_coefficients(a: np.ndarray, order: int) -> np.ndarray:
    """Coefficients of the order-th derivative in u of polynomials a[..., k, d] (power on axis -2)."""
    degree = a.shape[-2] - 1
    if order > degree:
        return np.zeros(a.shape[:-2] + (1, a.shape[-1]))
    return a[..., order:, :] * _falling(degree, order)


@lru_cache(maxsize=64)
def _falling(degree: int, order: int) -> np.ndarray:
    """The factors k (k - 1) ... (k - order + 1), k = order..degree, of `derivative_coefficients`, (.., 1) (read-only)."""
    k = np.arange(order, degree + 1)
    falling = np.ones(k.shape)
    for i in range(order):
        falling = falling * (k - i)
    falling = falling[:, None]
    falling.flags.writeable = False
    return falling


def evaluate(a: np.ndarray, u: np.ndarray, order: int = 0) -> np.ndarray:
    """order-th u-derivative of the polynomials a[..., k, d] at u (broadcast against a[..., 0, 0])."""
    da = a if order == 0 else derivative_coefficients(a, order)  # order 0: a itself (its factors are 1)
    u = np.asarray(u, dtype=float)
    shape = u.shape if da.shape[:-2] == u.shape else np.broadcast_shapes(da.shape[:-2], u.shape)
    result = np.zeros(shape + (da.shape[-1],))
    u = u[..., None]
    for k in range(da.shape[-2] - 1, -1, -1):  # in place: result has the full shape from the start
        result *= u
        result += da[..., k, :]
    return result


def curvature_terms(d1: np.ndarray, d2: np.ndarray, d3: np.ndarray):
    """Signed curvature C, dC/du and speed |r'| from the parameter derivatives (..., 2)."""
    cross12 = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
    cross13 = d1[..., 0] * d3[..., 1] - d1[..., 1] * d3[..., 0]
    speed2 = np.sum(d1 * d1, axis=-1)
    speed = np.sqrt(speed2)
    dot12 = np.sum(d1 * d2, axis=-1)
    curvature = cross12 / (speed2 * speed)
    dcurvature_du = (cross13 * speed2 - 3.0 * cross12 * dot12) / (speed2 * speed2 * speed)
    return curvature, dcurvature_du, speed


@lru_cache(maxsize=8)
def gauss_legendre(points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (x + 1.0), 0.5 * w


@lru_cache(maxsize=8)
def _speed_basis(degree: int, points: int) -> tuple[np.ndarray, np.ndarray]:
    """B[q, k] = k u_q^(k-1) at the Gauss-Legendre nodes u_q on [0, 1], and the weights."""
    x, w = gauss_legendre(points)
    k = np.arange(degree + 1)
    basis = k * x[:, None] ** np.maximum(k - 1, 0)
    return basis, w


def segment_lengths(a: np.ndarray, points: int = 24) -> np.ndarray:
    """Arc length of each polynomial a[..., k, d] over u in [0, 1] by Gauss-Legendre quadrature.

    |r'(u)| is smooth (square root of a positive polynomial), so 24 points give round-off
    accuracy on the blade segments here. r'(u_q) = B @ a with the cached basis B.
    """
    basis, w = _speed_basis(a.shape[-2] - 1, points)
    d1 = basis @ a
    return np.sqrt(d1[..., 0] ** 2 + d1[..., 1] ** 2) @ w


class PiecewiseCurve:
    """A single parametric curve of m polynomial segments, global parameter t in [0, m]."""

    def __init__(self, coefficients: np.ndarray):
        self.a = np.asarray(coefficients, dtype=float)
        if self.a.ndim != 3 or self.a.shape[-1] != 2:
            raise ValueError(f"coefficients must have shape (segments, degree+1, 2), got {self.a.shape}")

    @property
    def segments(self) -> int:
        return self.a.shape[0]

    def locate(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and local parameter u for global parameters t in [0, m]."""
        t = np.asarray(t, dtype=float)
        j = clip(np.floor(t).astype(int), 0, self.segments - 1)
        return j, t - j

    def derivative(self, t, order: int = 0) -> np.ndarray:
        j, u = self.locate(t)
        return evaluate(self.a[j], u, order)

    def point(self, t) -> np.ndarray:
        return self.derivative(t, 0)

    def geometry(self, t) -> dict[str, np.ndarray]:
        """Point, unit tangent, curvature C, dC/ds and dC/dx at global parameters t."""
        j, u = self.locate(t)
        a = self.a[j]
        d1, d2, d3 = (evaluate(a, u, k) for k in (1, 2, 3))
        curvature, dc_du, speed = curvature_terms(d1, d2, d3)
        return {
            "point": evaluate(a, u, 0),
            "tangent": d1 / speed[..., None],
            "curvature": curvature,
            "dcurvature_ds": dc_du / speed,
            "dcurvature_dx": dc_du / d1[..., 0],
        }

    def knot_jumps(self) -> dict[str, np.ndarray]:
        """Jumps at the interior knots of position, first to third u-derivative, C and dC/ds.

        Returned as the right value minus the left value at each interior knot, shape (m-1, ...).
        """
        left, right = self.a[:-1], self.a[1:]
        jumps = {}
        for order, name in enumerate(("position", "d1", "d2", "d3")):
            jumps[name] = evaluate(right, 0.0, order) - evaluate(left, 1.0, order)
        c_left, dc_left, v_left = curvature_terms(*(evaluate(left, 1.0, k) for k in (1, 2, 3)))
        c_right, dc_right, v_right = curvature_terms(*(evaluate(right, 0.0, k) for k in (1, 2, 3)))
        jumps["curvature"] = c_right - c_left
        jumps["dcurvature_ds"] = dc_right / v_right - dc_left / v_left
        return jumps

    def length(self) -> float:
        return float(np.sum(segment_lengths(self.a)))
