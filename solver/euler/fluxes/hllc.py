"""HLLC approximate Riemann solver (Toro, Spruce & Speares 1994; wave speeds of Batten et al.).

S_L = min(unL - aL, un~ - a~), S_R = max(unR + aR, un~ + a~) (Roe averages),
S* = (pR - pL + rhoL unL (S_L - unL) - rhoR unR (S_R - unR)) / (rhoL (S_L - unL) - rhoR (S_R - unR)),
U*_K = rho_K (S_K - un_K)/(S_K - S*) (1, u_K + (S* - un_K) n, E_K/rho_K + (S* - un_K)(S* + p_K/(rho_K (S_K - un_K)))),
F = F_L, F_L + S_L (U*_L - U_L), F_R + S_R (U*_R - U_R) or F_R by the signs of S_L, S*, S_R.
"""

from __future__ import annotations

import numpy as np

from ..state import physical_flux, sound_speed, to_conservative
from . import FLUXES


def _star_state(q, U, un, S, S_star, normal):
    rho, u, v, p = q.T
    factor = rho * (S - un) / (S - S_star)
    ds = S_star - un
    return factor[:, None] * np.stack(
        [
            np.ones_like(rho),
            u + ds * normal[:, 0],
            v + ds * normal[:, 1],
            U[:, 3] / rho + ds * (S_star + p / (rho * (S - un))),
        ],
        axis=1,
    )


@FLUXES.register("hllc")
def hllc_flux(qL: np.ndarray, qR: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
    nx, ny = normal[:, 0], normal[:, 1]
    rL, uL, vL, pL = qL.T
    rR, uR, vR, pR = qR.T
    aL, aR = sound_speed(qL, gamma), sound_speed(qR, gamma)
    unL, unR = uL * nx + vL * ny, uR * nx + vR * ny
    sL, sR = np.sqrt(rL), np.sqrt(rR)
    w = sL / (sL + sR)
    HL = gamma / (gamma - 1.0) * pL / rL + 0.5 * (uL * uL + vL * vL)
    HR = gamma / (gamma - 1.0) * pR / rR + 0.5 * (uR * uR + vR * vR)
    u, v = w * uL + (1.0 - w) * uR, w * vL + (1.0 - w) * vR
    a = np.sqrt((gamma - 1.0) * np.maximum(w * HL + (1.0 - w) * HR - 0.5 * (u * u + v * v), 1e-300))
    un = u * nx + v * ny
    S_L = np.minimum(unL - aL, un - a)
    S_R = np.maximum(unR + aR, un + a)
    mL, mR = rL * (S_L - unL), rR * (S_R - unR)
    S_star = (pR - pL + mL * unL - mR * unR) / (mL - mR)
    UL, UR = to_conservative(qL, gamma), to_conservative(qR, gamma)
    FL, FR = physical_flux(qL, normal, gamma), physical_flux(qR, normal, gamma)
    F_starL = FL + S_L[:, None] * (_star_state(qL, UL, unL, S_L, S_star, normal) - UL)
    F_starR = FR + S_R[:, None] * (_star_state(qR, UR, unR, S_R, S_star, normal) - UR)
    return np.where(
        (S_L >= 0.0)[:, None],
        FL,
        np.where((S_star >= 0.0)[:, None], F_starL, np.where((S_R > 0.0)[:, None], F_starR, FR)),
    )
