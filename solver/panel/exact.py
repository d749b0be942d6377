"""Exact potential flows by conformal mapping of the exterior of a circle, for verification.

Both maps take the exterior of a circle |zeta - mu| = R to the flow region; the surface speed
is |dW/dzeta| / |dz/dzeta|, and the Kutta condition puts a stagnation point of the circle flow
at the circle point that maps to the trailing edge.

1. Karman-Trefftz airfoil (isolated). With q = (zeta - c)/(zeta + c), k = 2 - tau/pi
   (tau = TE wedge angle):
       z = k c (1 + q^k) / (1 - q^k),   dz/dzeta = 4 k^2 c^2 q^(k-1) / ((zeta + c)^2 (1 - q^k)^2),
   (the principal branch of q^k is cut on the real segment (-c, c), inside the circle;
   z ~ zeta at infinity). The circle passes through zeta_te = c, mu = c - R e^(i beta). Flow at
   speed V at angle alpha with circulation G (counter-clockwise positive):
       dW/dzeta = V [e^(-i alpha) - R^2 e^(i alpha) / (zeta - mu)^2] + G / (2 pi i (zeta - mu)),
       Kutta (dW/dzeta = 0 at zeta_te):  G = -4 pi R V sin(alpha - beta).

2. Cascade (staggered, cambered). With E = exp(-2 i lambda), a > 1 > b > 0:
       z = (S / 2 pi) [log(zeta + a) - log(a - zeta) + E log((zeta + b)/(zeta - b))],
       dz/dzeta = (S / 2 pi) [2 a / (a^2 - zeta^2) + E 2 b / (b^2 - zeta^2)].
   Going once round zeta = -+a changes z by +-i S: zeta = -a is far upstream (x -> -inf),
   zeta = +a far downstream, and the image of the circle is one blade of a cascade of pitch S
   along y (branch cuts: real axis beyond -+a, and (-b, b) inside the circle). Critical points
   (dz/dzeta = 0): zeta^2 = a b (b + a E)/(a + b E), |zeta| = sqrt(a b). Let zeta_te be the one
   with Re > 0 and mu = zeta_te (-offset + i camber). The circle R = (1 + rounding)|zeta_te - mu|
   encloses the other critical point and +-b; rounding = 0 would give a cusped TE at zeta_te,
   rounding > 0 a smooth TE of small radius whose rear stagnation point (the Kutta point
   zeta_k, where the ray mu -> zeta_te meets the circle) is the blade's TE point. With
   b = 1/a, offset = camber = rounding = 0 the circle |zeta| = 1 passes through both critical
   points and maps onto a slit: the flat-plate cascade (Weinig); rounding > 0 then gives thin
   ovals of thickness O(rounding).
   Since z ~ (S/2pi) log(zeta + a) near -a, a uniform upstream flow u1 - i v1 is a source/vortex
   A1 log(zeta + a), A1 = (S/2pi)(u1 - i v1); downstream A2 log(a - zeta), A2 = -(S/2pi)(u1 - i v2)
   (same u by continuity). The circle theorem adds their images at p' = mu + R^2/conj(p - mu)
   with strengths conj(A) and -conj(A) at mu; the net vortex at mu must cancel because zeta = inf
   is a regular point of the flow where dz/dzeta = O(zeta^-2), so dW/dzeta must be O(zeta^-2):
       dW/dzeta = A1/(zeta + a) + conj(A1)/(zeta - p1') + A2/(zeta - a) + conj(A2)/(zeta - p2'),
   which also gives the blade circulation G = S (v2 - v1). v2 enters linearly; the Kutta
   condition dW/dzeta(zeta_k) = F0 + v2 F1 = 0 (F0, F1 both tangent to the circle) gives
   v2 = -Re(F0 conj F1) / |F1|^2.

The flows are sampled at circle angles theta_te + 2 pi j / n, j = 0..n (n panels; the LE is
taken at the corner of least x), and normalised to the project convention (LE point at the
origin, axial extent of the corners 1, speeds V/V1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ExactFlow:
    """Exact surface speeds at the corner points of a blade, both surfaces LE -> TE."""

    suction: np.ndarray          # (N, 2)
    pressure: np.ndarray         # (M, 2)
    suction_speed: np.ndarray    # V/V1 at the suction points
    pressure_speed: np.ndarray   # V/V1 at the pressure points
    inlet_angle_deg: float
    exit_angle_deg: float
    pitch: float | None
    circulation: float           # Gamma / (V1 b), counter-clockwise positive


def _split(z_nodes, speed, inlet_angle_deg, exit_angle_deg, pitch, circulation):
    """Split circle-ordered nodes (counter-clockwise from the TE, closed) at the node of least x
    (the LE) into suction (upper) and pressure surfaces, LE -> TE, and normalise them to the LE
    at the origin and axial extent 1 (lengths, pitch and circulation scale; speeds do not)."""
    le = int(np.argmin(z_nodes.real))
    scale = 1.0 / np.ptp(z_nodes.real)
    z = (z_nodes - z_nodes[le]) * scale
    xy = np.c_[z.real, z.imag]
    return ExactFlow(suction=xy[le::-1], pressure=xy[le:], suction_speed=speed[le::-1],
                     pressure_speed=speed[le:], inlet_angle_deg=float(inlet_angle_deg),
                     exit_angle_deg=float(exit_angle_deg),
                     pitch=None if pitch is None else pitch * scale,
                     circulation=circulation * scale)


def _circle_angles(theta_te: float, n_panels: int) -> np.ndarray:
    """theta_te + 2 pi j / n, j = 0..n: n_panels + 1 corners, closed at the TE."""
    if int(n_panels) != n_panels or n_panels < 6:
        raise ValueError(f"n_panels={n_panels!r}: must be an integer >= 6")
    return theta_te + 2.0 * np.pi * np.arange(n_panels + 1) / n_panels


@dataclass(frozen=True)
class KarmanTrefftz:
    """Karman-Trefftz map; c = 1, circle centre mu (Re mu < 0), TE angle tau_deg > 0."""

    mu: complex = -0.08 + 0.08j
    tau_deg: float = 10.0

    @property
    def k(self) -> float:
        return 2.0 - np.radians(self.tau_deg) / np.pi

    @property
    def radius(self) -> float:
        return abs(1.0 - self.mu)

    def z(self, zeta):
        qk = ((zeta - 1.0) / (zeta + 1.0)) ** self.k
        return self.k * (1.0 + qk) / (1.0 - qk)

    def dz(self, zeta):
        q = (zeta - 1.0) / (zeta + 1.0)
        return 4.0 * self.k**2 * q ** (self.k - 1.0) / ((zeta + 1.0) ** 2 * (1.0 - q**self.k) ** 2)

    def dw(self, zeta, alpha_deg: float):
        """dW/dzeta for unit onset speed at alpha_deg with the Kutta circulation."""
        alpha = np.radians(alpha_deg)
        beta = np.angle(1.0 - self.mu)
        circ = -4.0 * np.pi * self.radius * np.sin(alpha - beta)
        w = zeta - self.mu
        return (np.exp(-1j * alpha) - self.radius**2 * np.exp(1j * alpha) / w**2
                + circ / (2j * np.pi * w)), circ

    def flow(self, n_panels: int, alpha_deg: float) -> ExactFlow:
        """Exact surface speed at n_panels + 1 corners (TE speed 0: a wedge TE stagnates)."""
        theta = _circle_angles(np.angle(1.0 - self.mu), n_panels)
        zeta = self.mu + self.radius * np.exp(1j * theta)
        zeta[[0, -1]] = 1.0
        dw, circ = self.dw(zeta, alpha_deg)
        speed = np.zeros(n_panels + 1)
        speed[1:-1] = np.abs(dw[1:-1]) / np.abs(self.dz(zeta[1:-1]))
        return _split(self.z(zeta), speed, alpha_deg, alpha_deg, None, circ)


@dataclass(frozen=True)
class CascadeMap:
    """Cascade map of the module docstring (pitch S and all lengths in map units before the
    normalisation of flow(); stagger_deg = lambda: the flat-plate limit lies at -lambda to the
    x axis). The defaults give a turbine-like blade, pitch/axial chord 1.44, turning 20 -> -55.9
    deg."""

    pitch: float = 2.0
    a: float = 1.6
    b: float = 0.5
    stagger_deg: float = 30.0
    offset: float = 0.12
    camber: float = 0.6
    rounding: float = 0.03

    @property
    def e(self) -> complex:
        return np.exp(-2j * np.radians(self.stagger_deg))

    @property
    def zeta_te(self) -> complex:
        root = np.sqrt(self.a * self.b * (self.b + self.a * self.e) / (self.a + self.b * self.e))
        return root if root.real > 0 else -root

    @property
    def mu(self) -> complex:
        return self.zeta_te * (-self.offset + 1j * self.camber)

    @property
    def radius(self) -> float:
        return abs(self.zeta_te - self.mu) * (1.0 + self.rounding)

    @property
    def zeta_kutta(self) -> complex:
        """Circle point on the ray mu -> zeta_te: the TE, where the Kutta condition applies."""
        ray = self.zeta_te - self.mu
        return self.mu + self.radius * ray / abs(ray)

    def check(self) -> None:
        """Raise ValueError unless +-b and -zeta_te lie inside the circle and +-a outside."""
        inside = np.abs(np.array([self.b, -self.b, -self.zeta_te]) - self.mu) < self.radius
        outside = np.abs(np.array([self.a, -self.a]) - self.mu) > self.radius
        if not (inside.all() and outside.all()):
            raise ValueError(f"CascadeMap {self!r}: circle must enclose +-b and -zeta_te and "
                             "exclude +-a")

    def z(self, zeta):
        return self.pitch / (2.0 * np.pi) * (np.log(zeta + self.a) - np.log(self.a - zeta)
                                             + self.e * np.log((zeta + self.b) / (zeta - self.b)))

    def dz(self, zeta):
        return self.pitch / (2.0 * np.pi) * (2.0 * self.a / (self.a**2 - zeta**2)
                                             + self.e * 2.0 * self.b / (self.b**2 - zeta**2))

    def dw(self, zeta, u1: float, v1: float, v2: float):
        """dW/dzeta for upstream velocity (u1, v1) and downstream (u1, v2)."""
        k = self.pitch / (2.0 * np.pi)
        total = 0.0
        for strength, p in ((k * (u1 - 1j * v1), -self.a), (-k * (u1 - 1j * v2), self.a)):
            image = self.mu + self.radius**2 / np.conj(p - self.mu)
            total = total + strength / (zeta - p) + np.conj(strength) / (zeta - image)
        return total

    def kutta_v2(self, u1: float, v1: float) -> float:
        """Downstream tangential velocity v2 from the Kutta condition at zeta_kutta."""
        f0 = self.dw(self.zeta_kutta, u1, v1, 0.0)
        f1 = self.dw(self.zeta_kutta, u1, v1, 1.0) - f0
        return float(-(f0 * np.conj(f1)).real / abs(f1) ** 2)

    def flow(self, n_panels: int, inlet_angle_deg: float) -> ExactFlow:
        """Exact surface speed V/V1 at n_panels + 1 corners (rounding > 0: the TE is a smooth
        rear stagnation point)."""
        if not self.rounding > 0.0:
            raise ValueError(f"rounding={self.rounding!r}: flow() needs a rounded TE (> 0)")
        self.check()
        u1, v1 = np.cos(np.radians(inlet_angle_deg)), np.sin(np.radians(inlet_angle_deg))
        v2 = self.kutta_v2(u1, v1)
        theta = _circle_angles(np.angle(self.zeta_kutta - self.mu), n_panels)
        zeta = self.mu + self.radius * np.exp(1j * theta)
        zeta[[0, -1]] = self.zeta_kutta
        speed = np.zeros(n_panels + 1)
        speed[1:-1] = np.abs(self.dw(zeta[1:-1], u1, v1, v2)) / np.abs(self.dz(zeta[1:-1]))
        return _split(self.z(zeta), speed, inlet_angle_deg,
                      np.degrees(np.arctan2(v2, u1)), self.pitch, self.pitch * (v2 - v1))


def max_speed_error(result, flow: ExactFlow, x_max: float) -> float:
    """max |V_panel - V_exact| / V1 over the corners of both surfaces with x < x_max.

    result: a solve.PanelResult computed on flow.suction / flow.pressure.
    """
    errors = [np.abs(surf.v_over_v1 - exact)[pts[:, 0] < x_max]
              for surf, exact, pts in ((result.suction, flow.suction_speed, flow.suction),
                                       (result.pressure, flow.pressure_speed, flow.pressure))]
    return float(np.concatenate(errors).max())
