"""Influence coefficients of linear-strength vortex panels, isolated and in a linear cascade.

Complex velocity u - i v at z induced by a point vortex of circulation G (counter-clockwise
positive) at z0:

    isolated:                       u - i v = G / (2 pi i (z - z0))
    row of period i S (along y):    u - i v = (G / (2 i S)) coth(pi (z - z0) / S)

(from sum_k 1/(w - i k S) = (pi/S) coth(pi w / S)). The row induces v = -+G/(2S), u = 0 far
upstream / downstream (x -> -+inf).

A panel runs straight from z_a to z_b, length L, unit direction tau = (z_b - z_a)/L, with
vortex density gamma(s) = gamma_a (1 - s/L) + gamma_b s/L [velocity units]. In the panel frame
omega = (z - z_a)/tau, with F = log(omega / (omega - L)) (principal branch: cut on the panel
only),

    int_0^L gamma(s) ds / (2 pi i (z - z_a - tau s)) = (gamma_a c_a + gamma_b c_b) / (2 pi i tau),
    c_b = omega F / L - 1,   c_a = F - c_b,

exactly. On the panel itself (a collocation point at its midpoint) F is replaced by its
principal value ln|omega/(omega - L)|; that drops the +-gamma/2 tangential jump, which does not
affect the normal velocity. The periodic kernel is split as

    (1/(2 i S)) coth(pi w / S) = (1/(2 pi i)) [1/w + R(w)],   R(w) = (pi/S) coth(pi w/S) - 1/w,

with R analytic on the panel (its poles are the images at w = i k S, k != 0, i.e. on the other
blades); the 1/w part is the exact integral above and R, times the linear shape functions, is
integrated by GAUSS_POINTS-point Gauss-Legendre quadrature, whose relative error is of order
(L / 2d)^(2 GAUSS_POINTS) for a panel of length L at distance d from the nearest image of the
collocation point (d >= the blade-to-blade gap, so L/d ~ 0.02 for 300 panels).
"""

from __future__ import annotations

import numpy as np

GAUSS_POINTS = 2
_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(GAUSS_POINTS)
_GAUSS_T = 0.5 * (_GAUSS_T + 1.0)  # on [0, 1]
_GAUSS_W = 0.5 * _GAUSS_W


SERIES_RADIUS = 0.1


def _periodic_remainder(z: np.ndarray, zeta: np.ndarray, pitch: float) -> np.ndarray:
    """R(w) = (pi/S) coth(pi w / S) - 1/w at w = z - zeta (broadcast), the smooth part of the
    row-of-vortices kernel.

    With u = k w, k = pi/S:
    * |u| < SERIES_RADIUS: R = k (u/3 - u^3/45 + 2 u^5/945 - u^7/4725), truncation error
      2 |u|^9 / 93555 (< 1e-12 relative); the closed form below would lose a factor ~|u|^-2
      to cancellation.
    * otherwise coth(u) = (1 + E)/(1 - E), E = exp(-2 u), with E formed as the product
      exp(-2 k (z - c)) exp(2 k (zeta - c)) (c: mean of zeta) so that the exponentials are
      taken on the points only. The real part of the first exponent is clipped to +-300: beyond
      that |E| < 1e-130 or > 1e130 (for panels spread over less than ~40 pitches), so coth is
      +-1 to machine precision and far-field points do not overflow.
    """
    k = np.pi / pitch
    centre = np.mean(zeta)
    a = -2.0 * k * (z - centre)
    a = np.clip(a.real, -300.0, 300.0) + 1j * a.imag
    e = np.exp(a) * np.exp(2.0 * k * (zeta - centre))
    w = z - zeta
    with np.errstate(divide="ignore", invalid="ignore"):
        r = k * (1.0 + e) / (1.0 - e) - 1.0 / w
    small = w.real**2 + w.imag**2 < (SERIES_RADIUS / k) ** 2
    u = k * w[small]
    u2 = u * u
    r[small] = k * u * (1.0 / 3.0 + u2 * (-1.0 / 45.0 + u2 * (2.0 / 945.0 - u2 / 4725.0)))
    return r


def panel_influence(points, starts, ends, pitch: float | None, self_panel=None):
    """Coefficients (c_a, c_b), complex (P, n): u - i v at points[p] = sum_j c_a[p,j] gamma_a[j]
    + c_b[p,j] gamma_b[j] for panels j from starts[j] to ends[j] (complex coordinates).

    pitch None: isolated kernel; otherwise the periodic kernel with period i*pitch.
    self_panel: optional int (P,) giving the panel on which points[p] lies (its midpoint), or -1.
    F = log(omega / (omega - L)) is evaluated as ln|.| + i arg(.) in real arithmetic; the
    principal branch of this single log is cut exactly on the panel.
    """
    z = np.asarray(points)[:, None]
    za = np.asarray(starts)[None, :]
    dz = np.asarray(ends)[None, :] - za
    length = np.abs(dz)
    tau = dz / length
    omega = (z - za) * np.conj(tau)
    xi, eta = omega.real, omega.imag
    log_r = 0.5 * np.log((xi**2 + eta**2) / ((xi - length) ** 2 + eta**2))
    arg = np.arctan2(-eta * length, xi * (xi - length) + eta**2)
    if self_panel is not None:
        rows = np.flatnonzero(np.asarray(self_panel) >= 0)
        arg[rows, np.asarray(self_panel)[rows]] = 0.0
    f = log_r + 1j * arg
    c_b = omega * f / length - 1.0
    c_a = f - c_b
    scale = 1.0 / (2j * np.pi * tau)
    c_a = c_a * scale
    c_b = c_b * scale
    if pitch is not None:
        # Gauss points zeta_q = z_a + t_q dz; weight L w_q; linear shape functions (1 - t), t.
        zq = za[..., None] + dz[..., None] * _GAUSS_T
        r = _periodic_remainder(z[..., None], zq, pitch) * (length[..., None] * _GAUSS_W)
        r = r / (2j * np.pi)
        c_a = c_a + r @ (1.0 - _GAUSS_T)
        c_b = c_b + r @ _GAUSS_T
    return c_a, c_b


def nodal_influence(points, nodes, pitch: float | None, self_panel=None) -> np.ndarray:
    """Complex (P, n+1) matrix K: u - i v at points = K @ gamma for nodal vortex densities gamma
    on the open chain of panels nodes[0] -> nodes[1] -> ... -> nodes[n]."""
    nodes = np.asarray(nodes)
    return nodal_from_panels(*panel_influence(points, nodes[:-1], nodes[1:], pitch, self_panel))


def nodal_from_panels(c_a: np.ndarray, c_b: np.ndarray) -> np.ndarray:
    """The nodal matrix K (P, n+1) of nodal_influence from the panel coefficients (c_a, c_b) of
    panel_influence: node k collects c_b of panel k-1 and c_a of panel k."""
    k = np.zeros((c_a.shape[0], c_a.shape[1] + 1), dtype=complex)
    k[:, :-1] += c_a
    k[:, 1:] += c_b
    return k
