"""Throat placement: put a suction node on the throat circle, with the surface perpendicular there.

The throat is the shortest distance o from the pressure-side trailing edge of the blade above,
centre c = P4p + (0, S), to the suction surface. The node P_k (the paper's P3s) is placed on the
circle P_k = c + o (cos theta, sin theta) such that the spline tangent at P_k is perpendicular to
the radius: f_k . (P_k - c) = 0.

For fixed end-segment lengths A the eq. 11 solution is linear in the nodes, so the tangent is
f_k = r + kappa P_k with r and kappa independent of P_k (kappa = G[f_k row, k]). The condition
becomes (r + kappa c) . e(theta) + kappa o = 0, i.e. |v| cos(theta - phi) = -kappa o with
v = r + kappa c: two closed-form roots theta = phi +- arccos(-kappa o / |v|); the one nearest the
starting guess is taken. The outer loop is the fixed point in A (as for any quartic spline), so
the placement always terminates: it converges, or it stops with a clear error when the circle
holds no perpendicular point (|kappa o| > |v|) or A does not settle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .errors import ThroatError
from .quartic import (
    boundary_values,
    end_directions,
    end_scales,
    fit_coefficients,
    node_derivatives,
    segment_coefficients,
    system_matrices,
)
from .polycurve import gauss_legendre


@dataclass(frozen=True)
class ThroatPlacement:
    nodes: np.ndarray  # (..., n, 2) with node k on the throat circle
    coefficients: np.ndarray  # spline coefficients (..., n-1, 5, 2)
    angle: np.ndarray  # circle angle theta of the placed node [rad]
    a_start: np.ndarray
    a_end: np.ndarray
    iterations: int
    valid: np.ndarray  # bool (...): False where no perpendicular point exists


def _other_nodes_term(nodes, k):
    """G[f_k row] applied to the nodes other than k (..., 2): the part of r that node k's move leaves."""
    _, g, _ = system_matrices(nodes.shape[-2])
    others = nodes.copy()
    others[..., k, :] = 0.0
    return np.einsum("j,...jd->...d", g[2 * k], others)


def _perpendicular_angle(nodes, k, centre, radius, bc, guess_angle, fixed=None):
    """Closed-form circle angle for fixed boundary values bc = (r'(P1), r''(P1), r'(Pn)), or
    their stack (..., 3, 2); `fixed`: _other_nodes_term of the nodes, when known."""
    n = nodes.shape[-2]
    _, g, h = system_matrices(n)
    row = 2 * k
    kappa = g[row, k]
    fixed = _other_nodes_term(nodes, k) if fixed is None else fixed
    r = fixed + np.einsum("j,...jd->...d", h[row], bc if isinstance(bc, np.ndarray) else np.stack(bc, axis=-2))
    v = r + kappa * centre
    norm_v = np.linalg.norm(v, axis=-1)
    cosine = -kappa * radius / norm_v
    valid = np.abs(cosine) <= 1.0
    phi = np.arctan2(v[..., 1], v[..., 0])
    offset = np.arccos(np.clip(cosine, -1.0, 1.0))
    plus, minus = phi + offset, phi - offset  # the root nearer the guess (the first on a tie)
    guess_angle = np.asarray(guess_angle)
    nearer_minus = np.abs(np.angle(np.exp(1j * (minus - guess_angle)))) < np.abs(np.angle(np.exp(1j * (plus - guess_angle))))
    return np.where(nearer_minus, minus, plus), valid


