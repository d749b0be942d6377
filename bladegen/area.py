"""Blade area by Green's theorem on the exact surfaces.

A = 1/2 closed-integral (x dy - y dx) around the contour suction LE -> TE, then the trailing-edge
closure (a straight line when the two trailing-edge points differ), then pressure TE -> LE. The
integrand is smooth on every part, so Gauss-Legendre quadrature per part is exact to round-off.
"""

from __future__ import annotations

import numpy as np

from .polycurve import gauss_legendre
from .surface import Surface


def _swept_area(surface: Surface, points: int = 32) -> float:
    """1/2 integral of (x y' - y x') dtau along the whole surface, LE to TE."""
    x, w = gauss_legendre(points)
    tau = (np.arange(surface.parts)[:, None] + x[None, :]).ravel()
    d0, d1 = surface.derivatives(tau, 1)
    integrand = d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]
    return 0.5 * float(np.sum(integrand * np.tile(w, surface.parts)))


def blade_area(suction: Surface, pressure: Surface) -> float:
    """Enclosed area [b^2], positive (the contour suction -> pressure runs clockwise)."""
    te_s = suction.point(np.array([float(suction.parts)]))[0]
    te_p = pressure.point(np.array([float(pressure.parts)]))[0]
    closure = 0.5 * (te_s[0] * te_p[1] - te_p[0] * te_s[1])
    return -(_swept_area(suction) + closure - _swept_area(pressure))
