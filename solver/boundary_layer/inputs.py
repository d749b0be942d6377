"""Validated inputs of the boundary-layer analysis: surface distributions, conditions, settings.

Each dataclass checks itself once at construction (raising ``BoundaryLayerInputError`` that
names the field, the value and what is allowed), so the march can trust it. Lengths are in
axial chords b.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from solver.gas import GAMMA_MAX, GAMMA_MIN, SUBSONIC_EXIT_MACH_MAX

from .errors import BoundaryLayerInputError
from .registry import LAMINAR, TRANSITION, TURBULENT, load_all

SURFACES = ("suction", "pressure")


def _finite_number(name: str, value, low: float, high: float, *, open_low=False, open_high=False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise BoundaryLayerInputError(f"{name}={value!r} is not a number") from None
    ok_low = v > low if open_low else v >= low
    ok_high = v < high if open_high else v <= high
    if not (math.isfinite(v) and ok_low and ok_high):
        brackets = ("(" if open_low else "[", ")" if open_high else "]")
        raise BoundaryLayerInputError(f"{name}={value!r} is outside the allowed range "
                                      f"{brackets[0]}{low}, {high}{brackets[1]}")
    return v


@dataclass(frozen=True, eq=False)
class SurfaceDistribution:
    """Inviscid distribution on one blade surface, from the geometric leading edge to the trailing edge.

    The pipeline's ``surface.csv`` columns of one surface, as the Euler and panel solvers give them.
    """

    name: str
    """'suction' or 'pressure'."""
    s: np.ndarray
    """Arc length from the geometric leading edge [b], strictly increasing, s[0] >= 0."""
    x: np.ndarray
    """Axial coordinate [b]."""
    y: np.ndarray
    """Tangential coordinate [b]."""
    mach_is: np.ndarray
    """Isentropic surface Mach number from p/p01 [-]."""

    def __post_init__(self):
        if self.name not in SURFACES:
            raise BoundaryLayerInputError(f"surface name={self.name!r} is not allowed; allowed: {list(SURFACES)}")
        arrays = {}
        for key in ("s", "x", "y", "mach_is"):
            a = np.asarray(getattr(self, key), dtype=float)
            label = f"{self.name}.{key}"
            if a.ndim != 1:
                raise BoundaryLayerInputError(f"{label} must be one-dimensional, got shape {a.shape}")
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise BoundaryLayerInputError(f"{label}[{bad[0]}]={float(a[bad[0]])!r} is not finite")
            arrays[key] = a
        n = arrays["s"].size
        if n < 5:
            raise BoundaryLayerInputError(f"{self.name} point count={n}; at least 5 are needed")
        for key, a in arrays.items():
            if a.size != n:
                raise BoundaryLayerInputError(f"{self.name}.{key} has {a.size} points, {self.name}.s has {n}")
        s = arrays["s"]
        if s[0] < 0.0:
            raise BoundaryLayerInputError(f"{self.name}.s[0]={float(s[0])!r} is negative; s starts at the leading edge (>= 0)")
        steps = np.flatnonzero(np.diff(s) <= 0.0)
        if steps.size:
            i = steps[0]
            raise BoundaryLayerInputError(
                f"{self.name}.s must increase strictly; s[{i}]={float(s[i])!r}, s[{i + 1}]={float(s[i + 1])!r}")
        m = arrays["mach_is"]
        bad = np.flatnonzero((m < 0.0) | (m > 3.0))
        if bad.size:
            raise BoundaryLayerInputError(
                f"{self.name}.mach_is[{bad[0]}]={float(m[bad[0]])!r} is outside the allowed range [0, 3]")
        for key, a in arrays.items():
            a.setflags(write=False)
            object.__setattr__(self, key, a)


@dataclass(frozen=True)
class ViscousConditions:
    """Flow conditions of the boundary-layer analysis."""

    reynolds: float
    """Re = rho2 V2 b / mu2: axial chord b and isentropic exit conditions (state 2) [-]."""
    turbulence_intensity: float
    """Free-stream turbulence intensity Tu [%] (0.01 .. 20)."""
    exit_mach: float
    """Isentropic exit Mach number M2 [-]; the edge velocity is scaled by V2."""
    pitch: float
    """Blade pitch S [b]; with the exit angle it gives the mixing width w = S cos(alpha2)."""
    exit_angle: float
    """Exit flow angle alpha2 [deg], measured from the axial direction."""
    gamma: float = 1.4
    """Ratio of specific heats [-]."""
    total_temperature: float = 300.0
    """Inlet total temperature T01 [K]; sets the temperature in Sutherland's viscosity law."""
    trailing_edge_thickness: float = 0.0
    """Trailing-edge thickness t [b] of the blade (0 for a sharp trailing edge)."""
    base_pressure_coefficient: float = -0.15
    """Cpb = (pb - p2)/(p01 - p2) over the trailing-edge base [-]; Denton (1993) quotes about
    -0.15 as typical of turbine blades. Only used when the trailing edge is thick."""

    def __post_init__(self):
        _finite_number("reynolds", self.reynolds, 1e3, 1e9)
        _finite_number("turbulence_intensity", self.turbulence_intensity, 0.01, 20.0)
        _finite_number("exit_mach", self.exit_mach, 0.0, SUBSONIC_EXIT_MACH_MAX, open_low=True, open_high=True)
        _finite_number("pitch", self.pitch, 0.0, 100.0, open_low=True)
        _finite_number("exit_angle", self.exit_angle, -89.0, 89.0)
        _finite_number("gamma", self.gamma, GAMMA_MIN, GAMMA_MAX, open_low=True)
        _finite_number("total_temperature", self.total_temperature, 1.0, 5000.0)
        _finite_number("trailing_edge_thickness", self.trailing_edge_thickness, 0.0, 0.5)
        _finite_number("base_pressure_coefficient", self.base_pressure_coefficient, -2.0, 1.0)


