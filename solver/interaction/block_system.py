"""The Newton system of the coupled solution, solved through its structure (XFOIL's BLSOLV
exploits the same structure by block elimination).

Unknowns station by station, x_i = (Delta c3, Delta theta, Delta m)_i. The rows of station i
depend on its own station and the one upstream (the junction rows on the two trailing edges),
directly and through the edge speed ue = ue_inv + D m; with Delta ue = D Delta m - r_ue
eliminated (solver.interaction.newton) the matrix is

    M = L + J D S,

L (3N, 3N) block lower triangular with 3 x 3 blocks (stations in the order lower branch, upper
branch, wake: every station after its upstream one and the wake after both trailing edges),
J (3N, N) the rows' derivatives with respect to the edge speeds (own and upstream station), and
S x = Delta m. By the Woodbury identity, with a = L^-1 b and Z = L^-1 J,

    (I + D S Z) y = D S a,    x = a - Z y    (y = D Delta m),

L^-1 by block forward substitution (its 3 x 3 diagonal blocks inverted) and one N x N product
and solve, about 2.7 N^3 operations against 18 N^3 for the 3N x 3N dense solve. L alone is the
boundary layer at a prescribed edge speed, which is near-singular at a separation point
(Goldstein; the reason for the simultaneous coupling): the solution is checked by its residual
with M itself, refined (REFINEMENTS) while that is above SOLVE_TOLERANCE of |b|, and M is solved
densely where refinement does not reach it or a diagonal block of L is singular.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from solver.euler.compiled import compiled

SOLVE_TOLERANCE = 1e-10
"""Largest |M x - b| / |b| accepted from the structured solve."""
REFINEMENTS = 2
"""Steps of iterative refinement (Wilkinson: the residual solved again with the same factors)
before the dense solve is used."""


class Buffers:
    """Arrays kept from one Newton step to the next for their memory, not their values: the dense
    J (3N x N) and the forward substitution's (3N x N+1) arrays are about 0.9 MB each, and a fresh
    one every step is fresh pages from the system, their page faults on first touch costing more
    than the arithmetic (alpha 4 NACA 0012 under load 14, a step's assembly 1.8 -> 1.4 ms and its
    solve 2.0 -> 1.0 ms with glibc's allocator kept from returning memory, measured). One set per
    Newton solution (newton.Coupling): an array taken is valid until the same name is taken again."""

    def __init__(self):
        self._arrays: dict[str, np.ndarray] = {}

    def take(self, name: str, shape: tuple[int, ...]) -> np.ndarray:
        """The array ``name`` of ``shape`` (uninitialised: the last user's values)."""
        array = self._arrays.get(name)
        if array is None or array.shape != shape:
            array = self._arrays[name] = np.empty(shape)
        return array


@dataclass(frozen=True, eq=False)
class NewtonSystem:
    """M = L + J D S (module docstring); L by its blocks."""

    diagonal: np.ndarray
    """(N, 3, 3) blocks of L: each station's rows against its own unknowns."""
    lower: np.ndarray
    """(K, 3, 3) the other blocks of L, at station rows[k] against the unknowns of cols[k] < rows[k]."""
    rows: np.ndarray
    cols: np.ndarray
    speed: np.ndarray
    """J (3N, N)."""
    influence: np.ndarray
    """D (N, N)."""
    buffers: Buffers | None = None
    """Where solve() keeps its large arrays (Buffers); None: fresh ones."""

    def finite(self) -> bool:
        return bool(np.all(np.isfinite(self.diagonal)) and np.all(np.isfinite(self.lower))
                    and np.all(np.isfinite(self.speed)))

    def dense(self) -> np.ndarray:
        """M as a dense (3N, 3N) matrix."""
        n = self.diagonal.shape[0]
        blocks = np.zeros((n, 3, n, 3))
        blocks[np.arange(n), :, np.arange(n), :] = self.diagonal
        np.add.at(blocks, (self.rows, slice(None), self.cols, slice(None)), self.lower)
        matrix = blocks.reshape(3 * n, 3 * n)
        matrix[:, 2::3] += self.speed @ self.influence
        return matrix

    def product(self, x: np.ndarray) -> np.ndarray:
        """M x."""
        x3 = x.reshape(-1, 3)
        y = np.einsum("nij,nj->ni", self.diagonal, x3)
        np.add.at(y, self.rows, np.einsum("kij,kj->ki", self.lower, x3[self.cols]))
        return y.reshape(-1) + self.speed @ (self.influence @ x3[:, 2])

    def _factors(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(inverses of the diagonal blocks, and in row order the rows, columns and blocks of L
        scaled by their row's inverse); raises numpy.linalg.LinAlgError where a diagonal block is
        singular."""
        inverse = np.linalg.inv(self.diagonal)
        order = np.argsort(self.rows, kind="stable")
        scaled = np.ascontiguousarray(np.matmul(inverse[self.rows[order]], self.lower[order]))
        return inverse, self.rows[order].astype(np.int64), self.cols[order].astype(np.int64), scaled

    def _joined(self, b: np.ndarray) -> np.ndarray:
        """[b, J] (3N, N + 1), in ``buffers`` when given."""
        if self.buffers is None:
            return np.hstack([b[:, None], self.speed])
        joined = self.buffers.take("joined", (b.size, self.speed.shape[1] + 1))
        joined[:, 0], joined[:, 1:] = b, self.speed
        return joined

    def _forward(self, factors, b: np.ndarray) -> np.ndarray:
        """L^-1 b for b (3N, M): each station's rows scaled by the inverse of its diagonal block,
        then forward substitution block by block in row order (every block's column is an
        earlier station; ``_substitute``)."""
        inverse, rows, cols, scaled = factors
        b3 = b.reshape(inverse.shape[0], 3, -1)
        out = None if self.buffers is None or b3.shape[2] == 1 else self.buffers.take("forward", b3.shape)
        z = np.ascontiguousarray(np.matmul(inverse, b3, out=out))
        _substitute(z, rows, cols, scaled)
        return z.reshape(b.shape)

    def lower_solve(self, b: np.ndarray) -> np.ndarray:
        """L^-1 b for b (3N, M)."""
        return self._forward(self._factors(), b)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with M x = b (module docstring); raises numpy.linalg.LinAlgError where M is singular."""
        n = self.diagonal.shape[0]
        try:
            factors = self._factors()
        except np.linalg.LinAlgError:                # a diagonal block of L singular
            return np.linalg.solve(self.dense(), b)
        az = self._forward(factors, self._joined(b))
        a, z = az[:, 0], az[:, 1:]
        coupled = lu_factor(np.eye(n) + self.influence @ z[2::3])
        x = a - z @ lu_solve(coupled, self.influence @ a[2::3])
        scale = np.linalg.norm(b)
        for _ in range(REFINEMENTS + 1):
            error = b - self.product(x)
            if np.linalg.norm(error) <= SOLVE_TOLERANCE * scale:
                return x
            a = self._forward(factors, error[:, None])[:, 0]
            x = x + a - z @ lu_solve(coupled, self.influence @ a[2::3])
        return np.linalg.solve(self.dense(), b)


@compiled
def _substitute(z, rows, cols, scaled):
    """z[rows[k]] -= scaled[k] @ z[cols[k]] for k in order, in place (z (N, 3, M)): the block
    forward substitution of ``NewtonSystem._forward``, compiled because its ~2N steps on 3 x M
    blocks cost numpy's call overhead, not arithmetic (45 of 370 ms CPU of a coupled NACA 0012
    solution at 4 deg)."""
    for k in range(rows.shape[0]):
        row, col = rows[k], cols[k]
        for i in range(3):
            a0, a1, a2 = scaled[k, i, 0], scaled[k, i, 1], scaled[k, i, 2]
            for m in range(z.shape[2]):
                z[row, i, m] -= a0 * z[col, 0, m] + a1 * z[col, 1, m] + a2 * z[col, 2, m]
