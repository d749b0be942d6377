"""Perfect-gas relations shared by the cascade solvers.

All functions are vectorised over numpy arrays. Notation: gamma = cp/cv [-], p static pressure,
p0 total pressure (any consistent unit), M Mach number [-].
"""

from __future__ import annotations

import numpy as np


def total_to_static_pressure_ratio(mach, gamma=1.4):
    """p0/p = (1 + (gamma-1)/2 M^2)^(gamma/(gamma-1)) for isentropic flow."""
    mach = np.asarray(mach, dtype=float)
    return (1.0 + 0.5 * (gamma - 1.0) * mach**2) ** (gamma / (gamma - 1.0))


def isentropic_mach(p_over_p0, gamma=1.4):
    """Isentropic Mach number from static over total pressure.

    M = sqrt(2/(gamma-1) ((p0/p)^((gamma-1)/gamma) - 1)); ratios p/p0 >= 1 (possible near a
    stagnation point with numerical entropy error) give M = 0.
    """
    ratio = np.asarray(p_over_p0, dtype=float)
    term = ratio ** (-(gamma - 1.0) / gamma) - 1.0
    return np.sqrt(2.0 / (gamma - 1.0) * np.maximum(term, 0.0))


def prandtl_meyer(mach, gamma=1.4):
    """Prandtl-Meyer angle nu(M) [rad] of supersonic flow, 0 at M = 1 (Anderson, Modern
    Compressible Flow, eq. 4.44):

        nu = sqrt((g+1)/(g-1)) atan(sqrt((g-1)/(g+1) (M^2 - 1))) - atan(sqrt(M^2 - 1)).

    A simple-wave expansion (or weak compression) along a wall turning by d_theta away from the
    flow raises nu by d_theta. Subsonic M gives 0.
    """
    m2 = np.maximum(np.asarray(mach, dtype=float) ** 2 - 1.0, 0.0)
    a = np.sqrt((gamma + 1.0) / (gamma - 1.0))
    return a * np.arctan(np.sqrt(m2) / a) - np.arctan(np.sqrt(m2))


def total_to_static_temperature_ratio(mach, gamma=1.4):
    """T0/T = 1 + (gamma-1)/2 M^2."""
    mach = np.asarray(mach, dtype=float)
    return 1.0 + 0.5 * (gamma - 1.0) * mach**2


GAMMA_MIN = 1.0
"""gamma must exceed this (cp > cv) [-]."""
GAMMA_MAX = 5.0 / 3.0
"""...and may reach this, the monatomic perfect gas [-]; every solver accepts (GAMMA_MIN, GAMMA_MAX]."""
EXIT_MACH_MAX = 1.3
"""The Euler solver's isentropic exit Mach numbers, 0 < M2is <= EXIT_MACH_MAX [-]: transonic
exits (the range of high-pressure turbine vanes, VKI LS89 0.84-1.1) whose axial Mach number at
the outlet stays below 1, so that the outlet still fixes one quantity, the mean static pressure
(``solver/euler/bcs/outlet.py``); a solution whose outlet axial Mach number reaches
AXIAL_MACH_MAX is flagged as not converged."""
AXIAL_MACH_MAX = 1.0
"""The mass-averaged axial Mach number at the outlet must stay below this [-] (a subsonic outlet)."""
SUBSONIC_EXIT_MACH_MAX = 1.0
"""Methods built on a subsonic exit take 0 < M2is < SUBSONIC_EXIT_MACH_MAX [-]: the panel method
(its Karman-Tsien correction has no answer once the exit is sonic) and the integral boundary
layer's exit state."""
