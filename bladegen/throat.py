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

On a rounded trailing edge the node lies on the offset at o of the blade above's arc
(place_throat_node_on_arc): on a circle the same closed form with the radius R + o about its centre,
on an ellipse a scalar root; the end scale An is matched to the arc's curvature, and the fixed point in
A is solved by Newton's method (the plain passes took 10.6 on average where they settled and stalled at
their round-off, 1.1e-14 .. 1.1e-13 against the tolerance 1e-14, in 43 of the real B2 fit's 298
placements: 200 passes, then an error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy._core.umath import clip  # the ufunc of np.clip, without its wrappers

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
    norm_v = np.sqrt(np.add.reduce(v * v, axis=-1))  # np.linalg.norm(v, axis=-1), its own sum
    cosine = -kappa * radius / norm_v
    valid = np.abs(cosine) <= 1.0
    phi = np.arctan2(v[..., 1], v[..., 0])
    offset = np.arccos(clip(cosine, -1.0, 1.0))
    roots = np.stack([phi - offset, phi + offset])  # the root nearer the guess (the first on a tie)
    distance = np.abs(np.angle(np.exp(1j * (roots - np.asarray(guess_angle)))))
    return np.where(distance[0] < distance[1], roots[0], roots[1]), valid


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
    t1, n1, tn = directions
    curvature = np.asarray(start_curvature, dtype=float)
    _, g, h = system_matrices(n)
    ends = [0, 1, n - 2, n - 1]  # the pass needs the end segments only: P1-P2 and Pn-1-Pn (and one between)
    f_rows, s_rows = [2 * i for i in ends], [2 * i + 1 for i in ends]  # their f and s in z
    bc = np.empty(a_start.shape + (3, 2))  # boundary_values, stacked
    for iteration in range(1, max_iterations + 1):  # noqa: B007 - the count is reported after the loop
        bc[..., 0, :] = a_start[..., None] * t1
        bc[..., 1, :] = (a_start**2 * curvature)[..., None] * n1
        bc[..., 2, :] = a_end[..., None] * tn
        angle, ok = _perpendicular_angle(nodes, k, centre, radius, bc, angle, fixed)
        valid &= ok
        nodes[..., k, 0] = centre[..., 0] + radius * np.cos(angle)
        nodes[..., k, 1] = centre[..., 1] + radius * np.sin(angle)
        z = g @ nodes + h @ bc  # node_derivatives
        coefficients = segment_coefficients(nodes[..., ends, :], z[..., f_rows, :], z[..., s_rows, :])
        new_start, new_end = end_scales(coefficients, nodes, start_angle, start_curvature, end_angle, a_start,
                                        end_curvature, directions)
        change = np.maximum(np.abs(new_start - a_start) / new_start, np.abs(new_end - a_end) / new_end)
        a_start, a_end = new_start, new_end
        if not valid.any() or (change[valid] < tolerance).all():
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


START_HALVINGS = 10
"""A cold start halves the last chord as An up to this many times (_OffsetPlacement.start)."""
ROUND_OFF = 1e-12
"""A change |Phi(A) - A| / Phi(A) below this that a Newton step no longer lowers is the map's own round-off: the
placement has settled (place_throat_node_on_arc). The map's end scale sqrt((t_n x s_n(0)) / Cn) comes from a sum of
larger terms; measured on the 298 placements of the real B2 file's joined fit, the plain pass stalled at changes of
1.1e-14 .. 1.1e-13 in 43 of them (200 passes, then "does not settle"), 1e-14 being the tolerance."""


