"""Numerical fluxes, chosen by name: ``FLUXES.get(name)`` is a ``FaceFlux``; called as
``flux(qL, qR, normal, gamma) -> (n, 4)``.

qL, qR: primitive states (rho, u, v, p) on the two sides of the faces, shape (n, 4);
normal: unit normals pointing from L to R, shape (n, 2). Returns the flux per unit face length.
The compiled kernels (``kernels.py``) take the flux's ``code`` and call ``face.face_flux(code, ...)``
one face at a time (numba cannot cache a kernel that takes a compiled function as argument).
This module imports no numba: a case's settings are checked against the names without it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..registry import Registry

FLUXES = Registry("flux")
ROE, HLLC = 0, 1


@dataclass(frozen=True)
class FaceFlux:
    """A registered flux: its kernel code, and its values on arrays of faces."""

    code: int

    def __call__(self, qL: np.ndarray, qR: np.ndarray, normal: np.ndarray, gamma: float) -> np.ndarray:
        from .face import flux_rows

        qL, qR = (np.ascontiguousarray(q, dtype=np.float64).reshape(-1, 4) for q in (qL, qR))
        out = np.empty_like(qL)
        flux_rows(self.code, qL, qR, np.ascontiguousarray(normal, dtype=np.float64).reshape(-1, 2), float(gamma), out)
        return out


FLUXES.register("roe")(FaceFlux(ROE))
FLUXES.register("hllc")(FaceFlux(HLLC))
