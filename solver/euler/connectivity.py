"""Compiled (numba) loops of a passage's set-up: the face mesh's node groups and node-neighbour
stencil, the least-squares gradient's weights and the Jacobian's block pattern.

They replace numpy code that sorted every cell-node incidence pair as one array, built the
gradient operators through scipy's COO and complex CSR matrices and sorted every listed Jacobian
block (``np.unique``); the outputs are those arrays to the bit (the same values summed in the same
order, no fastmath) in about a third of the time (A2 medium's ``Passage``: 93-107 -> 32-40 ms
CPU; docs/euler.md, "The Passage builds compiled").
Each loop is serial: the set-up runs on one thread (``cores.py`` measures the free cores over it).
"""

from __future__ import annotations

import numpy as np

from .compiled import compiled


@compiled
def node_groups(node_of, n_nodes):
    """The cell-node incidences grouped by node, each group in incidence order: (order, start,
    group). ``order`` (I,) the incidences group by group (numpy's stable argsort of ``node_of``);
    ``start`` (G + 1,) where each group begins in ``order``, the total appended; ``group`` (I,)
    each incidence's group. Groups are the nodes that occur (G of them), numbered in node order."""
    count = np.zeros(n_nodes + 1, np.int64)
    for e in range(node_of.shape[0]):
        count[node_of[e] + 1] += 1
    group_of_node = np.full(n_nodes, -1, np.int64)
    groups = 0
    for node in range(n_nodes):
        if count[node + 1] > 0:
            group_of_node[node] = groups
            groups += 1
        count[node + 1] += count[node]
    order = np.empty(node_of.shape[0], np.int64)
    fill = count[:n_nodes].copy()
    group = np.empty(node_of.shape[0], np.int64)
    for e in range(node_of.shape[0]):
        node = node_of[e]
        order[fill[node]] = e
        fill[node] += 1
        group[e] = group_of_node[node]
    start = np.empty(groups + 1, np.int64)
    for node in range(n_nodes):
        if group_of_node[node] >= 0:
            start[group_of_node[node]] = count[node]
    start[groups] = node_of.shape[0]
    return order, start, group


@compiled
def stencil(cell_of, cell_start, group, offset, order, group_start):
    """All (cell, other, image) triples of distinct cells sharing a canonical node, unique and
    sorted by cell, other, image; image = the offset of the cell's incidence minus the other's
    (periodic images, -1, 0 or 1). ``cell_of`` (I,) each incidence's cell, the incidences of cell
    i at cell_start[i]:cell_start[i + 1]; ``group``, ``order``, ``group_start``: ``node_groups``."""
    n_cells = cell_start.shape[0] - 1
    bound = 0
    for e in range(cell_of.shape[0]):
        g = group[e]
        bound += group_start[g + 1] - group_start[g]
    cells = np.empty(bound, np.int64)
    others = np.empty(bound, np.int64)
    images = np.empty(bound, np.int8)
    keys = np.empty(bound, np.int64)  # one cell's candidates: other * 3 + image + 1
    size = 0
    for i in range(n_cells):
        found = 0
        for e in range(cell_start[i], cell_start[i + 1]):
            g = group[e]
            for p in range(group_start[g], group_start[g + 1]):
                c = order[p]
                if cell_of[c] != i:
                    key = np.int64(cell_of[c]) * 3 + (offset[e] - offset[c] + 1)
                    k = found
                    while k > 0 and keys[k - 1] > key:  # insertion sort: a cell has ~12-30 candidates
                        keys[k] = keys[k - 1]
                        k -= 1
                    keys[k] = key
                    found += 1
        for k in range(found):
            if k == 0 or keys[k] != keys[k - 1]:
                cells[size] = i
                others[size] = keys[k] // 3
                images[size] = keys[k] % 3 - 1
                size += 1
    return cells[:size].copy(), others[:size].copy(), images[:size].copy()


