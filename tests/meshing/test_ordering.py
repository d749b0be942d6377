"""Z-order of cells: a permutation that brings face neighbours near in memory."""

import numpy as np

from meshing.ordering import z_order


def _shuffled_grid(n=64, seed=0):
    """Unit squares of an n x n grid as quads (ccw node indices), in a random order."""
    ids = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    quads = np.stack([ids[:-1, :-1], ids[1:, :-1], ids[1:, 1:], ids[:-1, 1:]], axis=-1).reshape(-1, 4)
    x, y = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0), indexing="ij")
    points = np.stack([x.ravel(), y.ravel()], axis=1)
    return points, quads[np.random.default_rng(seed).permutation(len(quads))]


def _neighbour_distance(points, quads):
    """Median |index difference| over pairs of cells that share an edge."""
    centre = points[quads].mean(axis=1)
    where = {tuple(c): i for i, c in enumerate(centre)}
    gaps = [abs(i - where[(c[0] + 1.0, c[1])]) for i, c in enumerate(centre) if (c[0] + 1.0, c[1]) in where]
    gaps += [abs(i - where[(c[0], c[1] + 1.0)]) for i, c in enumerate(centre) if (c[0], c[1] + 1.0) in where]
    return float(np.median(gaps))


def test_z_order_is_a_permutation_that_brings_neighbours_together():
    points, quads = _shuffled_grid()
    order = z_order(points, quads)
    assert np.array_equal(np.sort(order), np.arange(len(quads)))
    # random order: median gap ~ n^2 / 3 = 1365; Z-order: a neighbour is within a few cells
    assert _neighbour_distance(points, quads) > 1000
    assert _neighbour_distance(points, quads[order]) <= 2


def test_z_order_follows_the_curve_on_a_2x2_block():
    """The four cells of a 2 x 2 grid come in Z order: (0,0), (1,0), (0,1), (1,1) (x bits even)."""
    points, quads = _shuffled_grid(n=2, seed=3)
    centres = points[quads[z_order(points, quads)]].mean(axis=1)
    assert np.array_equal(centres, [[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [1.5, 1.5]])


def test_z_order_of_no_cells_is_empty():
    assert len(z_order(np.zeros((0, 2)), np.zeros((0, 3), np.int64))) == 0
