"""A designed trailing edge with thickness: a circular or elliptical arc joined G2 to both surfaces.

Inputs (bladegen.spec.TrailingEdgeSpec): the thickness t [b], the shape ("circle" or "ellipse")
and, for an ellipse, its ratio q = semi-major / semi-minor axis. The surfaces' trailing-edge point
P (default (1, tan(stagger))) and their end angles beta_s, beta_p (unit directions d_s, d_p,
travelling LE -> TE) stay the design inputs; "wedge" (t = 0) is the paper's sharp edge.

Construction, in the frame of the bisector of the end directions
    e = (d_s + d_p) / |d_s + d_p|,   e_n = (-e_y, e_x)   (e_n points to the suction side):
- the ellipse has semi-minor axis r = t/2 across e and semi-major axis a = q r along e, and its
  downstream tip is P: centre c = P - a e, points E(phi) = c + a cos(phi) e + r sin(phi) e_n
  (a circle for q = 1: centre P - r e, radius r);
- each surface ends where the ellipse's tangent is its end angle. With d = alpha_u e + alpha_v e_n
  the suction surface joins at phi_s = atan2(alpha_u / a, -alpha_v / r) (in (0, pi), the arc then
  runs clockwise, phi decreasing to the tip phi = 0) and the pressure surface at
  phi_p = atan2(-alpha_u / a, alpha_v / r) (in (-pi, 0), phi increasing to 0);
- the quartic spline of each surface ends at its join point J = E(phi_j) with the end angle beta
  (unchanged) and with the ellipse's curvature there,
      C_j = -+ a r / (a^2 sin^2 phi_j + r^2 cos^2 phi_j)^(3/2)   (- suction, + pressure side),
  matched by the end condition (bladegen.quartic.matched_end_scale); so the join is G2: position,
  tangent and curvature continuous (the slope of curvature jumps to the ellipse's);
- each surface's last part is its half of the arc, phi from phi_j to 0, phi = phi_j (1 - u),
  u in [0, 1]: both surfaces end at P, the tip, and the blade is one closed curve.
The thickness t is the ellipse's width across e; for a circle it is its diameter, the distance
between the two join points only when the wedge angle is zero.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import CaseError

SHAPES = ("wedge", "circle", "ellipse")
"""Trailing-edge shapes: the paper's sharp wedge, a circular or an elliptical arc."""


def unit_deg(angle_deg: float) -> np.ndarray:
    """(cos b, sin b) of an angle in degrees."""
    b = math.radians(angle_deg)
    return np.array([math.cos(b), math.sin(b)])


