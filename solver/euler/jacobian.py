"""Sparse Jacobian dR1/dU of the first-order residual, plus the pseudo-time diagonal.

Face blocks A = dF/dU (4x4 per face and side) are one-sided differences of the registered flux
and boundary functions, A[:, :, j] = (F(U + h_j e_j) - F(U)) / h_j with h_j = STEP (|U_j| + 1),
evaluated for all four columns in one call per batch of faces (any flux or BC works unchanged).
STEP ~ sqrt(machine epsilon) balances truncation (~STEP |F''|) and round-off (~eps |F| / STEP):
both ~1e-8, far below what the implicit step needs (its LU is single precision) and 4/9 of the
flux evaluations of central differences (16 per face). Interior face f (owner o, neighbour n,
flux out of o):
  J[o,o] += A_L |f|, J[o,n] += A_R |f|, J[n,o] -= A_L |f|, J[n,n] -= A_R |f|;
boundary face: J[o,o] += dF(q_b(U_o))/dU_o |f| (a condition's per-face data frozen). The system matrix is diag(V/dt) + J in block-CSR
form (scipy's BSR, 4x4 blocks on the cell-level pattern, computed once); each assembly is one
``np.bincount`` onto the blocks' values.

``dissipation`` sigma < 1 differentiates the interior flux with its upwind dissipation scaled,
F_sigma = sigma F + (1 - sigma) (F(q_L) + F(q_R))/2 (the central part of F kept): a
preconditioner closer to the second-order operator, whose reconstruction takes away part of the
first-order scheme's dissipation (the same idea as Pueyo & Zingg's tuned dissipation in the
preconditioner, AIAA J. 36(11), 1998). Boundary blocks are unchanged.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .state import physical_flux, to_primitive

STEP = 1.5e-8
CHUNK_FACES = 4096


def forward_blocks(function, U, base):
    """dF/dU (n, 4, 4) of function(U) -> (n, 4) by forward differences from ``base`` = function(U).

    ``function`` must act row by row (face by face); it is called once on the 4n perturbed rows."""
    n = len(U)
    h = STEP * (np.abs(U) + 1.0)
    shifted = np.repeat(U[None], 4, axis=0)  # (4 columns j, n, 4)
    for j in range(4):  # the four conservative components (not a loop over faces)
        shifted[j, :, j] += h[:, j]
    values = function(shifted.reshape(4 * n, 4)).reshape(4, n, 4)
    return np.transpose((values - base[None]) / h.T[:, :, None], (1, 2, 0))


def _block_pattern(block_row, block_col, n_cells):
    """Block-CSR structure (indptr, indices over blocks, sorted) of the matrix whose non-zero 4x4
    blocks are the listed (row, col) pairs, and for every listed pair the index of its block."""
    unique, block_of = np.unique(block_row.astype(np.int64) * n_cells + block_col, return_inverse=True)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(unique // n_cells, minlength=n_cells))])
    return indptr.astype(np.int32), (unique % n_cells).astype(np.int32), block_of


def _scaled_dissipation(upwind, sigma):
    """The flux sigma F + (1 - sigma) (F(q_L) + F(q_R))/2 of the upwind flux function F."""

    def flux(qa, qb, normal, gamma):
        central = 0.5 * (physical_flux(qa, normal, gamma) + physical_flux(qb, normal, gamma))
        return sigma * upwind(qa, qb, normal, gamma) + (1.0 - sigma) * central

    return flux


def _interior_blocks(flux, UL, UR, normal, gamma):
    """dF/dU_L and dF/dU_R (n, 4, 4) of the face flux F(q(U_L), q(U_R), normal)."""
    qL, qR = to_primitive(UL, gamma), to_primitive(UR, gamma)
    base = flux(qL, qR, normal, gamma)
    normal4, qL4, qR4 = np.tile(normal, (4, 1)), np.tile(qL, (4, 1)), np.tile(qR, (4, 1))
    dL = forward_blocks(lambda a: flux(to_primitive(a, gamma), qR4, normal4, gamma), UL, base)
    dR = forward_blocks(lambda b: flux(qL4, to_primitive(b, gamma), normal4, gamma), UR, base)
    return dL, dR


class JacobianAssembler:
    """Builds the CSC matrix diag(V/dt) + dR1/dU for a ``Discretisation``."""

    def __init__(self, disc):
        self.disc = disc
        fm = disc.fm
        o, n = fm.face_owner, fm.face_neighbour
        owners = [b.owner for b in fm.boundaries.values()]
        cells = np.arange(fm.n_cells)
        block_row = np.concatenate([o, o, n, n, *owners, cells])
        block_col = np.concatenate([o, n, o, n, *owners, cells])
        self.indptr, self.indices, block_of = _block_pattern(block_row, block_col, fm.n_cells)
        self.entries = (16 * block_of[:, None] + np.arange(16)[None]).ravel()  # of every block value
        self.size = 4 * fm.n_cells

    def blocks(self, U, dissipation=1.0):
        """Face Jacobian blocks of the first-order fluxes (times face length); ``dissipation``: sigma.

        Interior faces are differentiated CHUNK_FACES at a time: the flux then runs on 4 x 4096
        perturbed rows, whose temporaries stay in the cores' caches (A2 medium, 35,097 faces:
        59 ms instead of 105 ms for all the blocks; finer, 126,091 faces: 220 ms instead of 445 ms)."""
        disc, fm, g = self.disc, self.disc.fm, self.disc.gamma
        flux = disc.flux if dissipation == 1.0 else _scaled_dissipation(disc.flux, dissipation)
        n_faces = len(fm.face_owner)
        dL, dR = np.empty((n_faces, 4, 4)), np.empty((n_faces, 4, 4))
        for start in range(0, n_faces, CHUNK_FACES):
            faces = slice(start, start + CHUNK_FACES)
            dL[faces], dR[faces] = _interior_blocks(flux, U[fm.face_owner[faces]], U[fm.face_neighbour[faces]],
                                                    fm.face_normal[faces], g)
        length = fm.face_length[:, None, None]
        dL *= length
        dR *= length
        parts = [dL, dR, -dL, -dR]
        for tag, faces in fm.boundaries.items():
            bc, normal = disc.bcs[tag], faces.normal
            normal4 = np.tile(normal, (4, 1))

            Ub = U[faces.owner]
            data = disc.boundary_data(tag, to_primitive(Ub, g))
            data4 = disc.boundary_data(tag, to_primitive(Ub, g), copies=4)

            def boundary_flux(u, normal, data, bc=bc):
                return physical_flux(bc(to_primitive(u, g), normal, data), normal, g)

            parts.append(forward_blocks(lambda u, f=boundary_flux, n4=normal4, d=data4: f(u, n4, d), Ub,
                                        boundary_flux(Ub, normal, data)) * faces.length[:, None, None])
        return parts

    def matrix(self, U, diagonal, dissipation=1.0):
        """Block-CSR matrix (4x4 blocks) diag(diagonal) (x) I4 + dR1/dU; ``diagonal`` (C,) = V_i / dt_i."""
        parts = self.blocks(U, dissipation)
        parts.append(diagonal[:, None, None] * np.eye(4)[None])
        values = np.concatenate(parts).ravel()
        data = np.bincount(self.entries, weights=values, minlength=16 * len(self.indices))
        return sp.bsr_matrix((data.reshape(-1, 4, 4), self.indices, self.indptr), shape=(self.size, self.size))
