"""Face connectivity of periodic passages and the least-squares gradient (exact for linear fields)."""

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from meshing.passage_mesh import PassageMesh
from solver.euler.conditions import EulerSettings, EulerFlowConditions
from solver.euler.errors import MeshError
from solver.euler.gradients import GRADIENTS
from solver.euler.mesh import build_face_mesh
from solver.euler.solve import solve_passage


@pytest.mark.parametrize("cell", ["quad", "triangle"])
@pytest.mark.parametrize("blade", [False, True])
def test_faces_close_every_cell(cell, blade):
    """sum over a cell's faces of n |f| = 0 (closed cells), areas add up to the domain area."""
    mesh = plate_cascade(cell=cell, blade=blade, wave=0.1, jitter=0.3)
    fm = build_face_mesh(mesh)
    total = np.zeros((fm.n_cells, 2))
    sn = fm.face_normal * fm.face_length[:, None]
    np.add.at(total, fm.face_owner, sn)
    np.add.at(total, fm.face_neighbour, -sn)
    for b in fm.boundaries.values():
        np.add.at(total, b.owner, b.normal * b.length[:, None])
    assert np.abs(total).max() < 1e-14
    assert fm.areas.sum() == pytest.approx(3.0 * mesh.pitch, rel=1e-13)
    n_periodic = np.count_nonzero(fm.face_shift[:, 1])
    assert n_periodic == len(mesh.boundary_edges["periodic_lower"])
    # periodic neighbour images sit next to their owner (across the face, not a pitch away)
    near = fm.centres[fm.face_neighbour] + fm.face_shift - fm.centres[fm.face_owner]
    assert np.hypot(*near.T).max() < 0.5 * mesh.pitch


@pytest.mark.parametrize("cell", ["quad", "triangle"])
def test_least_squares_gradient_exact_for_linear_fields(cell):
    """A field linear in x and periodic in y (q = a x + c) and the y-linear field seen through
    the periodic images (gradient of y with the shift) are differentiated to round-off."""
    fm = build_face_mesh(plate_cascade(cell=cell, blade=True, wave=0.1, jitter=0.3))
    gx, gy = GRADIENTS.get("least_squares")(fm)
    x = fm.centres[:, 0]
    assert np.abs(gx @ (2.0 * x + 1.0) - 2.0).max() < 1e-11
    assert np.abs(gy @ x).max() < 1e-11


def test_mesh_errors_name_the_field():
    mesh = plate_cascade()
    bad = PassageMesh(mesh.points, mesh.triangles, mesh.quads, mesh.boundary_edges,
                        mesh.periodic_pairs, pitch=mesh.pitch * 1.01)
    with pytest.raises(MeshError, match="periodic_pairs"):
        build_face_mesh(bad)
    edges = dict(mesh.boundary_edges)
    del edges["blade"]
    with pytest.raises(MeshError, match="boundary edges of the cells are in no mesh.boundary_edges group"):
        build_face_mesh(PassageMesh(mesh.points, mesh.triangles, mesh.quads, edges,
                                      mesh.periodic_pairs, mesh.pitch))
    edges = dict(mesh.boundary_edges)
    edges["wall"] = edges.pop("blade")  # a physical boundary the boundary conditions do not name
    with pytest.raises(MeshError, match=r"physical boundaries \['inlet', 'outlet', 'wall'\] are not those"):
        solve_passage(PassageMesh(mesh.points, mesh.triangles, mesh.quads, edges, mesh.periodic_pairs, mesh.pitch),
                      EulerFlowConditions(0.0, 0.5), EulerSettings(progress=False))
    with pytest.raises(ValueError, match="limiter 'minmod' is not known"):
        from solver.euler.limiters import LIMITERS

        LIMITERS.get("minmod")
    with pytest.raises(ValueError, match="cfl_start = -1"):
        EulerSettings(cfl_start=-1)


