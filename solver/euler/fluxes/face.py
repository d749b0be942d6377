"""The registered fluxes by code, one face at a time (compiled): ``face_flux(code, ...)``."""

from __future__ import annotations

from ..compiled import compiled
from . import HLLC
from .hllc import hllc_flux
from .roe import roe_flux


@compiled
def face_flux(code, rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma):
    """The flux ``code`` (fluxes.ROE or fluxes.HLLC) of one face: 4 components per unit length."""
    if code == HLLC:
        return hllc_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma)
    return roe_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma)


@compiled
def flux_rows(code, qL, qR, normal, gamma, out):
    """out (n, 4) = the flux ``code`` of the faces' states qL, qR (n, 4) and normals (n, 2)."""
    for f in range(qL.shape[0]):
        out[f, 0], out[f, 1], out[f, 2], out[f, 3] = face_flux(
            code, qL[f, 0], qL[f, 1], qL[f, 2], qL[f, 3], qR[f, 0], qR[f, 1], qR[f, 2], qR[f, 3],
            normal[f, 0], normal[f, 1], gamma)
