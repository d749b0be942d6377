"""Compiled (numba) loops of the residual and the first-order Jacobian: one pass over the faces
each, scattering to the cells.

The flux and the limiter are chosen by their registry codes (``fluxes.face.face_flux``,
``limiter_functions.limit``): a kernel that took a compiled function as argument would be compiled anew
in every process (numba's cache keys such arguments by object). Every kernel is cached on disk
(``cache=True``, ``__pycache__`` next to the sources; ``compiled.py`` drops the cache when any of
the compiled sources changed): the first process compiles, later ones load.

The gradients, the limiter and the faces' fluxes and Jacobian blocks run on all of numba's
threads (``prange``). The results are those of one thread to the bit: each cell's values are its
own (gradients, limiter), and the face values, computed in parallel FACE_BLOCK faces at a time
into a small buffer, are added to the cells by one thread in face order, the order of the serial
loop (a floating-point sum depends on its order).
"""

from __future__ import annotations

import math

import numpy as np

from .compiled import compiled, compiled_parallel, prange

from .fluxes.face import face_flux
from .limiter_functions import limit
from .state_functions import normal_flux, primitive

FACE_BLOCK = 16384
"""Faces computed in parallel before their values are added to the cells: a buffer of 0.5 MB
(fluxes) or 4 MB (Jacobian blocks) whatever the mesh, instead of arrays the size of the faces
(A2 medium has 35,094 interior faces: three blocks, three parallel launches a kernel)."""
CHUNK = 256
"""Cells or faces a parallel iteration takes (its work arrays made once for them). A count of
parts from numba's ``get_num_threads`` inside a kernel would make it uncacheable (a dynamic global)."""


@compiled
def _span(count, part):
    """[start, stop) of chunk ``part`` of range(count) in CHUNK-long chunks."""
    return part * CHUNK, min(count, (part + 1) * CHUNK)


@compiled
def _chunks(count):
    """How many CHUNK-long chunks cover range(count)."""
    return (count + CHUNK - 1) // CHUNK


@compiled_parallel
def gradients(q, indptr, indices, weight_x, weight_y, grad):
    """grad (C, 2, 4) = (Gx q, Gy q), the gradient operators' rows on one CSR pattern (their union)."""
    for i in prange(q.shape[0]):
        for v in range(4):
            grad[i, 0, v] = 0.0
            grad[i, 1, v] = 0.0
        for k in range(indptr[i], indptr[i + 1]):
            j, wx, wy = indices[k], weight_x[k], weight_y[k]
            for v in range(4):
                grad[i, 0, v] += wx * q[j, v]
                grad[i, 1, v] += wy * q[j, v]


@compiled_parallel
def limiter_values(code, q, grad, node_cells, node_start, cell_nodes, cell_start, face_r, face_start, eps2, phi):
    """phi (C, 4): per cell and variable the minimum over the cell's faces of ``limit(code, d1, d2,
    eps2)``, d2 = grad q . r_face, d1 = q_max - q (d2 > 0) or q_min - q, the extremes over the cell
    and its node neighbours (the maxima of each node group, then of the cell's node groups).
    ``*_start``: offsets of the groups in the arrays before them, with the total appended."""
    n_groups = node_start.shape[0] - 1
    group_max = np.empty((n_groups, 4))
    group_min = np.empty((n_groups, 4))
    for g in prange(n_groups):
        for v in range(4):
            group_max[g, v] = -np.inf
            group_min[g, v] = np.inf
        for k in range(node_start[g], node_start[g + 1]):
            c = node_cells[k]
            for v in range(4):
                group_max[g, v] = max(group_max[g, v], q[c, v])
                group_min[g, v] = min(group_min[g, v], q[c, v])
    for part in prange(_chunks(q.shape[0])):
        bounds = np.empty((3, 4))  # to q_max, to q_min, phi of one cell
        to_max, to_min, value = bounds[0], bounds[1], bounds[2]
        first, stop = _span(q.shape[0], part)
        for i in range(first, stop):
            for v in range(4):
                to_max[v], to_min[v], value[v] = -np.inf, np.inf, np.inf
            for k in range(cell_start[i], cell_start[i + 1]):
                g = cell_nodes[k]
                for v in range(4):
                    to_max[v] = max(to_max[v], group_max[g, v])
                    to_min[v] = min(to_min[v], group_min[g, v])
            for v in range(4):
                to_max[v] -= q[i, v]
                to_min[v] -= q[i, v]
            for k in range(face_start[i], face_start[i + 1]):
                rx, ry = face_r[k, 0], face_r[k, 1]
                for v in range(4):
                    d2 = rx * grad[i, 0, v] + ry * grad[i, 1, v]
                    value[v] = min(value[v], limit(code, to_max[v] if d2 > 0.0 else to_min[v], d2, eps2[i]))
            for v in range(4):
                phi[i, v] = value[v]


