"""The blade section: what every blade of a cascade offers, designed or read from coordinates.

A section is the blade in the cascade frame (x axial, flow left to right, y tangential) with
its two surfaces, each traversed from the leading edge to the trailing edge, the pitch S (the
blade above is this one translated by (0, S)), the flow angles and the throat. Designed blades
(:class:`bladegen.blade.SplineBlade`) and blades read from coordinate files
(:class:`bladegen.coordinate_blade.CoordinateBlade`) both implement it, and everything
downstream (analysis, plots, points, meshes, solvers) reads only this interface.

Turning: the flow turns clockwise when the exit angle is below the inlet angle (every turbine
of the paper); the suction surface is then the upper one, and the pressure surface facing it
across the passage belongs to the neighbour at (0, +S). Counter-clockwise turning mirrors that:
the facing neighbour is at (0, -S). With no turning (a symmetric blade in axial flow) the upper
surface is named the suction surface, as for clockwise turning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .bspline import BSplineCurve, ProfileCurve
from .surface import BladeSurface


@dataclass(frozen=True)
class Throat:
    """The throat: the shortest distance o from the facing neighbour's pressure-side trailing
    edge (the circle centre) to the suction surface."""

    centre: np.ndarray
    """Facing neighbour's pressure-side trailing edge P_TE,p + (0, +-S) [b]."""
    radius: float
    """Throat o [b]: the designed diameter, or the measured one of a coordinate blade."""
    node_index: int | None = None
    """0-based suction node placed on the circle (designed blades), None if none."""
    point: np.ndarray | None = None
    """The placed node, or the measured nearest suction point [b]."""
    guess: np.ndarray | None = None
    """The node as given in the case (the starting guess of the placement) [b]."""
    measured: bool = False
    """True when ``radius`` is measured from the blade (coordinate files), not a design input."""

    @property
    def moved_by(self) -> float | None:
        """Distance of the solved throat node from the case's starting guess [b]."""
        if self.point is None or self.guess is None:
            return None
        return float(np.linalg.norm(self.point - self.guess))


class BladeSection:
    """The interface of a blade section (see the module docstring).

    Subclasses provide the attributes ``name``, ``suction``, ``pressure`` (BladeSurface),
    ``pitch`` (S > 0), ``inlet_angle``, ``exit_angle`` [deg], ``throat`` (Throat), ``kind``
    ("spline" or "coordinates"), ``stagger`` (lambda [deg] of a designed blade, else None) and
    ``closure`` (the bladegen.closure.Closure that closes a rounded trailing edge, else None) and
    ``closure_automatic``.

    What differs between the kinds for their geometry report (bladegen.analysis) is the
    subclass's to say: ``curvature_checked``, ``flow_width_samples``, ``surface_details`` and
    ``report_details``; nothing downstream branches on ``kind``, which only names the kind.
    """

    name: str
    suction: BladeSurface
    pressure: BladeSurface
    pitch: float
    inlet_angle: float
    exit_angle: float
    throat: Throat
    kind: str
    stagger: float | None
    closure: object | None
    closure_automatic: bool = False
    """True when ``closure`` is the default one, not the case's choice (coordinate blades)."""
    curvature_checked: ClassVar[bool]
    """True when the surfaces' curvature is smooth by construction, so the paper's curvature and
    leading-edge thickness rules apply; False when it is only as smooth as input points."""
    flow_width_samples: ClassVar[int]
    """Pressure-surface points of the flow-width check, and suction points per surface part."""

    def surface_details(self, surface: BladeSurface) -> dict:
        """The figures of ``surface``'s report that only this kind of section has."""
        raise NotImplementedError

    def report_details(self, surfaces: Mapping):
        """The figures of the geometry report that only this kind of section has (its provenance,
        for instance; bladegen.geometry_report.DesignFigures or FileFigures), given its surface
        reports {name: bladegen.geometry_report.SurfaceReport}."""
        raise NotImplementedError

    def surfaces(self) -> tuple[BladeSurface, BladeSurface]:
        return self.suction, self.pressure

    def checked_surfaces(self) -> tuple[BladeSurface, BladeSurface]:
        """(suction, pressure) as designed, which the paper's curvature checks and the trailing-edge
        angles read: the surfaces themselves, unless the flow sees a closure of a designed trailing edge."""
        return self.surfaces()

    def cad_curves(self) -> list[ProfileCurve]:
        """The closed profile as B-spline curves: the suction surface's (leading edge to trailing
        edge), the trailing edge as designed (a straight line where the two surfaces end apart,
        none at a wedge) and the pressure surface's (each LE -> TE; bladegen.bspline)."""
        te_s, te_p = self.trailing_edge(self.suction), self.trailing_edge(self.pressure)
        closure = []
        if np.linalg.norm(te_s - te_p) > 1e-12 * self.axial_chord:
            line = BSplineCurve(1, np.array([0.0, 1.0]), np.array([2, 2]), np.vstack([te_s, te_p]))
            closure = [ProfileCurve("trailing_edge", line, True)]
        return self.suction.cad_curves() + closure + self.pressure.cad_curves()

    @property
    def rounded_trailing_edge(self) -> bool:
        """True when the trailing edge is a rounding with no Kutta point for inviscid flow."""
        return False

    @property
    def turning(self) -> str:
        """"clockwise" (exit angle below the inlet angle), "counter-clockwise" or "none"."""
        if self.exit_angle == self.inlet_angle:
            return "none"
        return "clockwise" if self.exit_angle < self.inlet_angle else "counter-clockwise"

    @property
    def suction_is_upper(self) -> bool:
        """True unless the flow turns counter-clockwise."""
        return self.turning != "counter-clockwise"

    @property
    def neighbour_shift(self) -> float:
        """y offset of the neighbour whose pressure surface faces this suction surface: +S when the
        suction surface is the upper one, -S otherwise [b]."""
        return self.pitch if self.suction_is_upper else -self.pitch

    def upper_and_lower(self) -> tuple[BladeSurface, BladeSurface]:
        """(upper, lower) surfaces."""
        return (self.suction, self.pressure) if self.suction_is_upper else (self.pressure, self.suction)

    @property
    def lift_coefficient(self) -> float:
        """Tangential lift coefficient on the axial chord b (the Zweifel coefficient), eq. 2:
        CL = 2 (S/b) cos^2(alpha2) |tan(alpha1) - tan(alpha2)| [-], with b the axial extent."""
        a1, a2 = math.radians(self.inlet_angle), math.radians(self.exit_angle)
        return 2.0 * self.pitch / self.axial_chord * math.cos(a2) ** 2 * abs(math.tan(a1) - math.tan(a2))

    @property
    def leading_edge(self) -> np.ndarray:
        """The leading-edge point, where both surfaces start [b]."""
        return self.suction.point(np.array([0.0]))[0]

    def trailing_edge(self, surface: BladeSurface) -> np.ndarray:
        """The last point of ``surface`` [b]."""
        return surface.point(np.array([float(surface.parts)]))[0]

    @property
    def axial_chord(self) -> float:
        """Axial extent from the leading edge to the furthest trailing-edge point [b]."""
        ends = max(self.trailing_edge(self.suction)[0], self.trailing_edge(self.pressure)[0])
        return float(ends - self.leading_edge[0])
