"""Passage meshes: interface, periodicity, boundary loops, area, quality, levels, determinism."""


import numpy as np
import pytest
from helpers import REPO
from helpers.synthetic_blade import (
    A1_PITCH,
    LEVEL_POINTS,
    a1_like_blade,
    a1_like_spec,
    chain_loop,
    polygon_error_bound,
)

from bladegen.polygons import signed_area
from meshing.gmsh_model import BOUNDARY_NAMES
from meshing.passage_mesh import PassageMesh, build_passage_mesh, signed_areas
from meshing.quality import mesh_quality


@pytest.fixture(scope="module")
def meshes():
    """Triangle meshes of the synthetic blade at each level (points per surface 100/200/400)."""
    return {level: build_passage_mesh(a1_like_spec(n), level) for level, n in LEVEL_POINTS.items()}


@pytest.fixture(scope="module")
def quad_mesh():
    return build_passage_mesh(a1_like_spec(100), "coarse", quads=True)


def _cells(mesh):
    return [c for c in (mesh.triangles, mesh.quads) if len(c)]


def _check_interface(mesh):
    assert mesh.points.dtype == np.float64 and mesh.points.shape[1] == 2
    assert mesh.triangles.dtype == np.int64 and mesh.triangles.shape[1] == 3
    assert mesh.quads.dtype == np.int64 and mesh.quads.shape[1] == 4
    assert set(mesh.boundary_edges) == set(BOUNDARY_NAMES)
    assert all(e.dtype == np.int64 and e.shape[1] == 2 for e in mesh.boundary_edges.values())
    assert mesh.periodic_pairs.dtype == np.int64
    used = np.unique(np.concatenate([c.ravel() for c in _cells(mesh)]))
    assert np.array_equal(used, np.arange(len(mesh.points))), "unused or missing nodes"


def _check_periodic(mesh):
    lower, upper = mesh.periodic_pairs.T
    gap = mesh.points[upper] - mesh.points[lower] - [0.0, mesh.pitch]
    assert np.max(np.abs(gap)) <= 1e-12
    assert np.array_equal(np.unique(lower), np.unique(mesh.boundary_edges["periodic_lower"]))
    assert np.array_equal(np.unique(upper), np.unique(mesh.boundary_edges["periodic_upper"]))
    assert len(np.unique(lower)) == len(lower) and len(np.unique(upper)) == len(upper)


def _check_loops_and_area(mesh, blade_area=None, surfaces=None):
    """One outer CCW loop of inlet/lower/outlet/upper, one inner CW blade loop; areas agree."""
    b = mesh.boundary_edges
    outer = chain_loop(np.concatenate([b["inlet"], b["periodic_lower"], b["outlet"], b["periodic_upper"]]))
    inner = chain_loop(b["blade"])
    outer_area = signed_area(mesh.points[outer])
    inner_area = signed_area(mesh.points[inner])
    assert outer_area > 0.0 and inner_area < 0.0
    cell_area = sum(signed_areas(mesh.points, c).sum() for c in _cells(mesh))
    assert cell_area == pytest.approx(outer_area + inner_area, rel=1e-9)
    if blade_area is not None:
        bound = sum(polygon_error_bound(s) for s in surfaces)
        assert abs(-inner_area - blade_area) <= bound


def test_interface(meshes, quad_mesh):
    for mesh in (*meshes.values(), quad_mesh):
        _check_interface(mesh)
    assert len(quad_mesh.quads) > 10 * len(quad_mesh.triangles)


def test_periodic_pairs(meshes, quad_mesh):
    for mesh in (*meshes.values(), quad_mesh):
        _check_periodic(mesh)


def test_boundary_loops_and_area(meshes, quad_mesh):
    for level, mesh in meshes.items():
        suction, pressure, exact = a1_like_blade(LEVEL_POINTS[level])
        _check_loops_and_area(mesh, exact, (suction, pressure))
    _check_loops_and_area(quad_mesh)


