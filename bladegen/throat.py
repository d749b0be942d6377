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

from dataclasses import dataclass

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


def place_throat_node_on_arc(nodes, k: int, arc, throat: float, start_angle, start_curvature, end_angle,
                             end_curvature, tolerance: float = 1e-14, max_iterations: int = 200,
                             samples: int = 721) -> tuple[ThroatPlacement, np.ndarray]:
    """Node k on the offset at distance o of the facing blade's trailing-edge arc (one blade, not batched).

    ``arc(phi) -> (Q, n)`` gives the arc's points Q and unit outward normals n on phi in [-pi, pi]
    (bladegen.trailing_edge.TrailingEdgeEllipse.offset_frame, shifted to the blade above). The
    shortest distance from P_k to the arc is o along n(Q) when P_k = Q + o n and the spline is
    perpendicular to n there: with f_k = r + kappa P_k for fixed A, the root in phi of
        g(phi) = (r + kappa (Q(phi) + o n(phi))) . n(phi)
    nearest the given node (sampled at ``samples`` angles, then Brent's method). Returns the placement and
    the foot Q, where the throat is measured from."""
    from .roots import bracketed_root

    nodes = np.array(nodes, dtype=float)
    n = nodes.shape[-2]
    if not 0 < k < n - 1:
        raise ThroatError(f"throat node index {k + 1} must be an interior node (2..{n - 1})")
    _, g_matrix, h_matrix = system_matrices(n)
    row = 2 * k
    kappa = g_matrix[row, k]
    a_start = np.linalg.norm(nodes[1] - nodes[0])
    a_end = np.linalg.norm(nodes[-1] - nodes[-2])
    phi_grid = np.linspace(-np.pi, np.pi, samples)
    q_grid, n_grid = arc(phi_grid)
    phi = float(phi_grid[np.argmin(np.linalg.norm(q_grid + throat * n_grid - nodes[k], axis=-1))])

    def solve_angle(bc, guess):
        others = nodes.copy()
        others[k] = 0.0
        r = g_matrix[row] @ others + h_matrix[row] @ np.stack(bc)

        def g(x):
            q, normal = arc(np.array([x]))
            return float((r + kappa * (q[0] + throat * normal[0])) @ normal[0])

        values = np.sum((r + kappa * (q_grid + throat * n_grid)) * n_grid, axis=-1)
        brackets = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
        if not len(brackets):
            raise ThroatError(f"no point at the throat o = {throat:.6g} from the trailing-edge arc of the blade above "
                              f"makes the suction spline perpendicular to the throat line; change the throat, the "
                              f"suction end angle or the other nodes")
        # the root nearest the guess lies in the bracket nearest it (brackets are one grid step wide)
        middle = 0.5 * (phi_grid[brackets] + phi_grid[brackets + 1])
        i = brackets[np.argmin(np.abs(np.angle(np.exp(1j * (middle - guess)))))]
        return bracketed_root(g, phi_grid[i], phi_grid[i + 1], xtol=1e-15)

    change = np.inf
    for iteration in range(1, max_iterations + 1):  # noqa: B007 - the count is reported after the loop
        bc = boundary_values(start_angle, start_curvature, end_angle, a_start, a_end)
        phi = solve_angle(bc, phi)
        q, normal = arc(np.array([phi]))
        nodes[k] = q[0] + throat * normal[0]
        coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a_start, a_end)
        new_start, new_end = end_scales(coefficients, nodes, start_angle, start_curvature, end_angle, a_start,
                                        end_curvature)
        change = max(abs(new_start - a_start) / new_start, abs(new_end - a_end) / new_end)
        a_start, a_end = new_start, new_end
        if change < tolerance:
            break
    if not change < tolerance:
        raise ThroatError(f"the throat node on the trailing-edge arc's offset does not settle ({change:.2e} after "
                          f"{iteration} passes); change the throat, the suction end angle or the other nodes")
    bc = boundary_values(start_angle, start_curvature, end_angle, a_start, a_end)
    phi = solve_angle(bc, phi)
    q, normal = arc(np.array([phi]))
    nodes[k] = q[0] + throat * normal[0]
    coefficients = fit_coefficients(nodes, start_angle, start_curvature, end_angle, a_start, a_end)
    return ThroatPlacement(nodes, coefficients, np.array(phi), a_start, a_end, iteration, np.array(True)), q[0]
