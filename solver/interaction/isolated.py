"""An isolated airfoil at incidence alpha as a widely spaced cascade: the inlet angle whose
vector-mean angle is alpha.

Far upstream the cascade's flow is V1 at alpha1, far downstream V2 at alpha2; the blade sees the
vector mean V_m = (V1 + V2)/2, tan alpha_m = (tan alpha1 + tan alpha2)/2, which is the free
stream of the equivalent isolated airfoil (the panel method poses exactly this onset flow,
solver.panel.solve). With alpha1 = alpha the blade sits at alpha_m = alpha - CL c/(4 S) rad
(0.16-0.8 deg at pitch 20 chords for NACA 0012 and 4412 at 0-6 deg): its lift is 8 % low and its
suction peak too weak, and the drag and transition it gives are not the isolated airfoil's at
alpha. Equal axial velocity: V_m/V1 = cos(alpha1)/cos(alpha_m), V2/V1 = cos(alpha1)/cos(alpha2).

The exit angle is the inviscid one of the coupled solver's own panels (solver.interaction.
influence, the same re-panelled contour), found by the secant method to TOLERANCE.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.panel.geometry import build_contour
from solver.panel.solve import exit_angle_deg, solve_vorticity

from .errors import InteractionError
from .panelling import repanel

TOLERANCE = 1e-5
"""|alpha_m - alpha| [deg] at which the secant iteration stops."""


@dataclass(frozen=True)
class MeanAngleFlow:
    """The cascade flow whose vector-mean angle is alpha: angles [deg], speed ratios (V1 = 1)."""

    inlet_angle: float
    exit_angle: float
    mean_angle: float
    v1_over_vm: float
    v2_over_vm: float


def _mean(contour, inlet: float, pitch: float) -> tuple[float, float]:
    _, circulation = solve_vorticity(contour.nodes, inlet, pitch)
    exit_angle = exit_angle_deg(inlet, circulation, pitch)
    a1, a2 = math.radians(inlet), math.radians(exit_angle)
    return math.degrees(math.atan(0.5 * (math.tan(a1) + math.tan(a2)))), exit_angle


def mean_angle_flow(suction, pressure, alpha: float, pitch: float, panel_points: int) -> MeanAngleFlow:
    """The inlet angle at which the cascade of ``pitch`` sees the vector-mean angle ``alpha``
    (module docstring); suction, pressure and panel_points as solve_coupled takes them."""
    contour = build_contour(*repanel(np.asarray(suction, float), np.asarray(pressure, float), panel_points))
    a, ma = alpha, _mean(contour, alpha, pitch)[0]
    b = alpha + (alpha - ma)
    for _ in range(20):
        mb, eb = _mean(contour, b, pitch)
        if abs(mb - alpha) < TOLERANCE:
            am = math.radians(mb)
            return MeanAngleFlow(b, eb, mb, math.cos(am) / math.cos(math.radians(b)),
                                 math.cos(am) / math.cos(math.radians(eb)))
        a, b, ma = b, b - (mb - alpha) * (b - a) / (mb - ma), mb
    raise InteractionError(f"alpha={alpha!r}: no inlet angle gives this vector-mean angle at pitch={pitch!r}")