def place_throat_node(
    nodes,
    k: int,
    centre,
    radius: float,
    start_angle,
    start_curvature,
    end_angle,
    tolerance: float = 1e-14,
    max_iterations: int = 200,
    raise_on_failure: bool = True,
    end_curvature=None,
) -> ThroatPlacement:
    """Move node k (0-based, interior) of nodes (..., n, 2) onto the throat circle, perpendicular.

    The given node is the starting guess; the root nearest to it is returned. Batched over the
    leading axes; with raise_on_failure=False, sets without a solution are flagged in `valid`.
    ``end_curvature``: the curvature at Pn of a rounded trailing edge (bladegen.quartic.fit_quartic).
    A circular trailing edge of radius r on the blade above is a throat circle of radius o + r about
    its centre: the shortest distance to the arc is then o along the radius.
    """
    nodes = np.array(nodes, dtype=float)
    n = nodes.shape[-2]
    if not 0 < k < n - 1:
        raise ThroatError(f"throat node index {k + 1} must be an interior node (2..{n - 1})")
    centre = np.asarray(centre, dtype=float)
    guess = np.arctan2(nodes[..., k, 1] - centre[..., 1], nodes[..., k, 0] - centre[..., 0])
    a_start = np.linalg.norm(nodes[..., 1, :] - nodes[..., 0, :], axis=-1)
    a_end = np.linalg.norm(nodes[..., -1, :] - nodes[..., -2, :], axis=-1)
    angle = guess
    valid = np.ones(guess.shape, dtype=bool)
    directions, fixed = end_directions(start_angle, end_angle), _other_nodes_term(nodes, k)  # fixed in the loop
    _, g, h = system_matrices(n)
    ends = [0, 1, n - 2, n - 1]  # the pass needs the end segments only: P1-P2 and Pn-1-Pn (and one between)
    for iteration in range(1, max_iterations + 1):  # noqa: B007 - the count is reported after the loop
        bc = np.stack(boundary_values(start_angle, start_curvature, end_angle, a_start, a_end, directions), axis=-2)
        angle, ok = _perpendicular_angle(nodes, k, centre, radius, bc, angle, fixed)
        valid &= ok
        nodes[..., k, :] = centre + radius * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        z = g @ nodes + h @ bc  # node_derivatives
        coefficients = segment_coefficients(nodes[..., ends, :], z[..., 0::2, :][..., ends, :], z[..., 1::2, :][..., ends, :])
        new_start, new_end = end_scales(coefficients, nodes, start_angle, start_curvature, end_angle, a_start,
                                        end_curvature)
        change = np.maximum(np.abs(new_start - a_start) / new_start, np.abs(new_end - a_end) / new_end)
        a_start, a_end = new_start, new_end
        if np.all(change[valid] < tolerance) if np.any(valid) else True:
            break
    else:
        valid &= change < tolerance
    if raise_on_failure and not np.all(valid):
        raise ThroatError(
            f"no point on the throat circle (radius o = {radius:.6g} about ({centre[..., 0].ravel()[0]:.6g}, "
            f"{centre[..., 1].ravel()[0]:.6g})) makes the suction spline perpendicular to the throat line "
            f"with these suction inputs; change the throat (o/S), the suction end angle or the other nodes"
        )
    bc = boundary_values(start_angle, start_curvature, end_angle, a_start, a_end, directions)
    angle, _ = _perpendicular_angle(nodes, k, centre, radius, bc, angle, fixed)
    nodes[..., k, :] = centre + radius * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    coefficients = segment_coefficients(nodes, *node_derivatives(nodes, *bc))
    return ThroatPlacement(nodes, coefficients, angle, a_start, a_end, iteration, valid)


NEWTON_STEP = 1e-7
"""Relative step h / A of the forward differences of the arc placement's fixed-point map (place_throat_node_on_arc)."""


ROUND_OFF = 1e-12
"""A change |Phi(A) - A| / Phi(A) below this that a Newton step no longer lowers is the map's own round-off: the
placement has settled (place_throat_node_on_arc). The map's end scale sqrt((t_n x s_n(0)) / Cn) is a difference of
terms some 1e3 times its size; measured on the 298 placements of the real B2 file's joined fit, the plain pass stalled
at changes of 1.1e-14 .. 1.1e-13 in 35 of them (200 passes, then "does not settle"), 1e-14 being the tolerance."""


