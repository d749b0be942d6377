"""Downwind ordering of the cells from the couplings of a 4x4-block matrix (for ILU factors).

An incomplete factorisation of an upwind (hyperbolic) operator is strong when each cell comes
after the cells it takes its information from: the forward substitution then sweeps along the
flow (Bey & Wittum, Appl. Numer. Math. 23, 1997, "downwind numbering"). The direction comes from
the matrix alone: with s_ij = |A_ij|_F the coupling of row i to cell j, d_ij = s_ij - s_ji > 0
says that cell i depends on j more than j on i (the first-order upwind Jacobian of a face is
large on its upwind side), so j is upstream of i by the weight d_ij. The cells are then taken
greedily (Kahn's topological sort, cycles broken): next is the unnumbered cell whose unnumbered
upstream weight is least (a heap; O(n log n)). On a cascade passage, where the axial velocity is
positive everywhere, it follows the flow from the inlet; acoustic (upstream-running) coupling
and cycles are what the greedy break decides.
"""

from __future__ import annotations

import heapq

import numpy as np
import scipy.sparse as sp
from numba import njit

BLOCK = 4


@njit(cache=True)
def _greedy(indptr, indices, weight, n):
    """Order of the rows of the upstream graph (row i, column j, weight w > 0: j upstream of i)."""
    remaining = np.zeros(n)
    count = np.zeros(n + 1, np.int64)
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            remaining[i] += weight[p]
            count[indices[p] + 1] += 1
    for k in range(n):
        count[k + 1] += count[k]
    fill = count[:-1].copy()
    downstream = np.empty(len(indices), np.int64)
    downstream_weight = np.empty(len(indices))
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            downstream[fill[j]] = i
            downstream_weight[fill[j]] = weight[p]
            fill[j] += 1
    done = np.zeros(n, np.bool_)
    heap = [(remaining[i], i) for i in range(n)]
    heapq.heapify(heap)
    order = np.empty(n, np.int64)
    taken = 0
    while taken < n:
        left, j = heapq.heappop(heap)
        if done[j] or left != remaining[j]:  # a stale entry
            continue
        done[j] = True
        order[taken] = j
        taken += 1
        for q in range(count[j], count[j + 1]):
            i = downstream[q]
            if not done[i]:
                remaining[i] -= downstream_weight[q]
                heapq.heappush(heap, (remaining[i], i))
    return order


def downwind_order(indptr, indices, data) -> np.ndarray:
    """Cells in downwind order (see the module) from a 4x4-block BSR matrix's arrays (sorted)."""
    n = len(indptr) - 1
    strength = sp.csr_matrix((np.sqrt(np.einsum("bij,bij->b", data, data)), indices, indptr), shape=(n, n))
    upstream = (strength - strength.T).tocsr()
    upstream.setdiag(0.0)
    upstream.data = np.maximum(upstream.data, 0.0)
    upstream.eliminate_zeros()
    upstream.sort_indices()
    scale = upstream.data.max() if upstream.nnz else 1.0
    return _greedy(upstream.indptr.astype(np.int64), upstream.indices.astype(np.int64), upstream.data / scale, n)
