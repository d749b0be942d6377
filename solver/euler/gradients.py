"""Cell-centre gradient operators, chosen by name: ``GRADIENTS.get(name)(face_mesh) -> (Gx, Gy)``.

Gx, Gy are sparse (C, C) matrices with grad_x q = Gx @ q, grad_y q = Gy @ q for any cell field q
(one column per variable). Linear operators make the gradient one sparse product per step.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .registry import Registry

GRADIENTS = Registry("gradient")


@GRADIENTS.register("least_squares")
def least_squares(fm):
    """Inverse-distance-squared weighted least squares over the node-neighbour stencil.

    For cell i with neighbours j (centres shifted by +-pitch across periodic faces),
    d_ij = x_j - x_i, w_ij = 1/|d_ij|^2: grad q_i = M_i^-1 sum_j w_ij d_ij (q_j - q_i),
    M_i = sum_j w_ij d_ij d_ij^T. Exact for linear fields on any mesh.
    """
    i, j = fm.stencil_cell, fm.stencil_other
    d = fm.centres[j] + fm.stencil_shift - fm.centres[i]
    w = 1.0 / np.einsum("ij,ij->i", d, d)
    n = fm.n_cells
    mxx = np.bincount(i, w * d[:, 0] ** 2, n)
    mxy = np.bincount(i, w * d[:, 0] * d[:, 1], n)
    myy = np.bincount(i, w * d[:, 1] ** 2, n)
    det = mxx * myy - mxy**2
    cx = w * (myy[i] * d[:, 0] - mxy[i] * d[:, 1]) / det[i]
    cy = w * (mxx[i] * d[:, 1] - mxy[i] * d[:, 0]) / det[i]
    cells = np.arange(n)
    rows = np.concatenate([i, cells])
    cols = np.concatenate([j, cells])
    gx = sp.csr_matrix((np.concatenate([cx, -np.bincount(i, cx, n)]), (rows, cols)), shape=(n, n))
    gy = sp.csr_matrix((np.concatenate([cy, -np.bincount(i, cy, n)]), (rows, cols)), shape=(n, n))
    return gx, gy