class _OffsetPlacement:
    """One pass of place_throat_node_on_arc's fixed point, A = (A1, An) -> Phi(A), in float arithmetic.

    For fixed A the boundary values bc are fixed and the spline tangent at node k is f_k = v + kappa P_k,
    v = G[f_k row] (nodes but k) + H[f_k row] bc. Node k goes to the offset point Q(phi) + o n(phi)
    where (v + kappa (Q + o n)) . n = 0 (the root nearest the guess). On a circle of radius R about c,
    Q + o n = c + (R + o) n and n is the unit vector at the angle theta = phi + alpha (alpha the angle of
    the axis e), so the condition is
        |w| cos(theta - psi) = -kappa (R + o),   w = v + kappa c,   psi the angle of w:
    two closed-form roots theta = psi +- arccos(-kappa (R + o) / |w|). On an ellipse the root is Brent's
    (bladegen.roots) in the sampled bracket nearest the guess. Then Phi(A) = (the first segment's arc
    length A1', the end scale matched to the end curvature Cn with A1', sqrt((t_n x s_n(An = 0)) / Cn)),
    as bladegen.quartic.end_scales. Only the rows f1, s1, f2, f_k and s_n of z = G nodes + H bc are
    needed, each the fixed nodes' part plus G[row, k] P_k plus H[row, 0] A1 t1 + H[row, 1] A1^2 C1 n1 +
    H[row, 2] An tn: ten numbers per row, computed once, and a pass is a few dozen float operations and
    the first segment's 24-point Gauss-Legendre length (bladegen.polycurve.segment_lengths)."""

    def __init__(self, nodes, k, ellipse, shift, throat, start_angle, start_curvature, end_angle, end_curvature,
                 samples):
        n = nodes.shape[0]
        _, g, h = system_matrices(n)
        rows = [0, 1, 2, 2 * k, 2 * n - 1]  # f1, s1, f2, f_k, s_n
        others = nodes.copy()
        others[k] = 0.0
        b1, bn = math.radians(start_angle), math.radians(end_angle)
        t1x, t1y, tnx, tny = math.cos(b1), math.sin(b1), math.cos(bn), math.sin(bn)
        c1 = float(start_curvature)
        self.rows = [(fx, fy, w, hs * t1x, hs * t1y, -hq * c1 * t1y, hq * c1 * t1x, he * tnx, he * tny)
                     for (fx, fy), w, (hs, hq, he) in zip((g[rows] @ others).tolist(), g[rows, k].tolist(),
                                                           h[rows].tolist())]
        """Per row: the fixed nodes' part (x, y), G[row, k], and the parts (x, y) per A1, A1^2 and An."""
        self.kappa = float(g[2 * k, k])
        self.tn, self.end_curvature = (tnx, tny), float(end_curvature)
        self.first = nodes[0].tolist()
        self.chord = None if k == 1 else (nodes[1] - nodes[0]).tolist()  # P2 - P1, unless P2 is node k
        self.powers, self.weights = _gauss_powers()
        self.ellipse, self.shift, self.throat = ellipse, np.asarray(shift, dtype=float), float(throat)
        self.centre = (ellipse.centre + self.shift).tolist()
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
            return math.atan2(float(node[1]) - self.centre[1], float(node[0]) - self.centre[0]) - self.axis_angle
        return float(self.phi_grid[np.argmin(np.linalg.norm(self.offset_grid - node, axis=-1))])

    def start(self, node, chord_start: float, chord_end: float, guess: float) -> tuple[float, float]:
        """A cold start: A1 the first chord, An the end scale matched with node k where it is given, or where
        that has none the first of the last chord halved up to START_HALVINGS times from which a pass places
        node k and matches An. The chord itself can be far from the matched scale (0.28 against 0.0046 b on
        the real B2 file's joined fit) and turn f_k, and with it node k, to where no matched scale exists."""
        snx, sny = self.row(4, chord_start, 0.0, (float(node[0]), float(node[1])))
        ratio = (self.tn[0] * sny - self.tn[1] * snx) / self.end_curvature
        if ratio > 0.0:
            return chord_start, math.sqrt(ratio)
        for halving in range(START_HALVINGS + 1):
            if self(chord_start, chord_end * 0.5**halving, guess) is not None:
                return chord_start, chord_end * 0.5**halving
        return chord_start, chord_end

    def row(self, i: int, a1: float, an: float, point=None) -> tuple[float, float]:
        """Row i (0..4: f1, s1, f2, f_k, s_n) of z for A = (a1, an), with node k at ``point`` (None: left out)."""
        fx, fy, w, sx, sy, qx, qy, ex, ey = self.rows[i]
        x, y = fx + a1 * sx + a1 * a1 * qx + an * ex, fy + a1 * sy + a1 * a1 * qy + an * ey
        return (x, y) if point is None else (x + w * point[0], y + w * point[1])

    def angle(self, v, guess: float):
        """(phi, node k) for the fixed tangent part v of f_k, or None where no root exists."""
        if not self.circle:
            return self._ellipse_root(v, guess)
        (cx, cy), kappa = self.centre, self.kappa
        wx, wy = v[0] + kappa * cx, v[1] + kappa * cy
        reach = self.ellipse.semi_minor + self.throat
        cosine = -kappa * reach / math.hypot(wx, wy)
        if not abs(cosine) <= 1.0:
            return None
        offset, psi = math.acos(cosine), math.atan2(wy, wx) - self.axis_angle
        plus, minus = psi + offset, psi - offset  # the root nearer the guess (the first on a tie)
        phi = minus if abs(_wrapped(minus - guess)) < abs(_wrapped(plus - guess)) else plus
        theta = phi + self.axis_angle
        return phi, (cx + reach * math.cos(theta), cy + reach * math.sin(theta))

    def _ellipse_root(self, v, guess: float):
        """(phi, node k) of (v + kappa (Q + o n)) . n = 0 nearest the guess on an ellipse, None without a sign
        change on the samples."""
        from .roots import bracketed_root

        values = np.sum((np.asarray(v) + self.kappa * self.offset_grid) * self.n_grid, axis=-1)
        brackets = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
        if not len(brackets):
            return None
        middle = 0.5 * (self.phi_grid[brackets] + self.phi_grid[brackets + 1])  # brackets are one grid step wide
        i = brackets[np.argmin(np.abs(_wrapped(middle - guess)))]
        (cx, cy), (ex, ey), (nx, ny) = self.centre, self.ellipse.axis.tolist(), self.ellipse.normal.tolist()
        a, r, o, kappa = self.ellipse.semi_major, self.ellipse.semi_minor, self.throat, self.kappa
        vx, vy = v

        def offset_point(phi: float) -> tuple[float, float, float, float]:
            cos, sin = math.cos(phi), math.sin(phi)
            tx, ty = -a * sin * ex + r * cos * nx, -a * sin * ey + r * cos * ny
            length = math.hypot(tx, ty)
            normal_x, normal_y = ty / length, -tx / length
            return cx + a * cos * ex + r * sin * nx + o * normal_x, cy + a * cos * ey + r * sin * ny + o * normal_y, \
                normal_x, normal_y

        def g(phi: float) -> float:
            px, py, normal_x, normal_y = offset_point(phi)
            return (vx + kappa * px) * normal_x + (vy + kappa * py) * normal_y

        phi = bracketed_root(g, float(self.phi_grid[i]), float(self.phi_grid[i + 1]), xtol=1e-15)
        return phi, offset_point(phi)[:2]

    def __call__(self, a1: float, an: float, guess: float):
        """(Phi(A) = (A1', An'), phi, node k) for A = (a1, an); None where no node or end scale exists."""
        placed = self.angle(self.row(3, a1, an), guess)
        if placed is None:
            return None
        phi, point = placed
        (f1x, f1y), (s1x, s1y), (f2x, f2y) = (self.row(i, a1, an, point) for i in range(3))
        dx, dy = (point[0] - self.first[0], point[1] - self.first[1]) if self.chord is None else self.chord
        a3x, a3y = 4.0 * dx - f2x - 3.0 * f1x - s1x, 4.0 * dy - f2y - 3.0 * f1y - s1y  # eq. 10
        a4x, a4y = -3.0 * dx + f2x + 2.0 * f1x + 0.5 * s1x, -3.0 * dy + f2y + 2.0 * f1y + 0.5 * s1y
        speed = self.powers @ np.array([[f1x, f1y], [s1x, s1y], [3.0 * a3x, 3.0 * a3y], [4.0 * a4x, 4.0 * a4y]])
        a_start = float(np.hypot(speed[:, 0], speed[:, 1]) @ self.weights)
        snx, sny = self.row(4, a_start, 0.0, point)  # s_n with A1' and An = 0
        ratio = (self.tn[0] * sny - self.tn[1] * snx) / self.end_curvature
        if not ratio > 0.0:
            return None
        return (a_start, math.sqrt(ratio)), phi, point