def _registry_name(field_name: str, value, registry) -> str:
    load_all()
    if value not in registry.names():
        raise BoundaryLayerInputError(f"{field_name}={value!r} is not known; allowed: {registry.names()}")
    return value


@dataclass(frozen=True)
class BoundaryLayerSettings:
    """Method choices (registry names) and numerical settings."""

    laminar: str = "two_equation"
    """Laminar method: 'two_equation' (momentum + kinetic-energy shape parameter, Drela & Giles
    1987 closures, carries the layer into a separation bubble) or 'thwaites' (Thwaites 1949;
    stops at laminar separation, where transition is forced)."""
    transition: str = "abu_ghannam_shaw"
    """Transition criterion: 'abu_ghannam_shaw' (1980), 'mayle' (1991) or 'en' (e^N envelope)."""
    turbulent: str = "lag_entrainment"
    """Turbulent closure: 'lag_entrainment' (Green, Gibson & Maskell 1977 lag equation in the
    form and with the closures of Drela & Giles 1987 / XFOIL)."""
    n_crit: float | None = None
    """Critical amplification exponent of the 'en' criterion; None: from Tu (Mack 1977 with
    Drela's turbulence-level limiter, see transition/en.py)."""
    stagnation_window: float = 0.05
    """The stagnation point is searched within this arc length of the geometric leading edge,
    on both surfaces [b]."""
    max_newton: int = field(default=25, repr=False)
    """Newton iterations allowed per station before the station is flagged unconverged."""

    def __post_init__(self):
        _registry_name("laminar", self.laminar, LAMINAR)
        _registry_name("transition", self.transition, TRANSITION)
        _registry_name("turbulent", self.turbulent, TURBULENT)
        if self.n_crit is not None:
            _finite_number("n_crit", self.n_crit, 0.0, 20.0, open_low=True)
        _finite_number("stagnation_window", self.stagnation_window, 0.0, 1.0, open_low=True)
        if not isinstance(self.max_newton, int) or not 3 <= self.max_newton <= 200:
            raise BoundaryLayerInputError(f"max_newton={self.max_newton!r} must be an integer in [3, 200]")