def test_blade_is_the_given_polygon(meshes):
    """Every blade point is a mesh node and the blade has one edge per pair of neighbours."""
    mesh = meshes["coarse"]
    suction, pressure, _ = a1_like_blade(100)
    blade_nodes = mesh.points[chain_loop(mesh.boundary_edges["blade"])]
    given = np.concatenate([suction, pressure[1:-1]])
    assert len(blade_nodes) == len(given)
    dist = np.min(np.linalg.norm(blade_nodes[:, None] - given[None], axis=2), axis=1)
    assert dist.max() == 0.0


def test_quality_floors(meshes, quad_mesh):
    for mesh in (*meshes.values(), quad_mesh):
        for cells in _cells(mesh):
            assert signed_areas(mesh.points, cells).min() > 0.0
    for mesh in meshes.values():
        q = mesh_quality(mesh)
        assert q.min_angle_deg >= 20.0
        assert q.max_angle_deg < 140.0  # triangle angles sum to 180: min >= 20 caps max at 140
        assert q.n_periodic_pairs == len(mesh.periodic_pairs)


def test_quality_of_one_equilateral_triangle():
    """mesh_quality on a hand-made mesh: exact angles, aspect ratio and area."""
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0]])
    mesh = PassageMesh(points=pts, triangles=np.array([[0, 1, 2]]), quads=np.zeros((0, 4), np.int64),
                       boundary_edges={}, periodic_pairs=np.zeros((0, 2), np.int64), pitch=1.0)
    q = mesh_quality(mesh, time_s=0.5)
    assert q.min_angle_deg == pytest.approx(60.0, abs=1e-12)
    assert q.max_angle_deg == pytest.approx(60.0, abs=1e-12)
    assert q.max_aspect_ratio == pytest.approx(1.0, abs=1e-15)
    assert q.min_cell_area == pytest.approx(np.sqrt(3.0) / 4.0, rel=1e-15)
    assert q.time_s == 0.5


def test_size_ratio_of_two_triangles():
    """Triangles of areas 1/2 and 1 sharing the edge (1,0)-(0,1): size ratio exactly 2."""
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 2.0]])
    mesh = PassageMesh(points=pts, triangles=np.array([[0, 1, 2], [1, 3, 2]]), quads=np.zeros((0, 4), np.int64),
                       boundary_edges={}, periodic_pairs=np.zeros((0, 2), np.int64), pitch=1.0)
    assert mesh_quality(mesh).max_size_ratio == 2.0


def test_levels_roughly_double(meshes):
    counts = [len(meshes[level].triangles) for level in ("coarse", "medium", "fine")]
    ratios = np.divide(counts[1:], counts[:-1])
    assert np.all((ratios > 1.5) & (ratios < 3.0)), counts


def test_deterministic(meshes):
    again = build_passage_mesh(a1_like_spec(100), "coarse")
    first = meshes["coarse"]
    for field in ("points", "triangles", "quads", "periodic_pairs"):
        assert np.array_equal(getattr(first, field), getattr(again, field))
    for name in BOUNDARY_NAMES:
        assert np.array_equal(first.boundary_edges[name], again.boundary_edges[name])


def test_paper_blade_a2():
    """The paper's blade A2 through the pipeline's points: a sound mesh whose blade nodes are
    exactly the given surface points (surface_nodes), in order."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec, surface_points
    from bladegen.area import blade_area

    case = load_case(REPO / "cases" / "A2")
    section = case_section(case)
    points = surface_points(case, section, "coarse")
    spec = passage_spec(case, section, points)
    mesh = build_passage_mesh(spec, "coarse")
    _check_interface(mesh)
    _check_periodic(mesh)
    _check_loops_and_area(mesh, blade_area(section.suction, section.pressure), (spec.suction, spec.pressure))
    assert mesh_quality(mesh).min_angle_deg >= 20.0
    assert mesh.pitch == pytest.approx(A1_PITCH, abs=1e-6)
    for name in ("suction", "pressure"):
        assert np.abs(mesh.points[mesh.surface_nodes[name]] - points[name].xy).max() < 1e-12  # a point TE: shared node