@lru_cache(maxsize=1)
def _gauss_powers() -> tuple[np.ndarray, np.ndarray]:
    """(u_q^j (24, 4), w_q): powers of the 24 Gauss-Legendre points of bladegen.polycurve.segment_lengths
    and their weights, r'(u_q) = sum_j q_j u_q^j for a quartic segment's derivative."""
    u, weights = gauss_legendre(24)
    return u[:, None] ** np.arange(4), weights


def _wrapped(angle):
    """Angles wrapped to [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def place_throat_node_on_arc(nodes, k: int, ellipse, shift, throat: float, start_angle, start_curvature,
                             end_angle, end_curvature, tolerance: float = 1e-14, max_iterations: int = 100,
                             samples: int = 721, start=None,
                             skip_cycles: bool = True) -> tuple[ThroatPlacement, np.ndarray]:
    """Node k on the offset at distance o of the facing blade's trailing-edge arc (one blade, not batched).

    The arc is ``ellipse`` (bladegen.trailing_edge.TrailingEdgeEllipse) moved by ``shift`` (the blade
    above). The shortest distance from P_k to the arc is o along n(Q) when P_k = Q + o n and the spline
    is perpendicular to n there; for fixed A that is a root in phi (_OffsetPlacement: closed form on a
    circle; on an ellipse sampled at ``samples`` angles, then Brent's method), the one nearest the
    given node. A = (A1, An) is the fixed point A = Phi(A) of the placed spline's first-segment length
    and matched end scale, solved by Newton's method on Phi(A) - A with Phi's Jacobian by forward
    differences (step NEWTON_STEP A, _newton_step): a step that does not lower the change
    |Phi(A) - A| / Phi(A) is replaced by the plain pass A <- Phi(A) from the point before it. Converged when
    that change is below ``tolerance``; A is then Phi(A), as after a plain pass. The passes are a function of
    the loop's state (A, the angle, the last change, the point to retreat to): where that state recurs they cycle
    (measured on the real A2 file's joined fit, An = 0.0017 b: 1152 of 3870 placements cycled with periods of
    a few passes at changes of 1e-13 .. 4e-12, up to ``max_iterations``), so whole cycles are skipped, the
    outcome that of all the passes bit for bit (``skip_cycles`` False: every pass run). A starts from
    _OffsetPlacement.start, or from ``start`` (A1, An), e.g. a nearby spline's placement (the root is the same to the
    map's round-off). Returns the placement and the foot Q, where the throat is measured from."""
    nodes = np.array(nodes, dtype=float)
    n = nodes.shape[-2]
    if not 0 < k < n - 1:
        raise ThroatError(f"throat node index {k + 1} must be an interior node (2..{n - 1})")
    placement = _OffsetPlacement(nodes, k, ellipse, shift, throat, start_angle, start_curvature, end_angle,
                                 end_curvature, samples)
    phi = placement.guess(nodes[k])
    if start is None:
        a = placement.start(nodes[k], float(np.linalg.norm(nodes[1] - nodes[0])),
                            float(np.linalg.norm(nodes[-1] - nodes[-2])), phi)
    else:
        a = (float(start[0]), float(start[1]))
    change, before, retreat = math.inf, math.inf, None  # retreat: Phi of the point before a Newton step
    seen, iteration = {}, 0  # seen: {loop state: the pass it began}
    while iteration < max_iterations:
        iteration += 1
        state = (a, phi, before, retreat)
        if skip_cycles and state in seen:  # the passes cycle (at the map's round-off): whole cycles skipped
            period = iteration - seen[state]
            iteration += (max_iterations - iteration) // period * period
            seen = {}
        seen[state] = iteration
        mapped = placement(*a, phi)
        if mapped is None:
            raise ThroatError(f"no point at the throat o = {throat:.6g} from the trailing-edge arc of the blade "
                              f"above makes the suction spline perpendicular to the throat line, or the spline "
                              f"cannot end with the arc's curvature; change the throat, the suction end angle or "
                              f"the other nodes")
        (m1, mn), angle, _ = mapped
        change = max(abs(m1 - a[0]) / m1, abs(mn - a[1]) / mn)
        if change < tolerance or (change < ROUND_OFF and not change < before):  # settled, or at the map's round-off
            a, phi = (m1, mn), angle
            break
        if retreat is not None and not change < before:  # the Newton step did not help: the plain pass instead
            a, retreat = retreat, None
            continue
        phi, before = angle, change
        a, retreat = _newton_step(placement, a, (m1, mn), phi)
    if not (change < tolerance or change < ROUND_OFF and not change < before):
        raise ThroatError(f"the throat node on the trailing-edge arc's offset does not settle ({change:.2e} after "
                          f"{iteration} passes); change the throat, the suction end angle or the other nodes")
    phi = placement.angle(placement.row(3, *a), phi)[0]
    q, normal = ellipse.offset_frame(np.array([phi]), shift)
    nodes[k] = q[0] + throat * normal[0]
    coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a[0], a[1])
    return ThroatPlacement(nodes, coefficients, np.array(phi), a[0], a[1], iteration, np.array(True)), q[0]