@compiled
def _face_state(q, grad, phi, cell, rx, ry, out):
    """q + r . (phi grad q) of ``cell`` into out; False where its density or pressure is not positive."""
    for v in range(4):
        out[v] = q[cell, v] + (rx * (grad[cell, 0, v] * phi[cell, v]) + ry * (grad[cell, 1, v] * phi[cell, v]))
    return not (out[0] <= 0.0 or out[3] <= 0.0)


@compiled_parallel
def interior_residual(code, second_order, q, grad, phi, owner, neighbour, r_owner, r_neighbour, normal, length,
                      gamma, residual, block=FACE_BLOCK):
    """residual += the interior faces' fluxes F(q_L, q_R) |f| out of the owners, into the
    neighbours. Second order: q_L, q_R reconstructed with the limited slopes phi grad q, both sides first
    order where either reconstruction has a non-positive density or pressure. ``block`` faces at a
    time: their fluxes on all threads, then added to the cells in face order."""
    n_faces = owner.shape[0]
    values = np.empty((min(block, n_faces), 4))
    for start in range(0, n_faces, block):
        count = min(block, n_faces - start)
        for part in prange(_chunks(count)):
            qL, qR = np.empty(4), np.empty(4)
            first, stop = _span(count, part)
            for f in range(start + first, start + stop):
                o, n = owner[f], neighbour[f]
                if not (second_order
                        and _face_state(q, grad, phi, o, r_owner[f, 0], r_owner[f, 1], qL)
                        and _face_state(q, grad, phi, n, r_neighbour[f, 0], r_neighbour[f, 1], qR)):
                    for v in range(4):
                        qL[v], qR[v] = q[o, v], q[n, v]
                flux = face_flux(code, qL[0], qL[1], qL[2], qL[3], qR[0], qR[1], qR[2], qR[3],
                                 normal[f, 0], normal[f, 1], gamma)
                for v in range(4):
                    values[f - start, v] = flux[v] * length[f]
        for f in range(start, start + count):
            o, n = owner[f], neighbour[f]
            for v in range(4):
                residual[o, v] += values[f - start, v]
                residual[n, v] -= values[f - start, v]


@compiled
def boundary_states(second_order, q, grad, phi, owner, r_boundary, q_in):
    """q_in (B, 4): the states reconstructed to boundary faces (first order where not positive)."""
    state = np.empty(4)
    for b in range(owner.shape[0]):
        c = owner[b]
        good = second_order and _face_state(q, grad, phi, c, r_boundary[b, 0], r_boundary[b, 1], state)
        for v in range(4):
            q_in[b, v] = state[v] if good else q[c, v]


@compiled
def scatter_add(cells, values, out):
    """out[cells[k]] += values[k] (repeated cells accumulate)."""
    for k in range(cells.shape[0]):
        for v in range(values.shape[1]):
            out[cells[k], v] += values[k, v]


