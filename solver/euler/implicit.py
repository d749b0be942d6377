"""Pseudo-time steppers, chosen by name: ``STEPPERS.get(name)(disc, assembler)`` returns an object
with ``step(U, residual, cfl, residual_function) -> dU`` and counters ``factorisations``,
``solves`` (preconditioner or direct solves); ``residual_function(U)`` evaluates the residual with
the same (possibly frozen) limiter.

Backward Euler in local pseudo-time, linearised with the first-order Jacobian J1:
  (V_i/dt_i I + J1) dU = -R(U),   dt_i = CFL V_i / sum_faces (|un| + a) |face|.
As CFL -> infinity this becomes a defect-correction (approximate Newton) iteration; the residual
R stays second order. Linear solves: SuperLU with the MMD_AT_PLUS_A ordering and symmetric-mode
pivoting (threshold 0.1; SuperLU's default partial pivoting destroys the ordering: 32x the
fill-in and 150x the time, measured at 2k cells; 0.6 s a factorisation at 18k cells).
"direct" factorises every step. The default lags the factorisation: the last LU factors of
(V/dt + J1) are reused (each reuse costs one triangular solve, ~1/20 of a factorisation at 20k
cells). While the factorised CFL number is below NEWTON_CFL (V/dt still matters) they are
renewed when the CFL number has grown REFACTOR_CFL_GROWTH times or the residual fell by less than
the factor REFACTOR_RATE in the last step; above it (matrix ~ J1, whose mismatch with the
second-order residual sets a rate of ~0.5-0.7 that refactoring cannot improve) only when the
residual rose. A lagged step is a backward-Euler step with a slightly older
matrix: the fixed point R(U) = 0 is the same.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import scipy.sparse.linalg as spla

from .registry import Registry
from .state import sound_speed, to_primitive

STEPPERS = Registry("time stepper")
REFACTOR_CFL_GROWTH = 10.0
NEWTON_CFL = 1e4
REFACTOR_RATE = 0.7
KRYLOV_RTOL = 0.05
KRYLOV_MAX = 30


def spectral_sum(disc, U):
    """sum over a cell's faces of (|un| + a) |face|, with face states the mean of both sides."""
    fm, g = disc.fm, disc.gamma
    q = to_primitive(U, g)
    face = 0.5 * (q[fm.face_owner] + q[fm.face_neighbour])
    lam = (np.abs(np.einsum("fk,fk->f", face[:, 1:3], fm.face_normal)) + sound_speed(face, g)) * fm.face_length
    total = np.bincount(fm.face_owner, lam, fm.n_cells) + np.bincount(fm.face_neighbour, lam, fm.n_cells)
    for faces in fm.boundaries.values():
        qb = q[faces.owner]
        lam_b = (np.abs(np.einsum("fk,fk->f", qb[:, 1:3], faces.normal)) + sound_speed(qb, g)) * faces.length
        total += np.bincount(faces.owner, lam_b, fm.n_cells)
    return total


class BackwardEuler:
    """Linearised backward-Euler step; ``lagged``: reuse the LU factors while they serve."""

    def __init__(self, disc, assembler, lagged):
        self.disc, self.assembler, self.lagged = disc, assembler, lagged
        self.lu, self.cfl_factorised, self.last_norm = None, None, None
        self.factorisations = 0
        self.solves = 0

    def _stale(self, norm, cfl):
        if not self.lagged or self.lu is None:
            return True
        rate = norm / self.last_norm
        if self.cfl_factorised >= NEWTON_CFL:  # J1 alone: renew only if the residual rose
            return rate > 1.0
        return cfl > REFACTOR_CFL_GROWTH * self.cfl_factorised or rate > REFACTOR_RATE

    def _factorise(self, U, diagonal, cfl):
        matrix = self.assembler.matrix(U, diagonal)
        self.lu = spla.splu(matrix, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.1,
                            options={"SymmetricMode": True})
        self.cfl_factorised = cfl
        self.factorisations += 1

    def step(self, U, residual, cfl, residual_function):
        norm = float(np.linalg.norm(residual[:, 0] / self.disc.fm.areas))
        if self._stale(norm, cfl):
            self._factorise(U, spectral_sum(self.disc, U) / cfl, cfl)
        self.last_norm = norm
        self.solves += 1
        return self.lu.solve(-residual.ravel()).reshape(U.shape)


