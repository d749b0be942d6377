"""Quartic parametric splines with continuous third derivative (the paper's eqs. 9-12).

Through n nodes P1..Pn, segment i (s in [0, 1]) is X_i(s) = a0 + a1 s + a2 s^2 + a3 s^3 + a4 s^4
(the same for Y) with, from the node values x_i and the first and second s-derivatives f_i, s_i,
    a0 = x_i, a1 = f_i, a2 = s_i / 2,
    a3 = 4 (x_{i+1} - x_i) - f_{i+1} - 3 f_i - s_i,
    a4 = 3 (x_i - x_{i+1}) + f_{i+1} + 2 f_i + s_i / 2.
The unknowns f_i, s_i solve the 2n x 2n system of eq. 11 (one matrix for x and y):
    second-derivative continuity, i = 2..n:  6 f_{i-1} + s_{i-1} + 6 f_i - s_i = 12 (x_i - x_{i-1})
    third-derivative continuity, i = 2..n-1: 5 f_{i-1} + s_{i-1} + 6 f_i + s_i + f_{i+1}
                                                  = 4 (x_{i+1} + x_i - 2 x_{i-1})
    boundary conditions (eq. 12): r'(P1) = A1 (cos b1, sin b1), r''(P1) = A1^2 C1 (-sin b1, cos b1),
                                  r'(Pn) = An (cos bn, sin bn),
so the curve leaves P1 at angle b1 with curvature exactly C1 and reaches Pn at angle bn. A1 and An
are the arc lengths of the first and last segments, found by fixed-point iteration.
A rounded trailing edge (bladegen.trailing_edge) asks for the curvature Cn at Pn too. s_n is linear
in An with r'(Pn) = An t_n, so s_n = s_n(An = 0) + An k t_n (k a number of the matrix) and the end
curvature Cn = (t_n x s_n) / An^2 = (t_n x s_n(An = 0)) / An^2: An = sqrt((t_n x s_n(0)) / Cn)
replaces the arc length in the fixed point (matched_end_scale), one closed form per pass; there is
no such An when t_n x s_n(0) and Cn differ in sign.
The matrix depends on n only, so its inverse is cached and a batch of splines is one matmul.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .polycurve import PiecewiseCurve, segment_lengths


@lru_cache(maxsize=32)
def system_matrices(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The eq. 11 matrix M and the solution operators G = M^-1 B, H = M^-1 E.

    Unknowns z = [f_1, s_1, ..., f_n, s_n]; right-hand side B x + E [f_1, s_1, f_n] with x the node
    coordinates and [f_1, s_1, f_n] the boundary values. Returns (M, G (2n, n), H (2n, 3)).
    """
    if n < 2:
        raise ValueError(f"a spline needs at least 2 nodes, got {n}")
    size = 2 * n
    m = np.zeros((size, size))
    b = np.zeros((size, n))
    e = np.zeros((size, 3))
    f = lambda i: 2 * (i - 1)  # column of f_i (1-based node index)
    s = lambda i: 2 * (i - 1) + 1
    row = 0
    m[row, f(1)] = 1.0
    e[row, 0] = 1.0
    row += 1
    m[row, s(1)] = 1.0
    e[row, 1] = 1.0
    row += 1
    for i in range(2, n + 1):
        m[row, [f(i - 1), s(i - 1), f(i), s(i)]] = [6.0, 1.0, 6.0, -1.0]
        b[row, [i - 1, i - 2]] = [12.0, -12.0]
        row += 1
        if i < n:
            m[row, [f(i - 1), s(i - 1), f(i), s(i), f(i + 1)]] = [5.0, 1.0, 6.0, 1.0, 1.0]
            b[row, [i, i - 1, i - 2]] += [4.0, 4.0, -8.0]
            row += 1
    m[row, f(n)] = 1.0
    e[row, 2] = 1.0
    minv = np.linalg.inv(m)
    return m, minv @ b, minv @ e