class _OffsetPlacement:
    """One pass of place_throat_node_on_arc's fixed point, A = (A1, An) -> Phi(A), batched over rows of A (m, 2).

    For fixed A the boundary values bc are fixed and the spline tangent at node k is f_k = v + kappa P_k,
    v = G[f_k row] (nodes but k) + H[f_k row] bc. Node k goes to the offset point Q(phi) + o n(phi)
    where (v + kappa (Q + o n)) . n = 0 (the root nearest the guess). On a circle of radius R about c,
    Q + o n = c + (R + o) n and n is the unit vector at the angle theta = phi + alpha (alpha the angle of
    the axis e), so the condition is
        |w| cos(theta - psi) = -kappa (R + o),   w = v + kappa c,   psi the angle of w:
    two closed-form roots theta = psi +- arccos(-kappa (R + o) / |w|). On an ellipse the root is Brent's
    (bladegen.roots) in the sampled bracket nearest the guess, on scalar float evaluations. Then
    Phi(A) = (the first segment's arc length A1', the end scale matched to the end curvature
    Cn with A1', sqrt((t_n x s_n(An = 0)) / Cn)), as bladegen.quartic.end_scales. Only the rows f1, s1,
    f2, f_k and s_n of z = G nodes + H bc are needed, each the fixed nodes' part plus G[row, k] P_k plus
    H[row, 0] A1 t1 + H[row, 1] A1^2 C1 n1 + H[row, 2] An tn; the first segment's r'(u) at the
    Gauss-Legendre points is linear in (P2 - P1, f1, s1, f2) (eq. 10)."""

    def __init__(self, nodes, k, ellipse, shift, throat, start_angle, start_curvature, end_angle, end_curvature,
                 samples):
        n = nodes.shape[0]
        _, g, h = system_matrices(n)
        rows = [0, 1, 2, 2 * k, 2 * n - 1]  # f1, s1, f2, f_k, s_n
        others = nodes.copy()
        others[k] = 0.0
        t1, n1, tn = (np.asarray(d, dtype=float) for d in end_directions(start_angle, end_angle))
        self.fixed, self.node_weight = g[rows] @ others, g[rows, k][:, None]  # (5, 2), (5, 1)
        self.by_start = h[rows, 0][:, None] * t1  # (5, 2): the rows' parts per A1, A1^2 and An
        self.by_start2 = h[rows, 1][:, None] * (float(start_curvature) * n1)
        self.by_end = h[rows, 2][:, None] * tn
        self.kappa, self.tn, self.end_curvature = float(g[2 * k, k]), tn, float(end_curvature)
        speed, self.weights = _first_segment_speed()
        self.speed_by_z = speed[:, 1:]  # (24, 3): r'(u_q) per f1, s1, f2
        self.speed_by_chord = speed[:, :1]  # (24, 1): per P2 - P1
        self.chord = None if k == 1 else nodes[1] - nodes[0]  # P2 - P1, unless P2 is node k
        self.chord_speed = None if k == 1 else self.speed_by_chord * self.chord
        self.first = nodes[0].copy()
        self.ellipse, self.shift, self.throat = ellipse, np.asarray(shift, dtype=float), float(throat)
        self.centre = ellipse.centre + self.shift
        self.circle = ellipse.semi_major == ellipse.semi_minor
        self.axis_angle = math.atan2(float(ellipse.axis[1]), float(ellipse.axis[0]))
        if not self.circle:
            self.phi_grid = np.linspace(-np.pi, np.pi, samples)
            q_grid, self.n_grid = ellipse.offset_frame(self.phi_grid, self.shift)
            self.offset_grid = q_grid + self.throat * self.n_grid

    def guess(self, node) -> float:
        """The starting angle phi: the offset curve's point nearest the given node (exact on a circle, else
        the nearest sample)."""
        if self.circle:
            d = node - self.centre
            return math.atan2(float(d[1]), float(d[0])) - self.axis_angle
        return float(self.phi_grid[np.argmin(np.linalg.norm(self.offset_grid - node, axis=-1))])

    def rows(self, a):
        """The rows f1, s1, f2, f_k, s_n of z without node k's part, (m, 5, 2), for rows (A1, An) of a (m, 2)."""
        a1, an = a[:, :1, None], a[:, 1:, None]
        return self.fixed + a1 * self.by_start + a1 * a1 * self.by_start2 + an * self.by_end

    def angles(self, v, guess: float) -> tuple[np.ndarray, np.ndarray]:
        """(phi (m,), node k (m, 2)) for the fixed tangent parts v (m, 2); NaN where no root exists."""
        if self.circle:
            w = v + self.kappa * self.centre
            reach = self.ellipse.semi_minor + self.throat
            with np.errstate(invalid="ignore"):
                offset = np.arccos(-self.kappa * reach / np.hypot(w[:, 0], w[:, 1]))
            psi = np.arctan2(w[:, 1], w[:, 0]) - self.axis_angle
            plus, minus = psi + offset, psi - offset  # the root nearer the guess (the first on a tie)
            phi = np.where(np.abs(_wrapped(minus - guess)) < np.abs(_wrapped(plus - guess)), minus, plus)
            theta = phi + self.axis_angle
            return phi, self.centre + reach * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        phi = np.array([self._ellipse_root(row, guess) for row in v])
        points = np.full((phi.size, 2), np.nan)
        found = np.isfinite(phi)
        if np.any(found):
            q, normal = self.ellipse.offset_frame(phi[found], self.shift)
            points[found] = q + self.throat * normal
        return phi, points

    def _ellipse_root(self, v, guess: float) -> float:
        """phi of (v + kappa (Q + o n)) . n = 0 nearest the guess on an ellipse, NaN without a sign change."""
        from .roots import bracketed_root

        values = np.sum((v + self.kappa * self.offset_grid) * self.n_grid, axis=-1)
        brackets = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
        if not len(brackets):
            return math.nan
        middle = 0.5 * (self.phi_grid[brackets] + self.phi_grid[brackets + 1])  # brackets are one grid step wide
        i = brackets[np.argmin(np.abs(_wrapped(middle - guess)))]
        (cx, cy), (ex, ey), (nx, ny) = self.centre.tolist(), self.ellipse.axis.tolist(), self.ellipse.normal.tolist()
        a, r, o, kappa = self.ellipse.semi_major, self.ellipse.semi_minor, self.throat, self.kappa
        vx, vy = float(v[0]), float(v[1])

        def g(phi: float) -> float:
            cos, sin = math.cos(phi), math.sin(phi)
            tx, ty = -a * sin * ex + r * cos * nx, -a * sin * ey + r * cos * ny
            length = math.hypot(tx, ty)
            normal_x, normal_y = ty / length, -tx / length
            qx, qy = cx + a * cos * ex + r * sin * nx, cy + a * cos * ey + r * sin * ny
            return (vx + kappa * (qx + o * normal_x)) * normal_x + (vy + kappa * (qy + o * normal_y)) * normal_y

        return bracketed_root(g, float(self.phi_grid[i]), float(self.phi_grid[i + 1]), xtol=1e-15)

    def __call__(self, a, guess: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Phi(A) (m, 2), phi (m,), node k (m, 2)) for the rows of a (m, 2); NaN where no node exists."""
        z = self.rows(a)
        phi, point = self.angles(z[:, 3], guess)
        z = z + self.node_weight * point[:, None, :]
        speed = self.speed_by_z @ z[:, :3]  # (m, 24, 2): r'(u_q) of the first segment
        speed += self.speed_by_chord * (point - self.first)[:, None, :] if self.chord is None else self.chord_speed
        a_start = np.hypot(speed[..., 0], speed[..., 1]) @ self.weights
        s_n = (z[:, 4] - a[:, 1:] * self.by_end[4] + (a_start - a[:, 0])[:, None] * self.by_start[4]
               + (a_start**2 - a[:, 0] ** 2)[:, None] * self.by_start2[4])  # with A1' and An = 0
        cross = self.tn[0] * s_n[:, 1] - self.tn[1] * s_n[:, 0]
        with np.errstate(invalid="ignore"):
            return np.stack([a_start, np.sqrt(cross / self.end_curvature)], axis=1), phi, point


@lru_cache(maxsize=1)
def _first_segment_speed() -> tuple[np.ndarray, np.ndarray]:
    """(S (24, 4), w (24,)): r'(u_q) = S @ (P2 - P1, f1, s1, f2) for a segment of eq. 10 at the 24
    Gauss-Legendre points u_q of bladegen.polycurve.segment_lengths, and their weights."""
    u, weights = gauss_legendre(24)
    basis = np.arange(5) * u[:, None] ** np.maximum(np.arange(5) - 1, 0)  # (24, 5): d/du of u^k, k = 0..4
    coefficients = np.array([[0.0, 0.0, 0.0, 0.0],  # a0 .. a4 of eq. 10 per (P2 - P1, f1, s1, f2)
                             [0.0, 1.0, 0.0, 0.0],
                             [0.0, 0.0, 0.5, 0.0],
                             [4.0, -3.0, -1.0, -1.0],
                             [-3.0, 2.0, 0.5, 1.0]])
    return basis @ coefficients, weights


def _wrapped(angle):
    """Angles wrapped to [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def place_throat_node_on_arc(nodes, k: int, ellipse, shift, throat: float, start_angle, start_curvature,
                             end_angle, end_curvature, tolerance: float = 1e-14, max_iterations: int = 100,
                             samples: int = 721) -> tuple[ThroatPlacement, np.ndarray]:
    """Node k on the offset at distance o of the facing blade's trailing-edge arc (one blade, not batched).

    The arc is ``ellipse`` (bladegen.trailing_edge.TrailingEdgeEllipse) moved by ``shift`` (the blade
    above). The shortest distance from P_k to the arc is o along n(Q) when P_k = Q + o n and the spline
    is perpendicular to n there; for fixed A that is a root in phi (_OffsetPlacement: closed form on a
    circle; on an ellipse sampled at ``samples`` angles, then Brent's method), the one nearest the
    given node. A = (A1, An) is the fixed point A = Phi(A) of the placed spline's first-segment length
    and matched end scale, solved by Newton's method on Phi(A) - A with Phi's Jacobian by forward
    differences (step NEWTON_STEP A, the three maps as one batch): a step that does not lower the change
    |Phi(A) - A| / Phi(A) is replaced by the plain pass A <- Phi(A) from the point before it. Converged when
    that change is below ``tolerance``; A is then Phi(A), as after a plain pass. Returns the placement
    and the foot Q, where the throat is measured from."""
    nodes = np.array(nodes, dtype=float)
    n = nodes.shape[-2]
    if not 0 < k < n - 1:
        raise ThroatError(f"throat node index {k + 1} must be an interior node (2..{n - 1})")
    placement = _OffsetPlacement(nodes, k, ellipse, shift, throat, start_angle, start_curvature, end_angle,
                                 end_curvature, samples)
    phi = placement.guess(nodes[k])
    a = np.array([np.linalg.norm(nodes[1] - nodes[0]), np.linalg.norm(nodes[-1] - nodes[-2])])
    change, before, retreat = np.inf, np.inf, None  # retreat: Phi of the point before a Newton step
    for iteration in range(1, max_iterations + 1):  # noqa: B007 - the count is reported after the loop
        h = NEWTON_STEP * a
        mapped, angles, _ = placement(np.array([a, a + [h[0], 0.0], a + [0.0, h[1]]]), phi)
        if not np.isfinite(angles[0]):
            raise ThroatError(f"no point at the throat o = {throat:.6g} from the trailing-edge arc of the blade "
                              f"above makes the suction spline perpendicular to the throat line; change the "
                              f"throat, the suction end angle or the other nodes")
        with np.errstate(invalid="ignore"):
            change = float(np.max(np.abs(mapped[0] - a) / mapped[0]))
        if change < tolerance or (change < ROUND_OFF and not change < before):  # settled, or at the map's round-off
            a, phi = mapped[0], float(angles[0])
            break
        if retreat is not None and not change < before:  # the Newton step did not help: the plain pass instead
            a, retreat = retreat, None
            continue
        phi, before = float(angles[0]), change
        jacobian = (mapped[1:] - mapped[0]).T / h  # dPhi_i / dA_j
        with np.errstate(all="ignore"):
            step = np.linalg.solve(np.eye(2) - jacobian, mapped[0] - a) if np.all(np.isfinite(jacobian)) else None
        if step is not None and np.all(np.isfinite(step)) and np.all(a + step > 0.0):
            a, retreat = a + step, mapped[0]
        else:
            a, retreat = mapped[0], None
    if not (change < tolerance or change < ROUND_OFF and not change < before):
        raise ThroatError(f"the throat node on the trailing-edge arc's offset does not settle ({change:.2e} after "
                          f"{iteration} passes); change the throat, the suction end angle or the other nodes")
    phi = float(placement.angles(placement.rows(a[None])[:, 3], phi)[0][0])
    q, normal = ellipse.offset_frame(np.array([phi]), shift)
    nodes[k] = q[0] + throat * normal[0]
    coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a[0], a[1])
    return ThroatPlacement(nodes, coefficients, np.array(phi), a[0], a[1], iteration, np.array(True)), q[0]