@compiled
def _wave_speed(q, cell, other, nx, ny, gamma):
    """|u.n| + a of the mean of the states of ``cell`` and ``other`` (the same cell at a boundary face)."""
    rho, u, v, p = (0.5 * (q[cell, 0] + q[other, 0]), 0.5 * (q[cell, 1] + q[other, 1]),
                    0.5 * (q[cell, 2] + q[other, 2]), 0.5 * (q[cell, 3] + q[other, 3]))
    return abs(u * nx + v * ny) + math.sqrt(gamma * p / rho)


@compiled
def spectral_sum(q, owner, neighbour, normal, length, gamma, boundary_owner, boundary_normal, boundary_length,
                 boundary_start, total):
    """total (C,) = sum over a cell's faces of (|u.n| + a) |f| (``implicit.spectral_sum``): interior
    faces at the mean of both sides' states (the owners' sums plus the neighbours'), then each
    boundary's faces at the inside state, one boundary's sums at a time (numpy's bincounts, in
    their order: the same bits). ``boundary_*``: the boundaries' faces one after the other, boundary
    b's at boundary_start[b]:boundary_start[b + 1]."""
    part = np.zeros(total.shape[0])
    for i in range(total.shape[0]):
        total[i] = 0.0
    for f in range(owner.shape[0]):
        o, n = owner[f], neighbour[f]
        lam = _wave_speed(q, o, n, normal[f, 0], normal[f, 1], gamma) * length[f]
        total[o] += lam
        part[n] += lam
    for i in range(total.shape[0]):
        total[i] += part[i]
    for b in range(boundary_start.shape[0] - 1):
        for i in range(total.shape[0]):
            part[i] = 0.0
        for f in range(boundary_start[b], boundary_start[b + 1]):
            c = boundary_owner[f]
            part[c] += _wave_speed(q, c, c, boundary_normal[f, 0], boundary_normal[f, 1], gamma) * boundary_length[f]
        for i in range(total.shape[0]):
            total[i] += part[i]


@compiled
def _blended_flux(code, sigma, qa, qb, nx, ny, gamma, out):
    """sigma F(qa, qb) + (1 - sigma) (F(qa) + F(qb))/2 (F the flux ``code``) into out."""
    flux = face_flux(code, qa[0], qa[1], qa[2], qa[3], qb[0], qb[1], qb[2], qb[3], nx, ny, gamma)
    if sigma == 1.0:
        for v in range(4):
            out[v] = flux[v]
        return
    fa = normal_flux(qa[0], qa[1], qa[2], qa[3], nx, ny, gamma)
    fb = normal_flux(qb[0], qb[1], qb[2], qb[3], nx, ny, gamma)
    for v in range(4):
        out[v] = sigma * flux[v] + (1.0 - sigma) * (0.5 * (fa[v] + fb[v]))


@compiled
def _primitive_into(U, gamma, out):
    out[0], out[1], out[2], out[3] = primitive(U[0], U[1], U[2], U[3], gamma)


