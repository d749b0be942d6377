"""The blade part of a case, validated: a tagged union of the two blade sources.

- :class:`SplineBladeSpec`: the blade is designed from the quartic-spline parameters of
  Korakianitis & Pantazopoulos (1993, Table 1): cascade, leading edge, both surfaces and the
  optional search grids;
- :class:`CoordinateBladeSpec`: the blade is read from a coordinate file, the cascade gives the
  inlet angle, the pitch and optionally the exit angle.

``BladeSpec`` is either; :func:`bladegen.section_builder.build_section` is the one place that turns it
into a blade section. Lengths are in axial chords b; angles in degrees from the x axis,
counter-clockwise positive, normalised to (-180, 180] (:mod:`bladegen.angles`). Nothing is
computed here; :mod:`bladegen.parse` reads and validates the TOML tables into these types.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

SURFACES = ("suction", "pressure")
DEFAULT_KEEP = 10
"""Default number of best parameter sets a search reports."""


# --------------------------------------------------------------------------- validated case


@dataclass(frozen=True)
class Cascade:
    """Cascade parameters of a designed blade (paper eq. 2)."""

    inlet_angle: float
    """Inlet flow angle alpha1 [deg]."""
    exit_angle: float
    """Exit flow angle alpha2 [deg]."""
    lift_coefficient: float | None
    """Tangential lift coefficient CL [-], or None when the pitch is given."""
    pitch: float | None
    """Pitch S/b [-] as given, or None when it follows from CL."""
    throat_ratio: float | None
    """Throat over pitch o/S [-], or None when the throat is given."""
    throat: float | None
    """Throat o/b [-] as given, or None."""
    stagger: float
    """Stagger angle lambda [deg]."""

    @property
    def resolved_pitch(self) -> float:
        """Pitch S/b [-]: as given, or S = CL / (2 cos^2(alpha2) (tan(alpha1) - tan(alpha2)))."""
        if self.pitch is not None:
            return self.pitch
        a1, a2 = math.radians(self.inlet_angle), math.radians(self.exit_angle)
        return self.lift_coefficient / (2.0 * math.cos(a2) ** 2 * (math.tan(a1) - math.tan(a2)))

    @property
    def resolved_throat(self) -> float:
        """Throat o/b [-]: as given, or o = (o/S) S."""
        if self.throat is not None:
            return self.throat
        return self.throat_ratio * self.resolved_pitch

    @property
    def trailing_edge(self) -> tuple[float, float]:
        """Pressure-side trailing-edge point P4p = (1, tan(lambda)) [b]."""
        return (1.0, math.tan(math.radians(self.stagger)))


@dataclass(frozen=True)
class LeadingEdgeSide:
    """One construction parabola and thickness root of the leading edge (paper eqs. 20-21)."""

    construction_point: tuple[float, float]
    """Point (Xc, Yc) [b] the construction parabola passes through; 0 < Xc < 1."""
    root_thickness: float
    """delta [-], coefficient of sqrt(w) in the thickness T(w)."""
    three_halves_thickness: float = 0.0
    """nu [b^(-1/2)], coefficient of w^(3/2) in T(w) (round noses, bladegen.leading_edge); 0 the paper's T."""
    shoulder_thickness: float = 0.0
    """mu [b^(1/2)] of the shoulder mu w^(5/2) / (w0 + w)^2 in T(w) (noses joined with a jump of curvature,
    bladegen.leading_edge): the root thickness delta + mu beyond about w0 from the nose; 0 none."""
    shoulder_width: float | None = None
    """w0 [b] of the shoulder; given with a nonzero shoulder_thickness, else None."""
    circle_width: float | None = None
    """wc [b] of the nose circle's run (bladegen.leading_edge): up to about wc the side is the circle of its
    nose curvature, the paper's thickness (with nu and the shoulder) gated in after it; None: no run."""


@dataclass(frozen=True)
class LeadingEdge:
    """Leading-edge construction (paper eqs. 20-21)."""

    construction_angle: float
    """beta_c [deg], slope of both construction parabolas at the origin."""
    suction: LeadingEdgeSide
    """Suction-side parabola and thickness."""
    pressure: LeadingEdgeSide
    """Pressure-side parabola and thickness."""


@dataclass(frozen=True)
class TrailingEdgeSpec:
    """The designed trailing edge (bladegen.trailing_edge): the paper's wedge, or a rounded arc."""

    shape: Literal["wedge", "circle", "ellipse"] = "wedge"
    """"wedge" (sharp, t = 0), "circle" or "ellipse"."""
    thickness: float = 0.0
    """t [b]: the arc's width across the bisector of the end angles (a circle's diameter)."""
    ratio: float = 1.0
    """q: semi-major (along the bisector) over semi-minor axis of an ellipse [-]; 1 for a circle."""
    closure: float | None = None
    """Length of the wedge that models the base region for the flow (bladegen.closure), in
    trailing-edge thicknesses; None: the flow sees the arc itself. Parsed default: 2.5 for an arc."""

    @property
    def rounded(self) -> bool:
        """True for a circular or elliptical arc, False for the wedge."""
        return self.shape != "wedge"