def node_derivatives(nodes: np.ndarray, d1_start: np.ndarray, d2_start: np.ndarray, d1_end: np.ndarray):
    """First and second s-derivatives (f, s) at the nodes, each (..., n, 2), from eq. 11."""
    n = nodes.shape[-2]
    _, g, h = system_matrices(n)
    shape = d1_start.shape if d1_start.shape == d2_start.shape == d1_end.shape else \
        np.broadcast_shapes(d1_start.shape, d2_start.shape, d1_end.shape)
    bc = np.empty(shape[:-1] + (3, 2))  # (..., 3, 2), stacked
    bc[..., 0, :], bc[..., 1, :], bc[..., 2, :] = d1_start, d2_start, d1_end
    z = g @ nodes + h @ bc
    return z[..., 0::2, :], z[..., 1::2, :]


def segment_coefficients(nodes: np.ndarray, f: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Polynomial coefficients a[..., i, k, d] of the n-1 segments (eq. 10)."""
    x0, x1 = nodes[..., :-1, :], nodes[..., 1:, :]
    f0, f1, s0 = f[..., :-1, :], f[..., 1:, :], s[..., :-1, :]
    shape = f0.shape if x0.shape == f0.shape == s0.shape else np.broadcast_shapes(x0.shape, f0.shape, s0.shape)
    out = np.empty(shape[:-1] + (5, 2))  # the powers stacked on axis -2, written in place
    half = 0.5 * s0
    out[..., 0, :], out[..., 1, :], out[..., 2, :] = x0, f0, half
    out[..., 3, :] = 4.0 * (x1 - x0) - f1 - 3.0 * f0 - s0
    out[..., 4, :] = 3.0 * (x0 - x1) + f1 + 2.0 * f0 + half
    return out


def unit(angle_deg) -> np.ndarray:
    """Unit vector (cos b, sin b) for angles in degrees, stacked on the last axis."""
    b = np.radians(angle_deg)
    return np.stack([np.cos(b), np.sin(b)], axis=-1)


def end_directions(start_angle, end_angle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The unit tangent and normal at P1 and the unit tangent at Pn, each (..., 2)."""
    t1 = unit(start_angle)
    return t1, np.stack([-t1[..., 1], t1[..., 0]], axis=-1), unit(end_angle)


def boundary_values(start_angle, start_curvature, end_angle, a_start, a_end, directions=None):
    """Eq. 12: r'(P1), r''(P1), r'(Pn) for end-segment lengths a_start, a_end; `directions`: the
    angles' end_directions when known (a fixed-point loop computes them once)."""
    t1, n1, tn = end_directions(start_angle, end_angle) if directions is None else directions
    a_start = np.asarray(a_start, dtype=float)[..., None]
    a_end = np.asarray(a_end, dtype=float)[..., None]
    curvature = np.asarray(start_curvature, dtype=float)[..., None]
    return a_start * t1, a_start**2 * curvature * n1, a_end * tn


class SplineError(ValueError):
    """The end-segment arc lengths A do not settle: no quartic spline with these end conditions."""


@dataclass(frozen=True)
class QuarticFit:
    """A solved quartic spline (or a batch of them)."""

    coefficients: np.ndarray  # a[..., segment, power, xy]
    a_start: np.ndarray  # converged A at P1: arc length of the first segment [b]
    a_end: np.ndarray  # converged A at Pn: arc length of the last segment [b]
    iterations: int  # fixed-point passes taken
    valid: np.ndarray | bool = True  # (...) False where A did not settle (only with raise_on_failure=False)

    def curve(self) -> PiecewiseCurve:
        return PiecewiseCurve(self.coefficients)


def fit_coefficients(nodes, start_angle, start_curvature, end_angle, a_start, a_end, directions=None) -> np.ndarray:
    """Segment coefficients for given end-segment lengths (one linear solve, no iteration)."""
    d1s, d2s, d1e = boundary_values(start_angle, start_curvature, end_angle, a_start, a_end, directions)
    f, s = node_derivatives(nodes, d1s, d2s, d1e)
    return segment_coefficients(nodes, f, s)


def matched_end_scale(nodes, start_angle, start_curvature, end_angle, a_start, end_curvature,
                      directions=None) -> np.ndarray:
    """An with curvature Cn at Pn (module text): sqrt((t_n x s_n(An = 0)) / Cn), NaN where none exists;
    `directions`: the angles' end_directions when known."""
    directions = end_directions(start_angle, end_angle) if directions is None else directions
    d1s, d2s, d1e = boundary_values(start_angle, start_curvature, end_angle, a_start, np.zeros_like(a_start), directions)
    _, s = node_derivatives(nodes, d1s, d2s, d1e)
    t_n = directions[2]
    cross = t_n[..., 0] * s[..., -1, 1] - t_n[..., 1] * s[..., -1, 0]
    with np.errstate(invalid="ignore"):
        return np.sqrt(cross / np.asarray(end_curvature, dtype=float))


def end_scales(coefficients, nodes, start_angle, start_curvature, end_angle, a_start, end_curvature, directions=None):
    """The next fixed-point pass's (A1, An): the end segments' arc lengths, An matched to the end
    curvature when one is given (None: the paper's arc length); `directions` as matched_end_scale's."""
    new_start = segment_lengths(coefficients[..., 0, :, :])
    if end_curvature is None:
        return new_start, segment_lengths(coefficients[..., -1, :, :])
    return new_start, matched_end_scale(nodes, start_angle, start_curvature, end_angle, new_start, end_curvature,
                                        directions)


def fit_quartic(
    nodes,
    start_angle,
    start_curvature,
    end_angle,
    tolerance: float = 1e-14,
    max_iterations: int = 200,
    raise_on_failure: bool = True,
    end_curvature=None,
) -> QuarticFit:
    """Quartic spline through nodes (..., n, 2) with A = end-segment arc length at both ends.

    Fixed-point iteration A <- length(segment(A)) from the chord lengths, until the change of every
    spline of the batch is below tolerance (relative) or it has diverged (A not finite). Raises
    SplineError if any does not settle; with raise_on_failure=False those are flagged in `valid`.
    With ``end_curvature`` Cn, An is matched to it instead (matched_end_scale).
    """
    nodes = np.asarray(nodes, dtype=float)
    a_start = np.linalg.norm(nodes[..., 1, :] - nodes[..., 0, :], axis=-1)
    a_end = np.linalg.norm(nodes[..., -1, :] - nodes[..., -2, :], axis=-1)
    directions = end_directions(start_angle, end_angle)
    with np.errstate(all="ignore"):  # a diverging set runs to inf / nan and is flagged, not warned about
        for iteration in range(1, max_iterations + 1):  # noqa: B007 - the count is reported after the loop
            coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a_start, a_end, directions)
            new_start, new_end = end_scales(coefficients, nodes, start_angle, start_curvature, end_angle, a_start,
                                            end_curvature, directions)
            change = np.maximum(np.abs(new_start - a_start) / new_start, np.abs(new_end - a_end) / new_end)
            a_start, a_end = new_start, new_end
            settled = change < tolerance
            if (settled | ~np.isfinite(change)).all():
                break
        coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a_start, a_end, directions)
    if raise_on_failure and not np.all(settled):
        finite = np.isfinite(change)
        how = "diverge" if not np.all(finite) else f"still change by {np.max(change):.2e} (relative)"
        raise SplineError(
            f"the end-segment arc lengths A {how} after {iteration} fixed-point passes: no quartic spline "
            f"through these nodes has these end angles and curvature at P1"
        )
    return QuarticFit(coefficients, a_start, a_end, iteration, settled if np.ndim(settled) else bool(settled))
