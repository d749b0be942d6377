"""Fill-reducing ordering of the implicit matrix: METIS nested dissection of the cell graph.

The matrix V/dt + J1 has 4x4 blocks on the pattern of the cell graph (a cell and its face
neighbours), so an ordering of the cells, each cell's four unknowns kept together, orders the
matrix. Nested dissection (George 1973; METIS: Karypis & Kumar, SIAM J. Sci. Comput. 20, 1998)
splits the graph recursively by small separators numbered last; on 2D meshes its LU fill grows
as n log n and its work as n^1.5 (George 1973), as minimum degree does in practice, but with a
smaller constant on these passages. Measured on the A2 Jacobian at CFL ~1e3, single precision,
both orderings factorised with SuperLU's NATURAL ordering of the permuted matrix:

=========  ======  ====================  ====================
mesh       cells   MMD(A^T+A) fill/time  METIS ND fill/time
=========  ======  ====================  ====================
medium     23,550  10.6 M / 0.35 s       10.7 M / 0.30 s
fine       43,410  21.0 M / 0.79 s       20.7 M / 0.63 s
=========  ======  ====================  ====================

METIS (through pymetis, the ``fast`` extra) orders the medium cell graph in 0.08 s. Without
pymetis, ``nested_dissection`` returns None and the factors fall back to SuperLU's minimum
degree ordering (``factors.py``): slower, the same solution.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

try:
    import pymetis
except ImportError:  # the optional accelerator is missing: minimum degree instead
    pymetis = None

BLOCK = 4  # unknowns per cell


def cell_graph(matrix: sp.spmatrix, block: int = BLOCK) -> sp.csr_matrix:
    """Adjacency of the blocks of ``matrix`` (symmetrised, no self loops): block i ~ block j when
    the (i, j) or (j, i) block holds a structural non-zero (one entry per block is tested, the
    (0, 0) entry, present in every block of the Jacobian pattern)."""
    first = sp.csr_matrix(matrix)[::block, ::block]
    pattern = sp.csr_matrix((np.ones(first.nnz), first.indices, first.indptr), shape=first.shape)
    graph = (pattern + pattern.T).tocsr()
    graph.setdiag(0)
    graph.eliminate_zeros()
    graph.sort_indices()
    return graph


def nested_dissection(matrix: sp.spmatrix, block: int = BLOCK) -> np.ndarray | None:
    """Symmetric permutation p of the unknowns (factorise ``matrix[p][:, p]``), or None without
    pymetis. METIS's ``perm``: row i of the permuted matrix is row perm[i] of the original."""
    if pymetis is None:
        return None
    graph = cell_graph(matrix, block)
    cells = np.asarray(pymetis.nested_dissection(pymetis.CSRAdjacency(graph.indptr, graph.indices))[0])
    return (block * cells[:, None] + np.arange(block)[None, :]).ravel()