@compiled
def least_squares_weights(centres, cell, other, image, pitch, n_cells):
    """The least-squares gradient operators (``gradients.least_squares``) as one canonical CSR
    pattern, columns sorted: (indptr, indices, weight_x, weight_y). Over the stencil (sorted by
    cell, other, image): d = x_other + (0, image pitch) - x_cell, w = 1 / |d|^2, M = sum w d d^T
    by cell, c = w M^-1 d; a row's entries of one other cell (two images) summed, its diagonal
    -sum of the row's c. Every product and sum in the order of the numpy and scipy code it
    replaces (bincount's and COO's sums in the stencil's order)."""
    n = cell.shape[0]
    w = np.empty(n)
    dx = np.empty(n)
    dy = np.empty(n)
    mxx = np.zeros(n_cells)
    mxy = np.zeros(n_cells)
    myy = np.zeros(n_cells)
    for k in range(n):
        i, j = cell[k], other[k]
        dx[k] = (centres[j, 0] + 0.0) - centres[i, 0]
        dy[k] = (centres[j, 1] + float(image[k]) * pitch) - centres[i, 1]
        w[k] = 1.0 / (dx[k] * dx[k] + dy[k] * dy[k])
        mxx[i] += w[k] * (dx[k] * dx[k])
        mxy[i] += w[k] * dx[k] * dy[k]
        myy[i] += w[k] * (dy[k] * dy[k])
    cx = np.empty(n)
    cy = np.empty(n)
    diagonal_x = np.zeros(n_cells)
    diagonal_y = np.zeros(n_cells)
    for k in range(n):
        i = cell[k]
        det = mxx[i] * myy[i] - mxy[i] * mxy[i]
        cx[k] = w[k] * (myy[i] * dx[k] - mxy[i] * dy[k]) / det
        cy[k] = w[k] * (mxx[i] * dy[k] - mxy[i] * dx[k]) / det
        diagonal_x[i] += cx[k]
        diagonal_y[i] += cy[k]
    indptr = np.zeros(n_cells + 1, np.int32)
    indices = np.empty(n + n_cells, np.int32)
    weight_x = np.empty(n + n_cells)
    weight_y = np.empty(n + n_cells)
    size, k = 0, 0
    for i in range(n_cells):
        placed = False  # the diagonal, at its column among the row's others
        while k < n and cell[k] == i:
            if not placed and other[k] > i:
                indices[size], weight_x[size], weight_y[size] = i, -diagonal_x[i], -diagonal_y[i]
                size += 1
                placed = True
            if size > indptr[i] and indices[size - 1] == other[k]:  # the other's second image
                weight_x[size - 1] += cx[k]
                weight_y[size - 1] += cy[k]
            else:
                indices[size], weight_x[size], weight_y[size] = other[k], cx[k], cy[k]
                size += 1
            k += 1
        if not placed:
            indices[size], weight_x[size], weight_y[size] = i, -diagonal_x[i], -diagonal_y[i]
            size += 1
        indptr[i + 1] = size
    return indptr, indices[:size].copy(), weight_x[:size].copy(), weight_y[:size].copy()


@compiled
def block_pattern(block_row, block_col, n_rows):
    """Block-CSR structure of the listed (row, col) blocks: (indptr (n_rows + 1,), indices, block_of),
    the columns of each row sorted and unique, ``block_of`` each listed pair's block (what numpy's
    ``np.unique`` of row * n + col with ``return_inverse`` gives, without sorting all the pairs)."""
    n = block_row.shape[0]
    start = np.zeros(n_rows + 1, np.int64)
    for k in range(n):
        start[block_row[k] + 1] += 1
    for r in range(n_rows):
        start[r + 1] += start[r]
    fill = start[:n_rows].copy()
    by_row = np.empty(n, np.int64)
    for k in range(n):
        by_row[fill[block_row[k]]] = k
        fill[block_row[k]] += 1
    indptr = np.zeros(n_rows + 1, np.int64)
    indices = np.empty(n, np.int64)
    block_of = np.empty(n, np.int64)
    size = 0
    for r in range(n_rows):
        first = size
        for p in range(start[r], start[r + 1]):
            column = block_col[by_row[p]]
            at = first
            while at < size and indices[at] < column:
                at += 1
            if at == size or indices[at] != column:
                for m in range(size, at, -1):
                    indices[m] = indices[m - 1]
                indices[at] = column
                size += 1
        for p in range(start[r], start[r + 1]):
            k = by_row[p]
            at = first
            while indices[at] != block_col[k]:
                at += 1
            block_of[k] = at
        indptr[r + 1] = size
    return indptr, indices[:size].copy(), block_of


def load():
    """Call every loop once on a one-cell problem of the types the set-up passes, so that numba
    loads (or, with an empty cache, compiles) them on import, not in the first solve's set-up
    (as ``kernels.load``)."""
    index, one = np.zeros(1, np.int64), np.array([0, 1], np.int64)
    order, start, group = node_groups(index, 1)
    stencil(index, one, group, index, order, start)
    small = np.zeros(1, np.int32)
    least_squares_weights(np.zeros((1, 2)), small, small, np.zeros(1, np.int8), 1.0, 1)
    block_pattern(index, index, 1)


load()
