"""Blade surfaces from the leading edge to the trailing edge: the common base and the designed one.

A designed surface is the leading-edge curve (parameter u in [0, 1], origin to P1) followed by the
quartic spline segments P1..Pn. Its global parameter tau runs over [0, 1 + m] for m segments:
tau in [0, 1) is the leading edge, tau in [1 + j, 2 + j] spline segment j. A rounded trailing edge
(bladegen.trailing_edge) adds one part, tau in (1 + m, 2 + m]: the surface's half of the arc, from
the join Pn to the tip. Geometric quantities
(curvature, slope of curvature) do not depend on the parametrisation.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from .roots import bracketed_root

from .angles import direction_deg
from .bspline import (
    LEADING_EDGE_TOLERANCE,
    MIN_PIECES,
    ProfileCurve,
    from_pieces,
    hermite_fit,
)
from .leading_edge import LeadingEdgeSide
from .trailing_edge import TrailingEdgeArc
from .polycurve import PiecewiseCurve, curvature_terms, evaluate, gauss_legendre

CUMULATIVE_POINTS = 4
"""Gauss-Legendre points per interval of `cumulative_arc_length`."""


class BladeSurface:
    """What every blade surface offers, designed or interpolated from coordinates.

    A subclass gives ``name`` ("suction" or "pressure"), ``parts`` (its parameter runs over
    [0, parts], leading edge to trailing edge), ``derivatives(tau, order)`` (position and
    tau-derivatives, each (..., 2)) and two parameters: ``checked_from``, where the paper's
    curvature checks start (P1 on a designed surface), and ``nose_end``, where the leading-edge
    nose ends for the plots' scales. Everything else is computed here from those.
    """

    name: str
    checked_from: float
    nose_end: float

    @property
    def parts(self) -> int:
        raise NotImplementedError

    def derivatives(self, tau, order: int = 3) -> list[np.ndarray]:
        raise NotImplementedError

    @property
    def spline_nodes(self) -> np.ndarray | None:
        """The quartic-spline nodes P1..Pn of a designed surface [b]; None otherwise."""
        return None

    def cad_curves(self) -> list[ProfileCurve]:
        """The surface as B-spline curves, leading edge to trailing edge (bladegen.bspline)."""
        raise NotImplementedError

    def geometry(self, tau) -> dict[str, np.ndarray]:
        """Point, unit tangent, curvature C [1/b], dC/ds [1/b^2] and dC/dx [1/b^2] at tau."""
        d0, d1, d2, d3 = self.derivatives(tau, 3)
        curvature, dc_dtau, speed = curvature_terms(d1, d2, d3)
        with np.errstate(divide="ignore", invalid="ignore"):  # dC/dx is infinite where x' = 0 (the nose)
            dc_dx = dc_dtau / d1[..., 0]
        return {
            "point": d0,
            "tangent": d1 / speed[..., None],
            "curvature": curvature,
            "dcurvature_ds": dc_dtau / speed,
            "dcurvature_dx": dc_dx,
        }

    def point(self, tau) -> np.ndarray:
        return self.derivatives(tau, 0)[0]

    @property
    def checked_to(self) -> float:
        """Where the paper's curvature checks end and the trailing-edge angle is taken: the trailing
        edge, or the join with a designed rounded trailing edge (its arc is a given shape)."""
        return float(self.parts)

    def end_angle_deg(self) -> float:
        """Direction of the surface tangent at the trailing edge (at ``checked_to``), travelling LE -> TE [deg]."""
        return float(direction_deg(self.geometry(np.array([self.checked_to]))["tangent"][0]))

    def nearest_parameter(self, point, samples: int = 4000) -> float:
        """Parameter of the surface point nearest to ``point``: the best of ``samples`` uniform
        parameters, refined by Brent's method on (r(tau) - point) . t(tau) = 0 when bracketed."""
        point = np.asarray(point, dtype=float)
        tau = np.linspace(0.0, self.parts, samples)
        i = int(np.argmin(np.linalg.norm(self.point(tau) - point, axis=-1)))
        lo, hi = tau[max(i - 1, 0)], tau[min(i + 1, tau.size - 1)]

        def slope(t):
            g = self.geometry(np.array([t]))
            return float(np.dot(g["point"][0] - point, g["tangent"][0]))

        return float(bracketed_root(slope, lo, hi, xtol=1e-14)) if slope(lo) * slope(hi) < 0 else float(tau[i])

    def speed_integral(self, start, stop, points: int = 24) -> np.ndarray:
        """Arc length between parameters start <= stop lying in the same part."""
        x, w = gauss_legendre(points)
        start = np.asarray(start, dtype=float)
        span = np.asarray(stop, dtype=float) - start
        tau = start[..., None] + span[..., None] * x
        speed = np.linalg.norm(self.derivatives(tau, 1)[1], axis=-1)
        return np.sum(speed * w, axis=-1) * span

    def part_lengths(self) -> np.ndarray:
        starts = np.arange(self.parts, dtype=float)
        return self.speed_integral(starts, starts + 1.0)

    @cached_property
    def part_starts(self) -> np.ndarray:
        """Arc length at the start of each part, and the whole length last [b] (computed once)."""
        return np.concatenate([[0.0], np.cumsum(self.part_lengths())])

    def arc_length(self, tau) -> np.ndarray:
        """Arc length s from the leading edge to parameter tau [b]."""
        tau = np.asarray(tau, dtype=float)
        part = np.clip(np.floor(tau).astype(int), 0, self.parts - 1)
        return self.part_starts[part] + self.speed_integral(part.astype(float), tau)

    def cumulative_arc_length(self, tau, points: int = CUMULATIVE_POINTS) -> np.ndarray:
        """Arc length s(tau) at ascending parameters tau >= 0 [b], by `points`-point Gauss-Legendre
        quadrature between consecutive parameters (and the knots among them, so each interval lies
        in one part). On dense samples each interval is short, so few points are exact to
        round-off: the same s as `arc_length` to about 1e-12, at a fraction of the cost."""
        tau = np.asarray(tau, dtype=float)
        knots = np.arange(1.0, self.parts + 1.0)
        grid = np.union1d(np.concatenate([[0.0], tau]), knots[knots < tau[-1]])
        lengths = self.speed_integral(grid[:-1], grid[1:], points)
        return np.concatenate([[0.0], np.cumsum(lengths)])[np.searchsorted(grid, tau)]

    @property
    def length(self) -> float:
        return float(self.part_starts[-1])

    def sample_parameters(self, per_part: int = 200) -> np.ndarray:
        """Parameters uniformly spaced within each part, including all knots, LE to TE."""
        u = np.linspace(0.0, 1.0, per_part + 1)[:-1]
        tau = (np.arange(self.parts)[:, None] + u[None, :]).ravel()
        return np.append(tau, float(self.parts))