WEDGE = TrailingEdgeSpec()
"""The paper's sharp trailing edge, the default."""


@dataclass(frozen=True, eq=False)
class SurfaceSpec:
    """Quartic-spline inputs of one surface (paper eqs. 9-12)."""

    nodes: np.ndarray
    """Listed nodes P1..P(n-1) [b], shape (n-1, 2), read-only; x strictly increasing."""
    start_angle: float
    """Surface angle beta_1 at P1 [deg]."""
    end_angle: float
    """Surface angle beta_r at the trailing edge Pn [deg]."""
    start_curvature: float
    """Signed curvature C(P1) [1/b]."""
    trailing_edge: tuple[float, float]
    """Last node Pn [b]; default (1, tan(stagger))."""
    throat_node: int | None
    """1-based node placed on the throat circle, 0 for none; None on the pressure surface."""

    @property
    def throat_index(self) -> int | None:
        """The 0-based index in ``nodes`` of the node on the throat circle, or None (throat_index)."""
        return throat_index(self.throat_node)


def throat_index(throat_node: int | None) -> int | None:
    """The case file's 1-based ``throat_node`` (node P_k) as a 0-based index in ``nodes`` (k - 1);
    None when no node is on the throat circle (0) or on the pressure surface (None)."""
    return throat_node - 1 if throat_node else None


def throat_node(index: int | None) -> int | None:
    """The inverse of throat_index: the 1-based ``throat_node`` of the node at 0-based ``index``."""
    return None if index is None else index + 1


@dataclass(frozen=True, eq=False)
class SearchSpec:
    """Parameter grid of the search routine for one surface (paper eq. 22)."""

    ranges: Mapping[str, np.ndarray]
    """Candidate values per parameter (start_angle, end_angle [deg], start_curvature [1/b],
    xK, yK [b]); read-only float64 arrays."""
    keep: int
    """Number of best parameter sets reported."""
    exponents: tuple[float, ...]
    """xi_j per spline segment in Delta-Cx = sum_j int H_j |dC/dx|^xi_j dx [-]."""
    weights: tuple[float, ...]
    """Constant H_j per spline segment [-]."""

    @property
    def combinations(self) -> int:
        """Number of parameter sets in the grid (product of the candidate counts)."""
        return math.prod(len(values) for values in self.ranges.values())


@dataclass(frozen=True, eq=False)
class SplineBladeSpec:
    """A blade designed from quartic-spline parameters (paper Table 1)."""

    cascade: Cascade
    """Flow angles, pitch (or CL), throat and stagger."""
    leading_edge: LeadingEdge
    """Construction parabolas and root thicknesses of the leading edge."""
    suction: SurfaceSpec
    """Suction-surface spline inputs."""
    pressure: SurfaceSpec
    """Pressure-surface spline inputs."""
    search: Mapping[str, SearchSpec]
    """Search grids by surface name ("suction", "pressure"); empty when none is given."""
    trailing_edge: TrailingEdgeSpec = WEDGE
    """The trailing edge's shape and thickness ([trailing_edge]); the wedge by default."""
    kind: Literal["spline"] = "spline"

    def surface(self, name: str) -> SurfaceSpec:
        """The spline inputs of surface ``name`` ("suction" or "pressure")."""
        return self.suction if name == "suction" else self.pressure

    @property
    def input_file(self) -> None:
        """The file the blade is read from: none, the case file gives it all."""
        return None

    @property
    def inlet_angle(self) -> float:
        return self.cascade.inlet_angle

    @property
    def pitch(self) -> float:
        return self.cascade.resolved_pitch


@dataclass(frozen=True)
class CoordinateCascade:
    """Cascade parameters of a blade read from coordinates."""

    inlet_angle: float
    """Inlet flow angle alpha1 [deg]."""
    exit_angle: float | None
    """Exit flow angle alpha2 [deg]; None: estimated from the camber line at the trailing edge."""
    pitch: float
    """Pitch S in the file's length unit (the blade is scaled to axial chords with it)."""


@dataclass(frozen=True)
class CoordinateBladeSpec:
    """A blade read from a coordinate file."""

    cascade: CoordinateCascade
    """Inlet angle, pitch and optional exit angle."""
    coordinates: Path
    """Absolute path of the coordinate file."""
    smoothing: float = 0.0
    """RMS distance a smoothing spline may leave from the file's points [axial chords]; 0 interpolates."""
    trailing_edge_closure: float | str | None = "auto"
    """Length of the wedge that closes a rounded or blunt trailing edge, in trailing-edge
    thicknesses (bladegen.closure); "auto": closure.DEFAULT_LENGTH where the trailing edge is
    rounded or blunt and none at a wedge; None: the trailing edge as given."""
    kind: Literal["coordinates"] = "coordinates"

    @property
    def input_file(self) -> Path:
        """The file the blade is read from (its digest is part of the design's inputs)."""
        return self.coordinates

    @property
    def inlet_angle(self) -> float:
        return self.cascade.inlet_angle

    @property
    def pitch(self) -> float:
        return self.cascade.pitch


BladeSpec = SplineBladeSpec | CoordinateBladeSpec
