"""HLLC approximate Riemann solver (Toro, Spruce & Speares 1994; wave speeds of Batten et al.).

S_L = min(unL - aL, un~ - a~), S_R = max(unR + aR, un~ + a~) (Roe averages),
S* = (pR - pL + rhoL unL (S_L - unL) - rhoR unR (S_R - unR)) / (rhoL (S_L - unL) - rhoR (S_R - unR)),
U*_K = rho_K (S_K - un_K)/(S_K - S*) (1, u_K + (S* - un_K) n, E_K/rho_K + (S* - un_K)(S* + p_K/(rho_K (S_K - un_K)))),
F = F_L, F_L + S_L (U*_L - U_L), F_R + S_R (U*_R - U_R) or F_R by the signs of S_L, S*, S_R.

One face at a time, compiled (numba): the residual and Jacobian kernels call it per face.
"""

from __future__ import annotations

import math

from ..compiled import compiled

from ..state_functions import normal_flux, total_energy


@compiled
def _star_flux(rho, u, v, p, un, S, S_star, nx, ny, gamma):
    """F_K + S_K (U*_K - U_K) of side K."""
    energy = total_energy(rho, u, v, p, gamma)
    f0, f1, f2, f3 = normal_flux(rho, u, v, p, nx, ny, gamma)
    factor = rho * (S - un) / (S - S_star)
    ds = S_star - un
    return (f0 + S * (factor - rho),
            f1 + S * (factor * (u + ds * nx) - rho * u),
            f2 + S * (factor * (v + ds * ny) - rho * v),
            f3 + S * (factor * (energy / rho + ds * (S_star + p / (rho * (S - un)))) - energy))


@compiled
def hllc_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma):
    """HLLC flux (4 components) per unit length from the primitive states L, R; n unit, L -> R."""
    aL, aR = math.sqrt(gamma * pL / rL), math.sqrt(gamma * pR / rR)
    unL, unR = uL * nx + vL * ny, uR * nx + vR * ny
    sL, sR = math.sqrt(rL), math.sqrt(rR)
    w = sL / (sL + sR)
    HL = gamma / (gamma - 1.0) * pL / rL + 0.5 * (uL * uL + vL * vL)
    HR = gamma / (gamma - 1.0) * pR / rR + 0.5 * (uR * uR + vR * vR)
    u, v = w * uL + (1.0 - w) * uR, w * vL + (1.0 - w) * vR
    a = ((gamma - 1.0) * max(w * HL + (1.0 - w) * HR - 0.5 * (u * u + v * v), 1e-300)) ** 0.5
    un = u * nx + v * ny
    S_L = min(unL - aL, un - a)
    S_R = max(unR + aR, un + a)
    mL, mR = rL * (S_L - unL), rR * (S_R - unR)
    S_star = (pR - pL + mL * unL - mR * unR) / (mL - mR)
    if S_L >= 0.0:
        return normal_flux(rL, uL, vL, pL, nx, ny, gamma)
    if S_star >= 0.0:
        return _star_flux(rL, uL, vL, pL, unL, S_L, S_star, nx, ny, gamma)
    if S_R > 0.0:
        return _star_flux(rR, uR, vR, pR, unR, S_R, S_star, nx, ny, gamma)
    return normal_flux(rR, uR, vR, pR, nx, ny, gamma)