@compiled_parallel
def interior_jacobian(code, sigma, U, owner, neighbour, normal, length, gamma, step, blocks_of_face, data,
                      block=FACE_BLOCK):
    """data (blocks, 4, 4) += the interior faces' blocks: A_K = dF/dU_K |f| (K = L, R) by forward
    differences, A_K[:, j] = (F(U_K + h_j e_j) - F(U)) / h_j, h_j = step (|U_K,j| + 1), F the
    ``_blended_flux`` of q(U_L), q(U_R); at the blocks (o,o) += A_L, (o,n) += A_R, (n,o) -= A_L,
    (n,n) -= A_R, whose indices are the rows of ``blocks_of_face`` (F, 4). ``block`` faces at a
    time: their A_L, A_R on all threads, then added to the blocks in face order."""
    n_faces = owner.shape[0]
    values = np.empty((min(block, n_faces), 2, 4, 4))  # [face, side, a, j]
    for start in range(0, n_faces, block):
        count = min(block, n_faces - start)
        for part in prange(_chunks(count)):
            work = np.empty((7, 4))
            UL, UR, qL, qR, shifted, base, moved = work[0], work[1], work[2], work[3], work[4], work[5], work[6]
            first, stop = _span(count, part)
            for f in range(start + first, start + stop):
                o, n = owner[f], neighbour[f]
                nx, ny, size = normal[f, 0], normal[f, 1], length[f]
                for v in range(4):
                    UL[v], UR[v] = U[o, v], U[n, v]
                _primitive_into(UL, gamma, qL)
                _primitive_into(UR, gamma, qR)
                _blended_flux(code, sigma, qL, qR, nx, ny, gamma, base)
                for side in range(2):
                    Uk = UL if side == 0 else UR
                    for j in range(4):
                        h = step * (abs(Uk[j]) + 1.0)
                        kept = Uk[j]
                        Uk[j] = kept + h
                        _primitive_into(Uk, gamma, shifted)
                        Uk[j] = kept
                        if side == 0:
                            _blended_flux(code, sigma, shifted, qR, nx, ny, gamma, moved)
                        else:
                            _blended_flux(code, sigma, qL, shifted, nx, ny, gamma, moved)
                        for a in range(4):
                            values[f - start, side, a, j] = (moved[a] - base[a]) / h * size
        for f in range(start, start + count):
            for side in range(2):
                plus, minus = blocks_of_face[f, side], blocks_of_face[f, 2 + side]
                for j in range(4):
                    for a in range(4):
                        value = values[f - start, side, a, j]
                        data[plus, a, j] += value
                        data[minus, a, j] -= value


@compiled
def add_blocks(block_index, blocks, data):
    """data[block_index[k]] += blocks[k] (4x4 each)."""
    for k in range(block_index.shape[0]):
        for a in range(4):
            for b in range(4):
                data[block_index[k], a, b] += blocks[k, a, b]


def load():
    """Call every kernel once on a one-cell, one-face problem of the solver's array types, so that
    numba initialises itself and loads (or, with an empty cache, compiles) them when this module is
    imported rather than in the first solve: A2 medium's solve timed without that fixed cost."""
    from . import gram_schmidt  # noqa: F401 - the single-precision GMRES basis's pass, loaded on import
    from .state import physical_flux, to_conservative, to_primitive

    one = np.ones((1, 4))
    index, start = np.zeros(1, np.int32), np.array([0, 1], np.int32)  # mesh.INDEX, the solver's index type
    r, grad, out = np.zeros((1, 2)), np.zeros((1, 2, 4)), np.zeros((1, 4))
    gradients(one, start, index, np.zeros(1), np.zeros(1), grad)
    limiter_values(0, one, grad, index, start, index, start, r, start, np.ones(1), out)
    for second_order in (False, True):
        interior_residual(0, second_order, one, grad, one, index, index, r, r, np.ones((1, 2)), np.ones(1), 1.4, out)
        boundary_states(second_order, one, grad, one, index, r, out)
    scatter_add(index, one, out)
    spectral_sum(one, index, index, np.ones((1, 2)), np.ones(1), 1.4, index, np.ones((1, 2)), np.ones(1),
                 np.array([0, 1]), np.zeros(1))
    for dtype in (np.float64, np.float32):  # the Jacobian's values in either precision (jacobian.py)
        blocks = np.zeros((1, 4, 4), dtype)
        interior_jacobian(0, 1.0, to_conservative(one, 1.4), index, index, np.ones((1, 2)), np.ones(1), 1.4, 1e-8,
                          np.zeros((1, 4), np.int32), blocks)
        add_blocks(index, np.zeros((1, 4, 4)), blocks)
    to_primitive(one, 1.4)
    physical_flux(one, np.ones((1, 2)), 1.4)


load()
