"""Roe's approximate Riemann solver with Harten's entropy fix on all waves.

F = (F(qL) + F(qR))/2 - 1/2 sum_k |lambda_k| alpha_k r_k with Roe averages
rho~ = sqrt(rhoL rhoR), (u~, v~, H~) weighted by sqrt(rho); waves un-a, un (entropy),
un (shear), un+a. Harten: |lambda| -> (lambda^2 + delta^2)/(2 delta) where |lambda| < delta,
delta = ENTROPY_FIX (|un~| + a~). On the acoustic waves the fix prevents expansion shocks; on
the entropy and shear waves (speed un) it keeps some dissipation where un -> 0: without it the
density of the cells at a stagnation point is nearly decoupled and the implicit iteration
oscillated there without converging (A2 leading edge, 23k cells).

One face at a time, compiled (numba): the residual and Jacobian kernels call it per face.
"""

from __future__ import annotations

import math

from ..compiled import compiled

ENTROPY_FIX = 0.1


@compiled
def _harten(lam, delta):
    mag = abs(lam)
    return (lam * lam + delta * delta) / (2.0 * delta) if mag < delta else mag


@compiled
def roe_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma):
    """Roe flux (4 components) per unit length from the primitive states L, R; n unit, L -> R."""
    sL, sR = math.sqrt(rL), math.sqrt(rR)
    w = sL / (sL + sR)
    HL = gamma / (gamma - 1.0) * pL / rL + 0.5 * (uL * uL + vL * vL)
    HR = gamma / (gamma - 1.0) * pR / rR + 0.5 * (uR * uR + vR * vR)
    rho = sL * sR
    u = w * uL + (1.0 - w) * uR
    v = w * vL + (1.0 - w) * vR
    H = w * HL + (1.0 - w) * HR
    q2 = u * u + v * v
    a = math.sqrt((gamma - 1.0) * max(H - 0.5 * q2, 1e-300))
    un = u * nx + v * ny
    ut = -u * ny + v * nx
    dp = pR - pL
    dr = rR - rL
    dun = (uR - uL) * nx + (vR - vL) * ny
    dut = -(uR - uL) * ny + (vR - vL) * nx
    delta = ENTROPY_FIX * (abs(un) + a)
    lam1 = _harten(un - a, delta)
    lam4 = _harten(un + a, delta)
    lam2 = _harten(un, delta)
    alpha1 = lam1 * (dp - rho * a * dun) / (2.0 * a * a)
    alpha2 = lam2 * (dr - dp / (a * a))
    alpha3 = lam2 * rho * dut
    alpha4 = lam4 * (dp + rho * a * dun) / (2.0 * a * a)
    mL, mR = rL * (uL * nx + vL * ny), rR * (uR * nx + vR * ny)  # mass fluxes of both sides
    return (0.5 * (mL + mR - (alpha1 + alpha2 + alpha4)),
            0.5 * (mL * uL + mR * uR + (pL + pR) * nx
                   - (alpha1 * (u - a * nx) + alpha2 * u - alpha3 * ny + alpha4 * (u + a * nx))),
            0.5 * (mL * vL + mR * vR + (pL + pR) * ny
                   - (alpha1 * (v - a * ny) + alpha2 * v + alpha3 * nx + alpha4 * (v + a * ny))),
            0.5 * (mL * HL + mR * HR
                   - (alpha1 * (H - a * un) + alpha2 * 0.5 * q2 + alpha3 * ut + alpha4 * (H + a * un))))
