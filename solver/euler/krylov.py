"""Krylov solver shared by the Newton steps and the incomplete factors: right-preconditioned GMRES."""

from __future__ import annotations

import numpy as np


def norm(x):
    """2-norm of an array by einsum: np.linalg.norm's threaded BLAS dot took 4.8 ms on average
    for 94,200 values on a busy 2-core machine (0.58 s of an 8.2 s solve), einsum ~0.03 ms."""
    x = np.ravel(x)
    return float(np.sqrt(np.einsum("i,i->", x, x)))


def gmres(matvec, precondition, rhs, rtol, max_iterations, passes=2, basis_dtype=np.float64, flexible=True):
    """Right-preconditioned GMRES (no restart) from x0 = 0: minimises |rhs - A M^-1 y| over the
    Krylov space of A M^-1, x = M^-1 y. The preconditioned directions z_k = M^-1 v_k are kept
    (as in flexible GMRES), so that x = sum y_k z_k costs no further preconditioner solve (one
    LU solve saved per Newton step; the pages of unused rows are never touched). Orthogonalisation
    by classical Gram-Schmidt applied twice (CGS2: as stable as modified Gram-Schmidt, but two
    products with the whole basis instead of 2k vector operations); ``passes`` = 1, classical
    Gram-Schmidt once, serves the loose inner solves: on A2 medium's ILU(0)-GMRES solves to 1e-2
    the same iterations and true residuals, 23-32 % less time for solves of 24-30 iterations). The products are einsums, not
    BLAS calls: threaded BLAS on a busy 2-core machine took 9.7 ms for a 20-vector product that
    einsum does in 1.7-5.6 ms (94,200 unknowns). The directions are stored in single precision
    and the products are of the stored (rounded) directions, so the relation A Z_k = V_k+1 H_k
    that GMRES minimises over holds as in double precision; only the preconditioner is applied
    to 7 digits (half the memory of the directions: 81 -> 41 MB for 30 vectors on 85k cells).

    ``basis_dtype`` np.float32 stores the orthonormal basis V in single precision too (the
    products with it in float64, ``gram_schmidt.orthogonalise``): half its memory (80 -> 40 MB for 31 vectors
    on A2 finer). A stored v_k = fl32(w / h_k+1,k) then carries a relative error of ~6e-8, so the
    relation A Z_k = V_k+1 H_k and the residual estimate hold to ~1e-7 |rhs|: for tolerances of
    1e-3 and looser (the Newton steps'), not for deep solves. A single-precision preconditioner
    (PARDISO's factors) rounds its right-hand side to float32 anyway, so it sees the same v_k.

    ``flexible`` False, for a preconditioner that is one fixed linear operator (LU factors, not
    an inner iteration): the directions are not kept and x = M^-1 (V_k y), one more
    preconditioner solve instead of k stored directions (39 MB for 30 vectors on A2 finer).
    Returns (x, iterations, relative residual)."""
    beta = norm(rhs)
    basis = np.empty((max_iterations + 1, len(rhs)), basis_dtype)
    single = basis.dtype != np.float64
    if single:
        from .gram_schmidt import orthogonalise  # numba, loaded only for a single-precision basis
    directions = np.empty((max_iterations, len(rhs)), np.float32) if flexible else None
    hessenberg = np.zeros((max_iterations + 1, max_iterations))
    h = np.empty(max_iterations)
    basis[0] = rhs / beta
    e1 = np.zeros(max_iterations + 1)
    e1[0] = beta
    relative, k = 1.0, 0
    for k in range(1, max_iterations + 1):
        direction = precondition(basis[k - 1])
        if flexible:
            directions[k - 1] = direction
            direction = directions[k - 1]
        w = matvec(direction.astype(np.float64))
        for _ in range(passes):
            if single:
                orthogonalise(basis, k, w, h)
                hessenberg[:k, k - 1] += h[:k]
            else:
                projection = np.einsum("ij,j->i", basis[:k], w)
                w -= np.einsum("i,ij->j", projection, basis[:k])
                hessenberg[:k, k - 1] += projection
        hessenberg[k, k - 1] = norm(w)
        y, *_ = np.linalg.lstsq(hessenberg[: k + 1, :k], e1[: k + 1], rcond=None)
        relative = norm(e1[: k + 1] - hessenberg[: k + 1, :k] @ y) / beta
        if relative <= rtol or hessenberg[k, k - 1] <= 1e-14 * beta:
            break
        basis[k] = w / hessenberg[k, k - 1]
    x = np.zeros(len(rhs))
    for weight, vector in zip(y, directions[:k] if flexible else basis[:k]):  # not one einsum: it would cast
        x += weight * vector                                                   # all k to float64 at once
    if not flexible:
        x = np.asarray(precondition(x), dtype=np.float64)
    return x, k, relative