def gmres(matvec, precondition, rhs, rtol, max_iterations):
    """Right-preconditioned GMRES (no restart) from x0 = 0: minimises |rhs - A M^-1 y| over the
    Krylov space of A M^-1 (modified Gram-Schmidt), x = M^-1 y. Returns (x, iterations,
    relative residual); the loop runs over Krylov vectors, each a full-vector operation."""
    beta = np.linalg.norm(rhs)
    basis = np.zeros((max_iterations + 1, len(rhs)))
    hessenberg = np.zeros((max_iterations + 1, max_iterations))
    basis[0] = rhs / beta
    e1 = np.zeros(max_iterations + 1)
    e1[0] = beta
    relative, k = 1.0, 0
    for k in range(1, max_iterations + 1):
        w = matvec(precondition(basis[k - 1]))
        for j in range(k):
            hessenberg[j, k - 1] = basis[j] @ w
            w -= hessenberg[j, k - 1] * basis[j]
        hessenberg[k, k - 1] = np.linalg.norm(w)
        y, *_ = np.linalg.lstsq(hessenberg[: k + 1, :k], e1[: k + 1], rcond=None)
        relative = np.linalg.norm(e1[: k + 1] - hessenberg[: k + 1, :k] @ y) / beta
        if relative <= rtol or hessenberg[k, k - 1] <= 1e-14 * beta:
            break
        basis[k] = w / hessenberg[k, k - 1]
    return precondition(basis[:k].T @ y), k, relative


class NewtonKrylov(BackwardEuler):
    """Backward-Euler step with the second-order Jacobian, Jacobian-free:
    (V/dt + dR/dU) dU = -R solved by right-preconditioned GMRES (relative tolerance KRYLOV_RTOL,
    at most KRYLOV_MAX iterations) with products dR/dU v = (R(U + e v) - R(U)) / e,
    e = 1e-7 (1 + |U|) / |v|, preconditioned by the lagged LU factors of V/dt + J1. The factors
    are renewed when GMRES missed the tolerance in the previous step or, as for
    "backward_euler", when the CFL number has grown. Unlike the defect
    correction this stays stable at large CFL, where J1 and dR/dU differ most (stagnation
    regions with tiny cells), and converges quadratically at the end.
    """

    def __init__(self, disc, assembler):
        super().__init__(disc, assembler, lagged=True)
        self.failed = False
        self.krylov_iterations = 0

    def step(self, U, residual, cfl, residual_function):
        diagonal = np.repeat(spectral_sum(self.disc, U) / cfl, 4)
        if self.lu is None or self.failed or (
            cfl > REFACTOR_CFL_GROWTH * self.cfl_factorised and self.cfl_factorised < NEWTON_CFL
        ):
            self._factorise(U, diagonal[::4], cfl)
        u_flat, r_flat = U.ravel(), residual.ravel()
        u_norm = np.linalg.norm(u_flat)

        def product(v):
            e = 1e-7 * (1.0 + u_norm) / np.linalg.norm(v)
            shifted = residual_function((u_flat + e * v).reshape(U.shape)).ravel()
            return diagonal * v + (shifted - r_flat) / e

        def precondition(v):
            self.solves += 1
            return self.lu.solve(v)

        dU, iterations, relative = gmres(product, precondition, -r_flat, KRYLOV_RTOL, KRYLOV_MAX)
        self.krylov_iterations += iterations
        self.failed = relative > KRYLOV_RTOL
        return dU.reshape(U.shape)


STEPPERS.register("backward_euler")(partial(BackwardEuler, lagged=True))
STEPPERS.register("backward_euler_direct")(partial(BackwardEuler, lagged=False))
STEPPERS.register("newton_krylov")(NewtonKrylov)
