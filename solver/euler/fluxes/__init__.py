"""Numerical fluxes, chosen by name: ``FLUXES.get(name)`` is a ``FaceFlux``; called as
``flux(qL, qR, normal, gamma) -> (n, 4)``.

qL, qR: primitive states (rho, u, v, p) on the two sides of the faces, shape (n, 4);
normal: unit normals pointing from L to R, shape (n, 2). Returns the flux per unit face length.
The compiled kernels (``kernels.py``) take the flux's ``code`` and call ``face_flux(code, ...)``,
one face at a time (numba cannot cache a kernel that takes a compiled function as argument).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ..compiled import compiled

from ..registry import Registry
from .hllc import hllc_flux
from .roe import roe_flux

FLUXES = Registry("flux")
ROE, HLLC = 0, 1


@compiled
def face_flux(code, rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma):
    """The flux ``code`` (ROE or HLLC) of one face."""
    if code == HLLC:
        return hllc_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma)
    return roe_flux(rL, uL, vL, pL, rR, uR, vR, pR, nx, ny, gamma)


@compiled
def _flux_rows(code, qL, qR, normal, gamma, out):
    for f in range(qL.shape[0]):
        out[f, 0], out[f, 1], out[f, 2], out[f, 3] = face_flux(
            code, qL[f, 0], qL[f, 1], qL[f, 2], qL[f, 3], qR[f, 0], qR[f, 1], qR[f, 2], qR[f, 3],
            normal[f, 0], normal[f, 1], gamma)


@dataclass(frozen=True)
class FaceFlux:
    """A registered flux: its kernel code, and its values on arrays of faces."""

    code: int

    def __call__(self, qL: np.ndarray, qR: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
        qL, qR = (np.ascontiguousarray(q, dtype=np.float64).reshape(-1, 4) for q in (qL, qR))
        out = np.empty_like(qL)
        _flux_rows(self.code, qL, qR, np.ascontiguousarray(normal, dtype=np.float64).reshape(-1, 2),
                   float(gamma), out)
        return out


FLUXES.register("roe")(FaceFlux(ROE))
FLUXES.register("hllc")(FaceFlux(HLLC))
