"""Cells in the order of a space-filling curve, so that neighbouring cells are near in memory.

gmsh returns a passage's triangles in an order in which a cell's face neighbours lie thousands
of indices away (A2 finer, 84,634 cells: median |owner - neighbour| 7,976 over the faces). A
finite-volume solver gathers the states of both sides of every face and scatters the fluxes
back, so that order costs cache misses in every residual evaluation. Sorting the cells by the
Morton (Z-order) key of their centroids (Morton 1966, IBM technical report; the bits of the
quantised x and y interleaved) brings the median down to 3 (90 % within 55): on A2 finer the
Euler residual took 43-46 ms instead of 53-54 ms (limiter frozen), the Jacobian's blocks
147-157 ms instead of 163-173 ms. The key only orders memory: the mesh is the same.
"""

from __future__ import annotations

import numpy as np

BITS = 16  # per coordinate: 65,536 x 65,536 key cells over the bounding square


def _spread(v: np.ndarray) -> np.ndarray:
    """The 16 low bits of ``v`` moved to the even bit positions of a 32-bit key."""
    v = v.astype(np.uint64)
    for shift, mask in ((8, 0x00FF00FF), (4, 0x0F0F0F0F), (2, 0x33333333), (1, 0x55555555)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


def z_order(points: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Permutation of ``cells`` (n, k node indices into ``points`` (m, 2)) sorting them by the
    Morton key of their centroids (ties keep their order)."""
    if len(cells) == 0:
        return np.arange(0)
    centres = points[cells].mean(axis=1)
    low = centres.min(axis=0)
    span = max(float((centres.max(axis=0) - low).max()), np.finfo(float).tiny)
    grid = np.minimum(((centres - low) / span * (2**BITS - 1)).astype(np.int64), 2**BITS - 1)
    return np.argsort(_spread(grid[:, 0]) | (_spread(grid[:, 1]) << np.uint64(1)), kind="stable")