@dataclass(frozen=True)
class TrailingEdgeEllipse:
    """The trailing-edge ellipse (a circle when a == r) in the bisector frame (module text)."""

    tip: np.ndarray
    """P, the trailing-edge point: the ellipse's downstream tip on e [b]."""
    axis: np.ndarray
    """e, unit bisector of the surfaces' end directions."""
    semi_minor: float
    """r = t / 2 [b], across e."""
    semi_major: float
    """a = q r [b], along e."""

    @classmethod
    def build(cls, tip, thickness: float, ratio: float, suction_angle: float, pressure_angle: float,
              source: str = "case.toml") -> TrailingEdgeEllipse:
        """The ellipse of thickness t and ratio q whose tip is P, on the bisector of the end angles."""
        d_s, d_p = unit_deg(suction_angle), unit_deg(pressure_angle)
        bisector = d_s + d_p
        if np.linalg.norm(bisector) < 1e-9:
            raise CaseError(f"{source}: [trailing_edge]: the end angles {suction_angle:g} and {pressure_angle:g} deg "
                            f"point opposite ways; they have no bisector to lay a trailing edge on")
        axis = bisector / np.linalg.norm(bisector)
        ellipse = cls(np.asarray(tip, dtype=float), axis, 0.5 * thickness, 0.5 * thickness * ratio)
        ellipse.join_angle("suction", suction_angle, source)
        ellipse.join_angle("pressure", pressure_angle, source)
        return ellipse

    @property
    def normal(self) -> np.ndarray:
        """e_n: e turned by +90 deg (towards the suction side of a clockwise-turning blade)."""
        return np.array([-self.axis[1], self.axis[0]])

    @property
    def centre(self) -> np.ndarray:
        """c = P - a e [b]."""
        return self.tip - self.semi_major * self.axis

    def derivatives(self, phi, order: int = 3) -> list[np.ndarray]:
        """E(phi) and its phi-derivatives up to ``order``, each (..., 2)."""
        phi = np.asarray(phi, dtype=float)[..., None]
        cos, sin = np.cos(phi), np.sin(phi)
        a, r, e, n = self.semi_major, self.semi_minor, self.axis, self.normal
        terms = [(cos, sin), (-sin, cos), (-cos, -sin), (sin, -cos)]
        out = [self.centre + a * cos * e + r * sin * n]
        out += [a * cu * e + r * cv * n for cu, cv in terms[1:order + 1]]
        return out

    def offset_frame(self, phi, shift=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
        """(Q, n): points of the ellipse moved by ``shift`` and their unit outward normals, each (..., 2);
        the throat solver's target (bladegen.throat.place_throat_node_on_arc)."""
        point, tangent = self.derivatives(phi, 1)
        normal = np.stack([tangent[..., 1], -tangent[..., 0]], axis=-1)  # E' turned by -90 deg: outward
        return point + np.asarray(shift, dtype=float), normal / np.linalg.norm(normal, axis=-1, keepdims=True)

    def curvature(self, phi, side: str) -> np.ndarray:
        """Signed curvature C [1/b] on the arc travelled from ``side``'s join to the tip:
        -a r / (a^2 sin^2 phi + r^2 cos^2 phi)^(3/2) on the suction side (clockwise), + on the pressure side."""
        phi = np.asarray(phi, dtype=float)
        a, r = self.semi_major, self.semi_minor
        magnitude = a * r / (a**2 * np.sin(phi) ** 2 + r**2 * np.cos(phi) ** 2) ** 1.5
        return -magnitude if side == "suction" else magnitude

    def join_angle(self, side: str, end_angle: float, source: str = "case.toml") -> float:
        """phi_j where the surface ``side`` with end angle beta joins the arc (module text)."""
        d = unit_deg(end_angle)
        alpha_u, alpha_v = float(d @ self.axis), float(d @ self.normal)
        a, r = self.semi_major, self.semi_minor
        phi = math.atan2(alpha_u / a, -alpha_v / r) if side == "suction" else math.atan2(-alpha_u / a, alpha_v / r)
        converging = alpha_v < 0.0 if side == "suction" else alpha_v > 0.0
        if not (alpha_u > 0.0 and converging):
            raise CaseError(f"{source}: [{side}] end_angle = {end_angle:g}: a rounded trailing edge needs surfaces "
                            f"that converge towards it (suction end angle below the pressure end angle for a "
                            f"clockwise-turning blade); these end angles open the trailing edge instead")
        return phi


@dataclass(frozen=True)
class TrailingEdgeArc:
    """One surface's half of the trailing-edge arc: phi = phi_j (1 - u), u in [0, 1], join -> tip."""

    ellipse: TrailingEdgeEllipse
    side: str
    """"suction" or "pressure"."""
    join_phi: float
    """phi_j [rad]."""

    def derivatives(self, u, order: int = 3) -> list[np.ndarray]:
        """Position and u-derivatives up to ``order``: d^k E / du^k = (-phi_j)^k E^(k)(phi)."""
        u = np.asarray(u, dtype=float)
        rate = -self.join_phi
        d = self.ellipse.derivatives(self.join_phi * (1.0 - u), order)
        return [d[k] * rate**k for k in range(order + 1)]

    @property
    def join(self) -> np.ndarray:
        """J = E(phi_j), where the surface's spline ends [b]."""
        return self.ellipse.derivatives(self.join_phi, 0)[0]

    @property
    def join_curvature(self) -> float:
        """C_j: the arc's curvature at the join, the spline's end curvature [1/b]."""
        return float(self.ellipse.curvature(self.join_phi, self.side))


def arcs(ellipse: TrailingEdgeEllipse, suction_angle: float, pressure_angle: float) -> dict[str, TrailingEdgeArc]:
    """Both surfaces' arcs {"suction": ..., "pressure": ...}."""
    return {side: TrailingEdgeArc(ellipse, side, ellipse.join_angle(side, angle))
            for side, angle in (("suction", suction_angle), ("pressure", pressure_angle))}



RAMP_LENGTH = 0.035
"""L |C_j|: the length of a curvature ramp (below) in units of the arc's radius of curvature at the
join [-]; the ramp turns the surface by about half of it [rad] (1.0 deg), and the flow's closure
(bladegen.blade.close_designed), which starts where |C| has climbed to 5 % of |C_j|, early in the
ramp, leaves the surface at about that angle to the end angle. Measured (Euler coarse, exit Mach
0.8): 0.2 (5.7 deg) turned the fitted real A2 file's closure 2.2 deg and its exit angle 0.51 deg
from the file's; 0.035: 0.01 deg. B1_round_te converged in 28 iterations with 0.2, 21 with 0.035."""


@dataclass(frozen=True)
class CurvatureRamp:
    """The end of a surface that bends away from its arc before the join (no matched end scale,
    bladegen.quartic.matched_end_scale): a quintic X(xi), xi in [0, 1], from B to the join J, whose
    curvature climbs from the spline's at B to the arc's at J.

    In the frame of the join (t_n = (cos beta, sin beta), n_n = t_n turned by +90 deg, origin J) it is
    the graph y(x), x = L (xi - 1) in [-L, 0], with
        d2y/dx2 = c + (C_j - c) (3 xi^2 - 2 xi^3),   y(0) = dy/dx(0) = 0,
    so J, the end angle and C_j are met exactly (G2 with the arc; the smoothstep's slope is zero at J,
    so with a circle even dC/ds is continuous there) and y'' rises monotonically from c. X(xi) =
    J + x t_n + y n_n is a polynomial of degree 5 in xi. At B the curve has the angle beta +
    atan(y'(-L)) and the curvature c / (1 + y'(-L)^2)^(3/2), where the surface's spline ends (G2: its
    end angle and, by the matched end scale, its end curvature there). The ramp turns the surface by
    int y'' dx = L (c + C_j) / 2: the spline ends turned the other way by that much, so the inflection
    the concave surface needs to meet the convex arc is inside the ramp and the spline itself only
    bends by a few degrees more over its last segment (no S-bend carrying the surface outwards)."""

    coefficients: np.ndarray
    """(6, 2) a_k of X(xi) = sum_k a_k xi^k [b]."""
    length: float
    """L [b]: the ramp's extent along t_n."""

    @property
    def start(self) -> np.ndarray:
        """B = X(0), where the spline ends [b]."""
        return self.coefficients[0]

    @property
    def start_angle(self) -> float:
        """The direction of X'(0) [deg]."""
        d = self.coefficients[1]
        return math.degrees(math.atan2(d[1], d[0]))

    @property
    def start_curvature(self) -> float:
        """C at B: (X' x X'') / |X'|^3 at xi = 0 [1/b]."""
        d1, d2 = self.coefficients[1], 2.0 * self.coefficients[2]
        return float((d1[0] * d2[1] - d1[1] * d2[0]) / np.linalg.norm(d1) ** 3)


def _ramp_polynomial(c: float, c_j: float) -> list[float]:
    """p_0..p_5 of p(xi) = y / L^2, p'' = c + (C_j - c) (3 xi^2 - 2 xi^3), p(1) = p'(1) = 0, in float
    arithmetic: the second integral of the coefficients (c, 0, 3 d, -2 d), d = C_j - c, divided by k + 1
    twice, minus p(1) + p'(1) (xi - 1), both by Horner's rule at 1, as numpy.polynomial.Polynomial's integ,
    __call__ and deriv do them (the same numbers bit for bit, at a tenth of the cost)."""
    d = c_j - c
    p0, p1, p2, p3, p4, p5 = 0.0, 0.0, c / 2, 0.0, (3.0 * d / 3) / 4, (-2.0 * d / 4) / 5
    at_one = p0 + (p1 + (p2 + (p3 + (p4 + p5))))
    slope_at_one = p1 + (2 * p2 + (3 * p3 + (4 * p4 + 5 * p5)))
    return [(p0 - at_one) + slope_at_one, p1 - slope_at_one, p2, p3, p4, p5]


def curvature_ramp(arc: TrailingEdgeArc, end_angle: float, start_second_derivative: float,
                   length: float) -> CurvatureRamp:
    """The CurvatureRamp to ``arc``'s join with end angle beta, y''(-L) = c (``start_second_derivative``,
    [1/b]) and extent L = ``length`` [b] (class text)."""
    c, c_j = float(start_second_derivative), arc.join_curvature
    t_n = unit_deg(end_angle)
    n_n = np.array([-t_n[1], t_n[0]])
    a = np.outer(length**2 * np.array(_ramp_polynomial(c, c_j)), n_n)
    a[0] += arc.join - length * t_n
    a[1] += length * t_n
    return CurvatureRamp(a, float(length))
