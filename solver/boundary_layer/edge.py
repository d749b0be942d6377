"""Edge conditions: isentropic edge gas state from the edge velocity, and the stagnation split.

Edge state (perfect gas, isentropic from the inlet stagnation state 0; q = ue/a0):
  q2 = u2/a0 = M2 / sqrt(1 + (g-1)/2 M2^2),           T/T0 = 1 - (g-1)/2 q^2,
  Me^2 = q^2 / (T/T0),                                 rho/rho0 = (T/T0)^(1/(g-1)),
  mu/mu2 = (T/T2)^1.5 (T2 + S)/(T + S)  (Sutherland's law, S = 110.4 K, White 2006 eq. 1-36),
  local unit Reynolds number  re_u = rho_e ue / mu_e [1/b] = Re (rho/rho2)(ue/u2)/(mu/mu2),
so that Re_theta = re_u theta with theta in b, and Re = rho2 V2 b / mu2.

Stagnation point: the edge speed is laid out along one coordinate xi running from the pressure
trailing edge (xi = -s_p) through the leading edge to the suction trailing edge (xi = s_s). The
node of minimum speed within ``stagnation_window`` of the leading edge and its lower-speed
neighbour bracket the stagnation point; the speed changes sign there, so it is placed by linear
interpolation of the signed speed (as XFOIL's STFIND does with the panel speed). Each side is
then marched from it: its arc length from the stagnation point is ``xi``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .closures.select import maximum
from .errors import BoundaryLayerInputError
from .inputs import SurfaceDistribution, ViscousConditions

SUTHERLAND_K = 110.4
"""Sutherland's constant for air [K] (White 2006, Viscous Fluid Flow, Table 1-2)."""


class EdgeGas:
    """Isentropic edge state as a function of ue/u2 (scalar, math-module fast for the march)."""

    def __init__(self, conditions: ViscousConditions):
        g = conditions.gamma
        self.gamma = g
        self.gm1h = 0.5 * (g - 1.0)
        m2 = conditions.exit_mach
        self.q2 = m2 / math.sqrt(1.0 + self.gm1h * m2 * m2)
        self.t2 = 1.0 - self.gm1h * self.q2 * self.q2           # T2/T0
        self.t0 = conditions.total_temperature
        self.reynolds = conditions.reynolds
        self.inv_gm1 = 1.0 / (g - 1.0)
        self.q_max = math.sqrt(1.0 / self.gm1h)                # vacuum speed / a0

    @property
    def constants(self) -> tuple[float, float, float, float, float, float]:
        """(q2, (g-1)/2, T2/T0, T0, Re, 1/(g-1)): what edge_state reads."""
        return self.q2, self.gm1h, self.t2, self.t0, self.reynolds, self.inv_gm1

    def state(self, ue):
        """(Me^2, re_u) at edge velocity ue = Ue/U2 (re_u in 1/b); a float or an array of stations
        (complex for complex-step derivatives, closures/select.py)."""
        return edge_state(ue, *self.constants)

    def velocity_from_mach(self, mach: np.ndarray) -> np.ndarray:
        """ue/u2 from the isentropic Mach number: (M/sqrt(1+(g-1)/2 M^2)) / q2."""
        mach = np.asarray(mach, dtype=float)
        return mach / np.sqrt(1.0 + self.gm1h * mach * mach) / self.q2


def edge_state(ue, q2: float, gm1h: float, t2: float, t0: float, reynolds: float, inv_gm1: float):
    """(Me^2, re_u) at ue = Ue/U2 (module docstring) for the constants of EdgeGas.constants; written
    for floats and arrays alike, and compiled as it is by solver.interaction.compiled_jacobian."""
    q = ue * q2
    tr = maximum(1.0 - gm1h * q * q, 1e-6)
    msq = q * q / tr
    t_ratio = tr / t2
    rho_ratio = t_ratio ** inv_gm1
    t = t0 * tr
    t2_abs = t0 * t2
    mu_ratio = t_ratio ** 1.5 * (t2_abs + SUTHERLAND_K) / (t + SUTHERLAND_K)
    return msq, reynolds * rho_ratio * ue / mu_ratio


@dataclass(frozen=True, eq=False)
class EdgePath:
    """The stations of one side, marched from the stagnation point to the trailing edge."""

    surface: str
    xi: np.ndarray
    """Arc length from the stagnation point [b], strictly increasing, xi[0] > 0."""
    x: np.ndarray
    y: np.ndarray
    ue: np.ndarray
    """Inviscid edge velocity Ue/U2 [-]."""


@dataclass(frozen=True)
class StagnationPoint:
    """Where the two sides meet: on which surface, its arc length from the geometric LE, x, y."""

    surface: str
    s: float
    x: float
    y: float

    def to_json(self) -> dict:
        return {"surface": self.surface, "s": self.s, "x": self.x, "y": self.y}


def split_at_stagnation(suction: SurfaceDistribution, pressure: SurfaceDistribution, gas: EdgeGas,
                        window: float) -> tuple[EdgePath, EdgePath, StagnationPoint]:
    """Find the stagnation point near the nose and return (suction path, pressure path, point)."""
    start = 1 if suction.s[0] == 0.0 and pressure.s[0] == 0.0 else 0  # shared LE point once

    def joined(p_values, s_values):
        return np.concatenate([p_values[start:][::-1], s_values])

    xi = joined(-pressure.s, suction.s)
    x = joined(pressure.x, suction.x)
    y = joined(pressure.y, suction.y)
    speed = gas.velocity_from_mach(joined(pressure.mach_is, suction.mach_is))
    near = np.flatnonzero(np.abs(xi) <= window)
    if near.size == 0:
        raise BoundaryLayerInputError(
            f"stagnation_window={window!r}: no surface point lies within it of the leading edge")
    i = int(near[np.argmin(speed[near])])
    if i == 0 or i == xi.size - 1:
        raise BoundaryLayerInputError(
            f"the minimum edge speed near the nose lies at a trailing edge (xi={xi[i]!r}); "
            "the surface distributions do not describe a blade with a stagnation point")
    j = i - 1 if speed[i - 1] < speed[i + 1] else i + 1
    lo, hi = min(i, j), max(i, j)
    # the speed changes sign between lo and hi: ue(lo) = -speed, ue(hi) = +speed
    w = speed[lo] / (speed[lo] + speed[hi]) if speed[lo] + speed[hi] > 0.0 else 0.5
    xi0 = xi[lo] + w * (xi[hi] - xi[lo])
    x0 = x[lo] + w * (x[hi] - x[lo])
    y0 = y[lo] + w * (y[hi] - y[lo])
    up = np.arange(hi, xi.size)
    down = np.arange(lo, -1, -1)
    # a node at the stagnation point itself (zero speed) starts neither side
    up = up[(xi[up] - xi0 > 1e-12) & (speed[up] > 0.0)]
    down = down[(xi0 - xi[down] > 1e-12) & (speed[down] > 0.0)]
    suction_path = EdgePath("suction", xi[up] - xi0, x[up], y[up], speed[up])
    pressure_path = EdgePath("pressure", xi0 - xi[down], x[down], y[down], speed[down])
    for path in (suction_path, pressure_path):
        if path.xi.size < 3:
            raise BoundaryLayerInputError(
                f"the stagnation point (xi={xi0:.4g}) leaves fewer than 3 points on the {path.surface} side")
    point = StagnationPoint("suction" if xi0 >= 0.0 else "pressure", abs(float(xi0)), float(x0), float(y0))
    return suction_path, pressure_path, point
