"""Finite-volume connectivity of a periodic passage mesh (cell-centred, triangles and quads).

Input: any object with ``points`` (N, 2), ``triangles`` (T, 3), ``quads`` (Q, 4) (ccw),
``boundary_edges`` (dict: boundary name -> (E, 2) node pairs; the groups whose nodes all have a
periodic partner are the periodic boundaries, the others the physical ones, whose names the
boundary conditions of the settings use: inlet, outlet, blade),
``periodic_pairs`` (P, 2) rows (lower, upper) with points[upper] = points[lower] + (0, pitch),
and ``pitch``. Cells are numbered triangles first, then quads.

Periodic faces: an upper node is identified with its lower partner ("canonical" node) and
carries an offset k = 1 (k = 0 otherwise). Two cell edges with the same canonical node pair form
one interior face; the neighbour's centre seen from the owner is x_nb + (k_owner - k_nb)(0, pitch),
so periodic faces are interior faces in every respect (flux and gradient stencil).

Memory: every index array is int32 (``INDEX``; a cell, node or face count beyond 2^31 - 1 is a
MeshError), and the stencil's periodic shifts are kept as one int8 image number a pair
(``stencil_image``; ``stencil_shift`` makes the (P, 2) shifts from it when asked). On A2 finer
(84,624 cells, 1.01 M stencil pairs) the face mesh holds 21 MB instead of 46 MB (the stencil 31
MB of them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bladegen.polygons import area_and_centroid

from . import connectivity
from .errors import MeshError

INDEX = np.int32
"""The integer type of every index array of the face mesh (and of the solver's patterns built on it)."""


def index_array(values) -> np.ndarray:
    """``values`` as an INDEX array; MeshError where a value does not fit."""
    values = np.asarray(values)
    if values.size and (values.max() > np.iinfo(INDEX).max or values.min() < np.iinfo(INDEX).min):
        raise MeshError(f"an index of the mesh ({int(values.max())}) is beyond {np.iinfo(INDEX).max}, the solver's limit")
    return values.astype(INDEX)


@dataclass(frozen=True)
class BoundaryFaces:
    """Faces of one boundary: owner cell, unit outward normal, length, midpoint, nodes (E, 2)."""

    owner: np.ndarray
    normal: np.ndarray
    length: np.ndarray
    midpoint: np.ndarray
    nodes: np.ndarray


@dataclass(frozen=True)
class FaceMesh:
    """Cell-centred connectivity. Interior faces (incl. periodic) have owner -> neighbour normals.

    ``face_shift`` (F, 2): add to the neighbour centre to get its image next to the owner.
    ``stencil_*``: node-neighbour pairs (cell, other cell, image of the other: its centre shifted
    by ``stencil_image`` pitches in y), sorted by cell, used by the gradients.
    ``node_cells`` / ``node_start``: the cells at each canonical node, grouped by node;
    ``cell_nodes`` / ``cell_start``: for each cell its nodes as indices of those groups. An
    extreme over a cell's node groups is the extreme over the cell and its node neighbours (the
    limiter's bounds) from 2 x (cell-node incidences) values instead of all stencil pairs.
    """

    n_cells: int
    centres: np.ndarray
    areas: np.ndarray
    face_owner: np.ndarray
    face_neighbour: np.ndarray
    face_normal: np.ndarray
    face_length: np.ndarray
    face_midpoint: np.ndarray
    face_shift: np.ndarray
    boundaries: dict
    stencil_cell: np.ndarray
    stencil_other: np.ndarray
    stencil_image: np.ndarray
    node_cells: np.ndarray
    node_start: np.ndarray
    cell_nodes: np.ndarray
    cell_start: np.ndarray
    pitch: float
    n_triangles: int

    @property
    def stencil_shift(self) -> np.ndarray:
        """(P, 2): add to the stencil's other centre to get its image next to the cell."""
        shift = np.zeros((len(self.stencil_image), 2))
        shift[:, 1] = self.stencil_image * self.pitch
        return shift


def _array(mesh, name, dtype, width):
    if not hasattr(mesh, name):
        raise MeshError(f"mesh has no attribute {name!r}; a PassageMesh-like object is required")
    return _as_array(getattr(mesh, name), name, dtype, width)


def _as_array(value, name, dtype, width):
    value = np.asarray(value)
    if value.size == 0:
        value = value.reshape(0, width)
    if value.ndim != 2 or value.shape[1] != width:
        raise MeshError(f"mesh.{name} must have shape (n, {width}), got {value.shape}")
    return value.astype(dtype)


def _validate(mesh):
    points = _array(mesh, "points", float, 2)
    tri = _array(mesh, "triangles", np.int64, 3)
    quad = _array(mesh, "quads", np.int64, 4)
    pairs = _array(mesh, "periodic_pairs", np.int64, 2)
    if not hasattr(mesh, "pitch") or not np.isfinite(mesh.pitch) or mesh.pitch <= 0:
        raise MeshError(f"mesh.pitch must be a positive number, got {getattr(mesh, 'pitch', None)!r}")
    if not isinstance(getattr(mesh, "boundary_edges", None), dict) or not mesh.boundary_edges:
        raise MeshError("mesh.boundary_edges must map boundary names to (E, 2) node pairs")
    if len(tri) + len(quad) == 0:
        raise MeshError("mesh has no cells (triangles and quads are both empty)")
    for name, cells in (("triangles", tri), ("quads", quad), ("periodic_pairs", pairs)):
        if cells.size and (cells.min() < 0 or cells.max() >= len(points)):
            raise MeshError(f"mesh.{name} refers to nodes outside 0..{len(points) - 1}")
    if len(pairs):
        offset = points[pairs[:, 1]] - points[pairs[:, 0]]
        error = np.abs(offset - [0.0, mesh.pitch]).max()
        if error > 1e-9 * max(1.0, mesh.pitch):
            raise MeshError(
                f"mesh.periodic_pairs: points[upper] - points[lower] must be (0, pitch={mesh.pitch}); "
                f"largest deviation {error:.3e}"
            )
    return points, tri, quad, pairs


def build_face_mesh(mesh) -> FaceMesh:
    """Face connectivity and geometry (vectorised) from a PassageMesh-like object."""
    points, tri, quad, pairs = _validate(mesh)
    pitch = float(mesh.pitch)
    n_nodes = len(points)
    canon = np.arange(n_nodes)
    k = np.zeros(n_nodes, dtype=np.int64)
    canon[pairs[:, 1]] = pairs[:, 0]
    k[pairs[:, 1]] = 1

    area_t, centre_t = area_and_centroid(points[tri])
    area_q, centre_q = area_and_centroid(points[quad])
    areas = np.concatenate([area_t, area_q])
    if np.any(areas <= 0):
        bad = np.flatnonzero(areas <= 0)[:5]
        raise MeshError(f"mesh cells {bad.tolist()} have non-positive area (must be ccw)")
    centres = np.concatenate([centre_t, centre_q])
    n_t = len(tri)
    n_cells = n_t + len(quad)

    # cell edges (a -> b, ccw) with their owning cell
    edge_a = np.concatenate([tri.ravel(), quad.ravel()])
    edge_b = np.concatenate([np.roll(tri, -1, axis=1).ravel(), np.roll(quad, -1, axis=1).ravel()])
    edge_cell = np.concatenate([np.repeat(np.arange(n_t), 3), np.repeat(np.arange(n_t, n_cells), 4)])
    ca, cb = canon[edge_a], canon[edge_b]
    key = np.minimum(ca, cb) * n_nodes + np.maximum(ca, cb)
    order = np.argsort(key, kind="stable")
    key_sorted = key[order]
    first_index = np.flatnonzero(np.concatenate([[True], key_sorted[1:] != key_sorted[:-1]]))  # np.unique's
    counts = np.diff(np.append(first_index, len(key_sorted)))  # return_index and return_counts, without its sort
    if np.any(counts > 2):
        raise MeshError(
            f"mesh has {int(np.sum(counts > 2))} edges shared by more than two cells (after "
            "identifying periodic nodes; a periodic mesh needs at least 3 cells across the pitch)"
        )
    twice = first_index[counts == 2]
    e_own, e_nb = order[twice], order[twice + 1]
    by_owner = np.argsort(edge_cell[e_own], kind="stable")  # faces in cell order: local gathers and scatters
    e_own, e_nb = e_own[by_owner], e_nb[by_owner]
    once = order[first_index[counts == 1]]

    def edge_geometry(edges):
        pa, pb = points[edge_a[edges]], points[edge_b[edges]]
        d = pb - pa
        length = np.hypot(d[:, 0], d[:, 1])
        normal = np.stack([d[:, 1], -d[:, 0]], axis=1) / length[:, None]
        return normal, length, 0.5 * (pa + pb)

    normal, length, midpoint = edge_geometry(e_own)
    shift = np.zeros((len(e_own), 2))
    shift[:, 1] = (k[edge_a[e_own]] - k[edge_b[e_nb]]) * pitch

    # boundary faces: match once-occurring edges to the tagged boundary edges; a group whose every
    # node has a periodic partner is a periodic boundary (its faces are interior faces), the rest
    # are the physical boundaries, named as the mesh names them
    tags = tuple(mesh.boundary_edges)
    paired = np.zeros(n_nodes, dtype=bool)
    paired[np.asarray(mesh.periodic_pairs, dtype=np.int64).ravel()] = True
    periodic_tags = [i for i, tag in enumerate(tags)
                     if np.size(mesh.boundary_edges[tag]) and paired[np.asarray(mesh.boundary_edges[tag])].all()]
    tag_keys, tag_ids = [], []
    for tag_id, tag in enumerate(tags):
        edges = _as_array(mesh.boundary_edges[tag], f"boundary_edges[{tag!r}]", np.int64, 2)
        tag_keys.append(edges.min(axis=1) * n_nodes + edges.max(axis=1))
        tag_ids.append(np.full(len(edges), tag_id))
    tag_keys, tag_ids = np.concatenate(tag_keys), np.concatenate(tag_ids)
    sort_tags = np.argsort(tag_keys)
    tag_keys, tag_ids = tag_keys[sort_tags], tag_ids[sort_tags]
    raw_a, raw_b = edge_a[once], edge_b[once]
    raw_key = np.minimum(raw_a, raw_b) * n_nodes + np.maximum(raw_a, raw_b)
    pos = np.clip(np.searchsorted(tag_keys, raw_key), 0, max(len(tag_keys) - 1, 0))
    found = tag_keys[pos] == raw_key if len(tag_keys) else np.zeros(len(once), bool)
    if not np.all(found):
        raise MeshError(
            f"{int(np.sum(~found))} boundary edges of the cells are in no mesh.boundary_edges group"
        )
    face_tag = tag_ids[pos]
    periodic_left = np.isin(face_tag, periodic_tags)
    if np.any(periodic_left):
        raise MeshError(
            f"{int(periodic_left.sum())} periodic boundary edges have no partner through "
            "mesh.periodic_pairs (every node of both periodic boundaries must be paired)"
        )
    boundaries = {}
    for tag_id, tag in enumerate(tags):
        if tag_id in periodic_tags:
            continue
        edges = once[face_tag == tag_id]
        b_normal, b_length, b_mid = edge_geometry(edges)
        boundaries[tag] = BoundaryFaces(
            owner=index_array(edge_cell[edges]), normal=b_normal, length=b_length, midpoint=b_mid,
            nodes=index_array(np.stack([edge_a[edges], edge_b[edges]], axis=1)),
        )

    node_of = canon[edge_a]  # canonical node of every cell-node incidence (in cell order)
    by_node, group_start, cell_nodes = connectivity.node_groups(node_of, n_nodes)
    cell_start = np.concatenate([[0], np.cumsum(np.bincount(edge_cell, minlength=n_cells))])
    s_cell, s_other, s_image = connectivity.stencil(edge_cell, cell_start, cell_nodes, k[edge_a], by_node, group_start)
    cell_start = cell_start[:-1]
    return FaceMesh(
        n_cells=n_cells, centres=centres, areas=areas,
        face_owner=index_array(edge_cell[e_own]), face_neighbour=index_array(edge_cell[e_nb]), face_normal=normal,
        face_length=length, face_midpoint=midpoint, face_shift=shift, boundaries=boundaries,
        stencil_cell=index_array(s_cell), stencil_other=index_array(s_other), stencil_image=s_image,
        node_cells=index_array(edge_cell[by_node]), node_start=index_array(group_start[:-1]),
        cell_nodes=index_array(cell_nodes),
        cell_start=index_array(cell_start),
        pitch=pitch,
        n_triangles=n_t,
    )