def _newton_step(placement: _OffsetPlacement, a, mapped, phi: float):
    """(the next A, Phi(A) to retreat to) from A with Phi(A) = ``mapped``: Newton's step on Phi(A) - A = 0,
    (I - J) step = Phi(A) - A, J by forward differences of step NEWTON_STEP A; the plain pass (Phi(A), None)
    where a difference or the step cannot be taken."""
    jacobian = []
    for j in range(2):
        h = NEWTON_STEP * a[j]
        stepped = placement(a[0] + h * (j == 0), a[1] + h * (j == 1), phi)
        if stepped is None:
            return mapped, None
        jacobian.append(((stepped[0][0] - mapped[0]) / h, (stepped[0][1] - mapped[1]) / h))  # column j: dPhi / dA_j
    (j11, j21), (j12, j22) = jacobian
    m11, m12, m21, m22 = 1.0 - j11, -j12, -j21, 1.0 - j22  # I - J
    determinant = m11 * m22 - m12 * m21
    r1, r2 = mapped[0] - a[0], mapped[1] - a[1]
    if determinant == 0.0 or not math.isfinite(determinant):
        return mapped, None
    step = ((m22 * r1 - m12 * r2) / determinant, (m11 * r2 - m21 * r1) / determinant)
    moved = (a[0] + step[0], a[1] + step[1])
    if not (moved[0] > 0.0 and moved[1] > 0.0 and math.isfinite(moved[0]) and math.isfinite(moved[1])):
        return mapped, None
    return moved, mapped
