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
from numpy._core.umath import clip  # the ufunc of np.clip, without its wrappers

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
    """`derivatives` and `point` of a fitted surface (bladegen.surface.Surface, or
    bladegen.fit.model.SplineCurve) with the spline's derivative coefficients computed once for all
    the Newton steps: the numbers of the surface's own `derivatives`, bit for bit (the same products
    and Horner steps); any other curve is left to its own methods. The spline's orders 0..2 are one
    Horner pass over their coefficients stacked with zeros at the top powers, which leaves every
    entry's sums as they are (0 u + 0 stays 0, and 0 u + a_n is a_n)."""

    def __init__(self, surface):
        self.surface = surface
        fitted = isinstance(surface, Surface)
        self.spline = surface.spline if fitted or isinstance(surface, SplineCurve) else None
        self.leading_edge = surface.leading_edge if fitted else None
        self.trailing_edge = surface.trailing_edge if fitted else None
        self.start = 1.0 if fitted else 0.0  # tau of the spline's start
        self.end = None if self.spline is None else self.start + self.spline.segments  # tau of its end
        self.stacked = {}  # {order: (segments, powers, order + 1, 2)}: orders 0..order, zero-padded at the top

    def _stacked(self, order: int) -> np.ndarray:
        if order not in self.stacked:
            a = self.spline.a
            out = np.zeros(a.shape[:1] + (a.shape[1], order + 1, 2))
            for k in range(order + 1):
                da = derivative_coefficients(a, k)
                out[:, :da.shape[1], k] = da
            self.stacked[order] = out
        return self.stacked[order]

    def _on_spline(self, tau: np.ndarray, order: int) -> np.ndarray:
        """The spline's orders 0..order at surface parameters tau (all on the spline): (order + 1, N, 2)."""
        j, u = self.spline.locate(tau - self.start)
        a = self._stacked(order)[j]  # (N, powers, order + 1, 2)
        u = u[:, None, None]
        value = a[:, -1] * u + a[:, -2]
        for power in range(a.shape[1] - 3, -1, -1):  # in place: value is new
            value *= u
            value += a[:, power]
        return value.transpose(1, 0, 2)

    def derivatives(self, tau: np.ndarray, order: int) -> list[np.ndarray]:
        if self.spline is None:
            return self.surface.derivatives(tau, order)
        on_le = tau < self.start if self.leading_edge is not None else None
        on_te = tau > self.end if self.trailing_edge is not None else None
        ends = [(part, mask) for part, mask in ((self.leading_edge, on_le), (self.trailing_edge, on_te))
                if mask is not None and mask.any()]
        if not ends:
            return list(self._on_spline(tau, order))
        out = np.zeros((order + 1,) + tau.shape + (2,))
        on_spline = np.ones(tau.shape, dtype=bool)
        for part, mask in ends:
            values = part.derivatives(tau[mask] - (0.0 if part is self.leading_edge else self.end), order)
            for k in range(order + 1):
                out[k][mask] = values[k]
            on_spline &= ~mask
        if on_spline.any():
            out[:, on_spline] = self._on_spline(tau[on_spline], order)
        return list(out)

    def point(self, tau: np.ndarray) -> np.ndarray:
        return self.derivatives(tau, 0)[0]


def _newton(surface, points: np.ndarray, tau: np.ndarray, safeguarded: bool) -> Feet:
    """Newton's method for the feet, each point until its step is below PARAMETER_TOLERANCE;
    `safeguarded` halves a step (up to HALVINGS times) where it would move a foot farther from
    its point. A foot whose last step left its parameter exactly where it was keeps the point and
    tangent of that step (the same numbers a new evaluation there gives); the others are evaluated
    once more at the end."""
    end = float(surface.parts)
    surface = _Evaluator(surface)
    active = np.arange(tau.size)
    at_tau = np.empty((2, tau.size, 2))  # r and r' of each foot's last step, at its parameter before it
    unmoved = np.zeros(tau.size, dtype=bool)  # whether that step left the parameter as it was
    for _ in range(NEWTON_ITERATIONS):
        t, p = tau[active], points[active]
        r, d1, d2 = surface.derivatives(t, 2)
        at_tau[0, active], at_tau[1, active] = r, d1
        offset = r - p
        g = np.add.reduce(offset * d1, axis=-1)  # np.sum's own sums
        speed2 = np.add.reduce(d1 * d1, axis=-1)
        dg = speed2 + np.add.reduce(offset * d2, axis=-1)
        step = -g / np.where(dg > 0.0, dg, speed2)  # Gauss-Newton where g' <= 0
        new = clip(t + clip(step, -MAX_STEP, MAX_STEP), 0.0, end)
        if safeguarded:
            distance2 = np.sum(offset**2, axis=-1)
            trial = np.arange(t.size)  # the steps still to check: those halved last time
            for _ in range(HALVINGS):
                worse = trial[np.sum((surface.point(new[trial]) - p[trial]) ** 2, axis=-1) > distance2[trial]]
                if worse.size == 0:
                    break
                new[worse] = 0.5 * (t[worse] + new[worse])
                trial = worse
        change = np.abs(new - t)
        tau[active] = new
        unmoved[active] = change == 0.0
        active = active[change >= PARAMETER_TOLERANCE]
        if active.size == 0:
            break
    else:
        raise ProjectionError(f"foot points did not settle in {NEWTON_ITERATIONS} Newton steps "
                              f"(last parameter change {np.max(change):.2e})")
    moved = np.nonzero(~unmoved)[0]
    if moved.size:
        at_tau[0, moved], at_tau[1, moved] = surface.derivatives(tau[moved], 1)
    r, d1 = at_tau
    tangent = d1 / np.linalg.norm(d1, axis=-1, keepdims=True)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=-1)
    offset = points - r
    distance = np.copysign(np.linalg.norm(offset, axis=-1), np.sum(offset * normal, axis=-1))
    at_end = ((tau == 0.0) | (tau == end)) & (distance != 0.0)
    direction = np.where(at_end[:, None], offset / np.where(at_end, distance, 1.0)[:, None], normal)
    return Feet(tau, r, direction, distance)
