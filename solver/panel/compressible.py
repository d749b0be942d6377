"""Karman-Tsien compressibility estimate for the incompressible panel solution.

Reference state: the isentropic exit state (Mach M2). For an accelerating (turbine) cascade the
surface speeds of interest (suction peak, throat, trailing edge) are close to V2, so the
linearisation of Karman-Tsien about the exit state is the least bad single reference, and it
returns exactly M = M2 where V = V2. With Cp2 = 1 - (V/V2)^2 (incompressible, exit head),

    Cp2_c = Cp2 / (beta + M2^2 / (1 + beta) * Cp2 / 2),   beta = sqrt(1 - M2^2),
    p / p0 = (p2 / p0) (1 + gamma/2 M2^2 Cp2_c),           M_is = M(p / p0)  (solver.gas).

The correction means nothing where its denominator is <= 0, where p <= 0 (Cp2_c below the vacuum
limit -2 / (gamma M2^2)), or (in practice) where the local Mach exceeds ~0.9; those points are
flagged by `surface_mach`. At low speed (V/V2 <= 0.1 at M2 = 0.6, <= 0.25 at M2 = 0.8)
Karman-Tsien about the exit state overshoots the stagnation pressure and M_is is clipped to 0
(solver.gas.isentropic_mach); such points are flagged too where the speed ratio alone suggests a
local Mach M2 V/V2 > CLIP_MACH, i.e. where reporting 0 is wrong by more than that (stagnation
points themselves are not flagged).

Reference choice: a single Karman-Tsien reference state cannot serve both ends of a strongly
accelerating cascade. About the inlet state (M1, Cp on the inlet head) a turbine with M1 = 0.4,
V2 = 2 V1 would get M = 1.02 at V = V2 instead of M2 = 0.8; about the exit state the error moves
to the low-speed inlet/LE region (M = 0.27 at V = V1 instead of 0.4), where it matters least.

The inlet Mach number follows from continuity through the cascade at equal total conditions,
per unit pitch: rho1 V1 cos(alpha1) = rho2 V2 cos(alpha2), i.e. phi(M1) cos a1 = phi(M2) cos a2
with the mass-flow function
    phi(M) = rho V / (rho0 a0) = M (1 + (gamma-1)/2 M^2)^(-(gamma+1)/(2(gamma-1))).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from solver.gas import isentropic_mach, total_to_static_pressure_ratio

from .geometry import PanelInputError

MACH_LIMIT = 0.9
CLIP_MACH = 0.1


def mass_flow_function(mach, gamma=1.4):
    """phi(M) = rho V / (rho0 a0) for isentropic flow [-]; maximum at M = 1."""
    mach = np.asarray(mach, dtype=float)
    return mach * (1.0 + 0.5 * (gamma - 1.0) * mach**2) ** (-(gamma + 1.0) / (2.0 * (gamma - 1.0)))


def inlet_mach_from_exit(exit_mach: float, inlet_angle_deg: float, exit_angle_deg: float,
                         gamma: float = 1.4) -> float:
    """Subsonic M1 with phi(M1) cos(alpha1) = phi(M2) cos(alpha2) (angles in degrees).

    Raises PanelInputError (a ValueError) when the required inlet mass flux exceeds the
    choking value phi(1).
    """
    target = mass_flow_function(exit_mach, gamma) * np.cos(np.radians(exit_angle_deg)) \
        / np.cos(np.radians(inlet_angle_deg))
    if target >= mass_flow_function(1.0, gamma):
        raise PanelInputError(f"exit_mach={exit_mach!r}: the inlet would be choked (required "
                              f"rho1 V1/(rho0 a0) = {target:.4f} >= "
                              f"{mass_flow_function(1.0, gamma):.4f}); lower exit_mach")
    return float(brentq(lambda m: mass_flow_function(m, gamma) - target, 0.0, 1.0, xtol=1e-14))


def karman_tsien(cp_incompressible, mach_ref):
    """Karman-Tsien corrected pressure coefficient (same reference head as the input)."""
    cp = np.asarray(cp_incompressible, dtype=float)
    beta = np.sqrt(1.0 - mach_ref**2)
    return cp / (beta + mach_ref**2 / (1.0 + beta) * 0.5 * cp)


def corrected_pressure(v_over_v2, exit_mach: float, gamma: float = 1.4):
    """(p/p2 of the Karman-Tsien corrected Cp about the exit state, where it is defined): defined
    where the correction's denominator and p are positive. surface_mach is finite exactly there
    (p/p0 > 0 gives a finite isentropic Mach number; a non-finite speed ratio is undefined)."""
    ratio = np.asarray(v_over_v2, dtype=float)
    cp2 = 1.0 - ratio**2
    beta = np.sqrt(1.0 - exit_mach**2)
    denominator = beta + exit_mach**2 / (1.0 + beta) * 0.5 * cp2
    p_over_p2 = 1.0 + 0.5 * gamma * exit_mach**2 * karman_tsien(cp2, exit_mach)
    return p_over_p2, (denominator > 0.0) & (p_over_p2 > 0.0)


def surface_mach(v_over_v2, exit_mach: float, gamma: float = 1.4):
    """Isentropic surface Mach from the Karman-Tsien correction about the exit state.

    Returns (mach, valid): mach is NaN where the correction is undefined (denominator <= 0 or
    p <= 0) and 0 where the corrected p exceeds p0; valid is False where mach is NaN or
    > MACH_LIMIT, and where it is clipped to 0 although exit_mach * v_over_v2 > CLIP_MACH.
    """
    ratio = np.asarray(v_over_v2, dtype=float)
    p_over_p2, defined = corrected_pressure(ratio, exit_mach, gamma)
    p_over_p0 = np.where(defined, p_over_p2, 1.0) / total_to_static_pressure_ratio(exit_mach, gamma)
    mach = np.where(defined, isentropic_mach(p_over_p0, gamma), np.nan)
    clipped = (p_over_p0 > 1.0) & (exit_mach * ratio > CLIP_MACH)
    valid = defined & ~clipped & (np.nan_to_num(mach, nan=np.inf) <= MACH_LIMIT)
    return mach, valid
