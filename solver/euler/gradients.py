"""Cell-centre gradient operators, chosen by name: ``GRADIENTS.get(name)(face_mesh) -> (Gx, Gy)``.

Gx, Gy are sparse (C, C) CSR matrices on one pattern (columns sorted, no repeated entries) with
grad_x q = Gx @ q, grad_y q = Gy @ q for any cell field q (one column per variable). Linear
operators make the gradient one sparse product per step; ``discretisation.py`` keeps their
pattern and both weights for its compiled product.
"""

from __future__ import annotations

import scipy.sparse as sp

from .registry import Registry

GRADIENTS = Registry("gradient")


@GRADIENTS.register("least_squares")
def least_squares(fm):
    """Inverse-distance-squared weighted least squares over the node-neighbour stencil.

    For cell i with neighbours j (centres shifted by +-pitch across periodic faces),
    d_ij = x_j - x_i, w_ij = 1/|d_ij|^2: grad q_i = M_i^-1 sum_j w_ij d_ij (q_j - q_i),
    M_i = sum_j w_ij d_ij d_ij^T. Exact for linear fields on any mesh. The weights are
    ``connectivity.least_squares_weights``'s (compiled; A2 medium 23,548 cells: see docs/euler.md).
    """
    from . import connectivity  # numba: not loaded by a case's settings check (adapter.py reads GRADIENTS)

    n = fm.n_cells
    indptr, indices, weight_x, weight_y = connectivity.least_squares_weights(
        fm.centres, fm.stencil_cell, fm.stencil_other, fm.stencil_image, float(fm.pitch), n)
    return sp.csr_matrix((weight_x, indices, indptr), shape=(n, n)), sp.csr_matrix((weight_y, indices, indptr), shape=(n, n))
