"""Sparse Jacobian dR1/dU of the first-order residual, plus the pseudo-time diagonal.

Face blocks A = dF/dU (4x4 per face and side) are central differences of the registered flux
and boundary functions, evaluated for all faces at once (8 evaluations a side, any flux or BC
works unchanged; truncation error ~h^2 with h = 1e-6 (|U| + 1), well below what the implicit
step needs). Interior face f (owner o, neighbour n, flux out of o):
  J[o,o] += A_L |f|, J[o,n] += A_R |f|, J[n,o] -= A_L |f|, J[n,n] -= A_R |f|;
boundary face: J[o,o] += dF(q_b(U_o))/dU_o |f|. The system matrix is diag(V/dt) + J in CSC with a
structure computed once; each assembly is one ``np.bincount`` onto it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .state import physical_flux, to_primitive

STEP = 1e-6


def _central(function, U, *rest):
    """dF/dU (n, 4, 4) of function(U, *rest) -> (n, 4) by central differences, column by column."""
    h = STEP * (np.abs(U) + 1.0)
    blocks = np.empty(U.shape + (4,))
    for j in range(4):  # the four conservative components (not a loop over faces)
        up, down = U.copy(), U.copy()
        up[:, j] += h[:, j]
        down[:, j] -= h[:, j]
        blocks[:, :, j] = (function(up, *rest) - function(down, *rest)) / (2.0 * h[:, j, None])
    return blocks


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
        a = np.arange(4)
        rows = np.broadcast_to(4 * block_row[:, None, None] + a[None, :, None], (len(block_row), 4, 4))
        cols = np.broadcast_to(4 * block_col[:, None, None] + a[None, None, :], (len(block_row), 4, 4))
        size = 4 * fm.n_cells
        key = cols.ravel() * size + rows.ravel()
        unique, self.position = np.unique(key, return_inverse=True)
        self.nnz = len(unique)
        self.indices = (unique % size).astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(unique // size, minlength=size))]).astype(np.int32)
        self.size = size

    def blocks(self, U):
        """Face Jacobian blocks of the first-order fluxes (times face length)."""
        disc, fm, g = self.disc, self.disc.fm, self.disc.gamma
        UL, UR = U[fm.face_owner], U[fm.face_neighbour]
        normal = fm.face_normal
        length = fm.face_length[:, None, None]
        qR, qL = to_primitive(UR, g), to_primitive(UL, g)
        dL = _central(lambda a: disc.flux(to_primitive(a, g), qR, normal, g), UL) * length
        dR = _central(lambda b: disc.flux(qL, to_primitive(b, g), normal, g), UR) * length
        parts = [dL, dR, -dL, -dR]
        for tag, faces in fm.boundaries.items():
            bc = disc.bcs[tag]
            f = lambda u, faces=faces, bc=bc: physical_flux(  # noqa: E731
                bc(to_primitive(u, g), faces.normal, disc.data), faces.normal, g
            )
            parts.append(_central(f, U[faces.owner]) * faces.length[:, None, None])
        return parts

    def matrix(self, U, diagonal):
        """CSC matrix diag(diagonal) (x) I4 + dR1/dU; ``diagonal`` (C,) = V_i / dt_i."""
        parts = self.blocks(U)
        parts.append(diagonal[:, None, None] * np.eye(4)[None])
        values = np.concatenate(parts).ravel()
        data = np.bincount(self.position, weights=values, minlength=self.nnz)
        return sp.csc_matrix((data, self.indices, self.indptr), shape=(self.size, self.size))