@dataclass(frozen=True)
class Surface(BladeSurface):
    """A designed surface: the leading-edge curve (tau in [0, 1)) and the quartic spline P1..Pn."""

    name: str  # "suction" or "pressure"
    nodes: np.ndarray  # spline nodes P1..Pn as used (throat node placed) [b]
    spline: PiecewiseCurve  # quartic segments P1..Pn
    leading_edge: LeadingEdgeSide  # origin to P1
    a_start: float  # end-segment arc length A at P1 [b]
    a_end: float  # end-segment arc length A at Pn [b]
    checked_from: float = 1.0  # the paper's curvature checks run from P1
    nose_end: float = 1.0
    trailing_edge: TrailingEdgeArc | None = None  # the half arc of a rounded trailing edge; None: a wedge

    @property
    def parts(self) -> int:
        """Number of parameter units: the leading edge, the spline segments and a rounded trailing edge's arc."""
        return 1 + self.spline.segments + (self.trailing_edge is not None)

    @property
    def spline_nodes(self) -> np.ndarray:
        return self.nodes

    @property
    def checked_to(self) -> float:
        """Pn, the spline's end: the trailing edge, or the join with a rounded trailing edge's arc."""
        return 1.0 + self.spline.segments

    def cad_curves(self) -> list[ProfileCurve]:
        """The leading edge as a C3 degree-7 B-spline fit in u = tau in [0, 1] (it is not rational,
        see bladegen.bspline), then the quartic segments exactly: one degree-4 B-spline in tau in
        [1, parts] with simple knots at the nodes (the spline is C3); with a curvature ramp to the arc
        (bladegen.trailing_edge.CurvatureRamp, G2 but not C1 in tau at its start) one degree-5 B-spline with
        knots of multiplicity 5, every piece exact."""
        fit = hermite_fit(self.leading_edge.derivatives, np.linspace(0.0, 1.0, MIN_PIECES + 1), LEADING_EDGE_TOLERANCE)
        spline, _ = from_pieces(np.arange(1.0, self.spline.segments + 2.0), self.spline.a,
                                3 if self.spline.a.shape[1] == 5 else 0)  # degree 5: a curvature ramp
        curves = [ProfileCurve(f"{self.name}_leading_edge", fit.curve, False, fit.max_deviation),
                  ProfileCurve(self.name, spline, True)]
        if self.trailing_edge is not None:  # the arc, fitted like the leading edge (C3 Hermite pieces)
            arc = hermite_fit(self.trailing_edge.derivatives, np.linspace(0.0, 1.0, MIN_PIECES + 1),
                              LEADING_EDGE_TOLERANCE)
            curves.append(ProfileCurve(f"{self.name}_trailing_edge", arc.curve, False, arc.max_deviation))
        return curves

    def derivatives(self, tau, order: int = 3) -> list[np.ndarray]:
        """Position and tau-derivatives up to `order`, each (..., 2)."""
        tau = np.asarray(tau, dtype=float)
        on_le = tau < 1.0
        spline_end = 1.0 + self.spline.segments
        on_te = tau > spline_end if self.trailing_edge is not None else np.zeros(tau.shape, dtype=bool)
        on_spline = ~on_le & ~on_te
        out = [np.zeros(tau.shape + (2,)) for _ in range(order + 1)]
        if np.any(on_le):
            le = self.leading_edge.derivatives(tau[on_le], order)
            for k in range(order + 1):
                out[k][on_le] = le[k]
        if np.any(on_spline):
            j, u = self.spline.locate(tau[on_spline] - 1.0)
            a = self.spline.a[j]
            for k in range(order + 1):
                out[k][on_spline] = evaluate(a, u, k)
        if np.any(on_te):
            te = self.trailing_edge.derivatives(tau[on_te] - spline_end, order)
            for k in range(order + 1):
                out[k][on_te] = te[k]
        return out
