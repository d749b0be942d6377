"""Foot points and signed normal distances of data points from a blade surface.

The foot of a point d on a surface r(tau) minimises |r(tau) - d|^2; it solves
    g(tau) = (r(tau) - d) . r'(tau) = 0,   g'(tau) = |r'|^2 + (r - d) . r'',
by Newton's method, the parameter clipped to the surface's range [0, parts] (a point beyond an
end has its foot there): from the previous feet, or, if that does not settle, from the nearest
of a set of samples with the steps safeguarded. The signed distance is
    e = sign((d - r) . n) |d - r|,   n = (-t_y, t_x),
with t the unit tangent (LE -> TE), so e is the normal distance at an interior foot and the
distance to the end point at an end; e > 0 to the left of the surface when walking from the
leading edge to the trailing edge (outside the blade on the suction surface, inside it on the
pressure surface).

By the envelope theorem the derivative of the distance with respect to any shape parameter p is
-n . dr/dp at the fixed foot parameter, whatever the parametrisation (at an end foot, -u . dr/dp
with u the unit vector from the end to the point): the least-squares Jacobian needs no
re-projection (bladegen.fit.solve).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bladegen.polycurve import derivative_coefficients
from bladegen.surface import Surface

from .model import SplineCurve

NEWTON_ITERATIONS = 30
PARAMETER_TOLERANCE = 1e-11  # Newton stops when the largest step in tau is below this (round-off: 1e-13)
START_SAMPLES_PER_PART = 64  # samples per surface part for the starting feet
MAX_STEP = 0.25  # largest Newton step in tau (a quarter of a part)
HALVINGS = 20


class ProjectionError(ValueError):
    """Newton's method did not settle on the foot points."""


@dataclass(frozen=True)
class Feet:
    """Foot points of data points on one surface."""

    tau: np.ndarray
    """(N,) surface parameter of each foot."""
    point: np.ndarray
    """(N, 2) the feet [b]."""
    direction: np.ndarray
    """(N, 2) unit vectors u with e = u . (d - r): the normal n = (-t_y, t_x) at an interior
    foot, (d - r) / e at an end; de/dp = -u . dr/dp at the fixed foot parameter."""
    distance: np.ndarray
    """(N,) signed distances e [b]."""


def starting_parameters(surface, points: np.ndarray) -> np.ndarray:
    """Parameter of the nearest of START_SAMPLES_PER_PART samples per part, for each point."""
    tau = surface.sample_parameters(START_SAMPLES_PER_PART)
    samples = surface.point(tau)
    nearest = np.argmin(np.sum((points[:, None, :] - samples[None, :, :]) ** 2, axis=-1), axis=1)
    return tau[nearest]


def project(surface, points: np.ndarray, tau: np.ndarray | None = None) -> Feet:
    """Feet of `points` (N, 2) on `surface`, Newton from `tau`, else (or if that fails) from the
    nearest samples; raises ProjectionError."""
    if tau is not None:
        try:
            return _newton(surface, points, np.array(tau, dtype=float), safeguarded=False)
        except ProjectionError:
            pass
    return _newton(surface, points, starting_parameters(surface, points), safeguarded=True)


class _Evaluator:
    """`derivatives` and `point` of a fitted surface (bladegen.surface.Surface without a trailing-edge
    arc, or bladegen.fit.model.SplineCurve) with the spline's derivative coefficients computed once
    for all the Newton steps: the numbers of the surface's own `derivatives`, bit for bit (the same
    products and Horner steps); any other curve is left to its own methods."""

    def __init__(self, surface):
        self.surface = surface
        fitted = isinstance(surface, Surface) and surface.trailing_edge is None
        self.spline = surface.spline if fitted or isinstance(surface, SplineCurve) else None
        self.leading_edge = surface.leading_edge if fitted else None
        self.start = 1.0 if fitted else 0.0  # tau of the spline's start
        self.coefficients = {}  # {order: (segments, 5 - order, 2)}

    def derivatives(self, tau: np.ndarray, order: int) -> list[np.ndarray]:
        if self.spline is None:
            return self.surface.derivatives(tau, order)
        out = [np.zeros(tau.shape + (2,)) for _ in range(order + 1)]
        on_le = tau < self.start
        if self.leading_edge is not None and np.any(on_le):
            le = self.leading_edge.derivatives(tau[on_le], order)
            for k in range(order + 1):
                out[k][on_le] = le[k]
        on_spline = ~on_le
        if np.any(on_spline):
            j, u = self.spline.locate(tau[on_spline] - self.start)
            for k in range(order + 1):
                if k not in self.coefficients:
                    self.coefficients[k] = derivative_coefficients(self.spline.a, k)
                a = self.coefficients[k][j]
                value = np.zeros(a.shape[:-2] + (2,))
                for power in range(a.shape[-2] - 1, -1, -1):
                    value = value * u[..., None] + a[..., power, :]
                out[k][on_spline] = value
        return out

    def point(self, tau: np.ndarray) -> np.ndarray:
        return self.derivatives(tau, 0)[0]


def _newton(surface, points: np.ndarray, tau: np.ndarray, safeguarded: bool) -> Feet:
    """Newton's method for the feet, each point until its step is below PARAMETER_TOLERANCE;
    `safeguarded` halves a step (up to HALVINGS times) where it would move a foot farther from
    its point."""
    end = float(surface.parts)
    surface = _Evaluator(surface)
    active = np.arange(tau.size)
    for _ in range(NEWTON_ITERATIONS):
        t, p = tau[active], points[active]
        r, d1, d2 = surface.derivatives(t, 2)
        offset = r - p
        g = np.sum(offset * d1, axis=-1)
        dg = np.sum(d1 * d1, axis=-1) + np.sum(offset * d2, axis=-1)
        step = -g / np.where(dg > 0.0, dg, np.sum(d1 * d1, axis=-1))  # Gauss-Newton where g' <= 0
        new = np.clip(t + np.clip(step, -MAX_STEP, MAX_STEP), 0.0, end)
        if safeguarded:
            distance2 = np.sum(offset**2, axis=-1)
            for _ in range(HALVINGS):
                worse = np.sum((surface.point(new) - p) ** 2, axis=-1) > distance2
                if not np.any(worse):
                    break
                new = np.where(worse, 0.5 * (t + new), new)
        change = np.abs(new - t)
        tau[active] = new
        active = active[change >= PARAMETER_TOLERANCE]
        if active.size == 0:
            break
    else:
        raise ProjectionError(f"foot points did not settle in {NEWTON_ITERATIONS} Newton steps "
                              f"(last parameter change {np.max(change):.2e})")
    r, d1 = surface.derivatives(tau, 1)
    tangent = d1 / np.linalg.norm(d1, axis=-1, keepdims=True)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=-1)
    offset = points - r
    distance = np.copysign(np.linalg.norm(offset, axis=-1), np.sum(offset * normal, axis=-1))
    at_end = ((tau == 0.0) | (tau == end)) & (distance != 0.0)
    direction = np.where(at_end[:, None], offset / np.where(at_end, distance, 1.0)[:, None], normal)
    return Feet(tau, r, direction, distance)