@pytest.mark.parametrize("cell", ["quad", "triangle"])
def test_node_groups_give_the_stencil_extremes(cell):
    """The extreme over a cell's node groups equals the extreme over the cell and its
    node-neighbour stencil (periodic neighbours included), exactly, for a random field."""
    fm = build_face_mesh(plate_cascade(cell=cell, wave=0.1, jitter=0.3))
    q = np.random.default_rng(4).normal(size=(fm.n_cells, 3))
    at_nodes = np.maximum.reduceat(q[fm.node_cells], fm.node_start, axis=0)
    via_nodes = np.maximum.reduceat(at_nodes[fm.cell_nodes], fm.cell_start, axis=0)
    via_stencil = q.copy()
    np.maximum.at(via_stencil, fm.stencil_cell, q[fm.stencil_other])
    assert np.array_equal(via_nodes, via_stencil)
    assert np.any(fm.stencil_shift[:, 1] != 0)  # the stencil does cross the periodic boundaries


def test_index_arrays_are_int32_and_the_stencil_shift_is_its_image_times_the_pitch():
    """Every index array of the face mesh is int32 (mesh.INDEX); the stencil's shifts, kept as
    int8 image numbers, are (0, image * pitch), the periodic offset between the two centres: the
    other's image lies next to the cell (within the stencil's reach, far less than a pitch)."""
    fm = build_face_mesh(plate_cascade(cell="triangle", wave=0.1, jitter=0.3))
    indices = [fm.face_owner, fm.face_neighbour, fm.stencil_cell, fm.stencil_other, fm.node_cells, fm.node_start,
               fm.cell_nodes, fm.cell_start, *(b.owner for b in fm.boundaries.values()),
               *(b.nodes for b in fm.boundaries.values())]
    assert all(array.dtype == np.int32 for array in indices)
    assert fm.stencil_image.dtype == np.int8 and set(np.unique(fm.stencil_image)) == {-1, 0, 1}
    shift = fm.stencil_shift
    assert shift.shape == (len(fm.stencil_cell), 2) and not shift[:, 0].any()
    assert np.array_equal(shift[:, 1], fm.stencil_image * fm.pitch)
    reach = np.linalg.norm(fm.centres[fm.stencil_other] + shift - fm.centres[fm.stencil_cell], axis=1)
    assert reach.max() < 0.5 * fm.pitch


def test_an_index_beyond_int32_is_a_mesh_error():
    from solver.euler.mesh import index_array

    assert index_array(np.array([0, 2**31 - 1])).dtype == np.int32
    with pytest.raises(MeshError, match="index of the mesh \\(2147483648\\) is beyond 2147483647"):
        index_array(np.array([0, 2**31]))


@pytest.mark.parametrize("cell", ["quad", "triangle"])
def test_the_stencil_is_every_pair_of_cells_sharing_a_node(cell):
    """The compiled stencil (connectivity.stencil) against a set built cell by cell in Python: every
    (cell, other, image) of distinct cells sharing a node once periodic partners are identified,
    image = the pitches between the two cells' copies of that node, sorted by cell, other, image."""
    mesh = plate_cascade(cell=cell, n_up=3, n_blade=5, n_down=3, ny=4, wave=0.1, jitter=0.3)
    fm = build_face_mesh(mesh)
    lower = {int(upper): int(low) for low, upper in mesh.periodic_pairs}
    cells = [*map(tuple, mesh.triangles), *map(tuple, mesh.quads)]
    at_node = {}
    for c, nodes in enumerate(cells):
        for node in nodes:
            at_node.setdefault(lower.get(node, node), []).append((c, int(node in lower)))
    expected = sorted({(a, b, image_a - image_b) for group in at_node.values()
                       for a, image_a in group for b, image_b in group if a != b})
    assert list(zip(fm.stencil_cell.tolist(), fm.stencil_other.tolist(), fm.stencil_image.tolist())) == expected


def test_the_block_pattern_is_that_of_numpy_unique():
    """connectivity.block_pattern gives np.unique's sorted blocks and inverse for repeated, unsorted pairs."""
    from solver.euler.connectivity import block_pattern

    rng = np.random.default_rng(5)
    rows, cols = rng.integers(0, 40, 500), rng.integers(0, 40, 500)
    unique, inverse = np.unique(rows * 40 + cols, return_inverse=True)
    indptr, indices, block_of = block_pattern(rows, cols, 40)
    assert np.array_equal(indptr, np.concatenate([[0], np.cumsum(np.bincount(unique // 40, minlength=40))]))
    assert np.array_equal(indices, unique % 40) and np.array_equal(block_of, inverse)
