"""Sparse Jacobian dR1/dU of the first-order residual, plus the pseudo-time diagonal.

Face blocks A = dF/dU (4x4 per face and side) are one-sided differences of the registered flux
and boundary functions, A[:, :, j] = (F(U + h_j e_j) - F(U)) / h_j with h_j = STEP (|U_j| + 1),
interior faces in the compiled kernel ``kernels.interior_jacobian`` (the flux chosen by its code),
boundary faces for all four columns in one call of the registered (numpy) condition.
STEP ~ sqrt(machine epsilon) balances truncation (~STEP |F''|) and round-off (~eps |F| / STEP):
both ~1e-8, far below what the implicit step needs (its LU is single precision) and 4/9 of the
flux evaluations of central differences (16 per face). Interior face f (owner o, neighbour n,
flux out of o):
  J[o,o] += A_L |f|, J[o,n] += A_R |f|, J[n,o] -= A_L |f|, J[n,n] -= A_R |f|;
boundary face: J[o,o] += dF(q_b(U_o))/dU_o |f| (a condition's per-face data frozen). The system matrix is diag(V/dt) + J in block-CSR
form (scipy's BSR, 4x4 blocks on the cell-level pattern, computed once); each assembly adds
every face's blocks onto the blocks' values in one pass.

``dissipation`` sigma < 1 differentiates the interior flux with its upwind dissipation scaled,
F_sigma = sigma F + (1 - sigma) (F(q_L) + F(q_R))/2 (the central part of F kept): a
preconditioner closer to the second-order operator, whose reconstruction takes away part of the
first-order scheme's dissipation (the same idea as Pueyo & Zingg's tuned dissipation in the
preconditioner, AIAA J. 36(11), 1998). Boundary blocks are unchanged.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from . import connectivity, kernels
from .mesh import index_array
from .state import physical_flux, to_primitive

STEP = 1.5e-8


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
    indptr, indices, block_of = connectivity.block_pattern(block_row, block_col, n_cells)
    return index_array(indptr), index_array(indices), index_array(block_of)


class JacobianAssembler:
    """Builds the block-CSR matrix diag(V/dt) + dR1/dU for a ``Discretisation``."""

    def __init__(self, disc):
        self.disc = disc
        fm = disc.fm
        o, n = fm.face_owner, fm.face_neighbour
        owners = [b.owner for b in fm.boundaries.values()]
        cells = np.arange(fm.n_cells)
        block_row = np.concatenate([o, o, n, n, *owners, cells])
        block_col = np.concatenate([o, n, o, n, *owners, cells])
        self.indptr, self.indices, block_of = _block_pattern(block_row, block_col, fm.n_cells)
        n_faces = len(o)
        # the blocks (o,o), (o,n), (n,o), (n,n) of every interior face; each boundary's (o,o); the diagonal
        self.face_blocks = np.ascontiguousarray(block_of[:4 * n_faces].reshape(4, n_faces).T)
        ends = np.cumsum([4 * n_faces] + [len(b) for b in owners])
        # copies, not views: the whole block_of would stay alive behind a view
        self.boundary_blocks = {tag: block_of[start:end].copy() for tag, start, end in zip(fm.boundaries, ends[:-1], ends[1:])}
        self.diagonal_blocks = block_of[ends[-1]:].copy()
        self.size = 4 * fm.n_cells

    def _boundary_blocks(self, tag, U):
        """dF(q_b(U_o))/dU_o |f| (B, 4, 4) of boundary ``tag`` (the condition's face data frozen)."""
        disc, g = self.disc, self.disc.gamma
        faces = disc.fm.boundaries[tag]
        bc, normal = disc.bcs[tag], faces.normal
        normal4 = np.tile(normal, (4, 1))
        Ub = U[faces.owner]
        q_in = to_primitive(Ub, g)
        data, data4 = disc.boundary_data(tag, q_in), disc.boundary_data(tag, q_in, copies=4)

        def boundary_flux(u, normal, data):
            return physical_flux(bc(to_primitive(u, g), normal, data), normal, g)

        blocks = forward_blocks(lambda u: boundary_flux(u, normal4, data4), Ub, boundary_flux(Ub, normal, data))
        return blocks * faces.length[:, None, None]

    def matrix(self, U, diagonal, dissipation=1.0, dtype=np.float64):
        """Block-CSR matrix (4x4 blocks) diag(diagonal) (x) I4 + dR1/dU; ``diagonal`` (C,) = V_i / dt_i;
        ``dissipation``: sigma of the interior flux (see above). ``dtype``: the values' type; float32
        for single-precision factors, which would round them anyway (the blocks are differenced in
        float64 and summed onto the float32 values: 8 bytes a value less, 41 MB on A2 finer)."""
        disc, fm = self.disc, self.disc.fm
        U = np.ascontiguousarray(U, dtype=np.float64)
        data = np.zeros((len(self.indices), 4, 4), dtype)
        kernels.interior_jacobian(disc.flux.code, float(dissipation), U, fm.face_owner, fm.face_neighbour,
                                  fm.face_normal, fm.face_length, disc.gamma, STEP, self.face_blocks, data)
        for tag in fm.boundaries:
            kernels.add_blocks(self.boundary_blocks[tag], self._boundary_blocks(tag, U), data)
        for a in range(4):  # V/dt on the diagonal blocks' diagonals (no (C, 4, 4) temporaries: 22 MB on A2 finer)
            data[self.diagonal_blocks, a, a] += diagonal
        return sp.bsr_matrix((data, self.indices, self.indptr), shape=(self.size, self.size))
