"""Mesh files (.msh, .vtu, .su2) read back by meshio (and gmsh), and the mesh picture."""

import warnings

import matplotlib.image
import meshio
import numpy as np
import pytest
from helpers.synthetic_blade import a1_like_spec

from meshing.errors import MeshingError
from meshing.gmsh_model import BOUNDARY_NAMES
from meshing.passage_mesh import build_passage_mesh
from meshing.mesh_picture import plot_mesh
from meshing.session import gmsh_session
from meshing.writers import extensions, write_mesh
from meshing.writers.su2 import read_markers


@pytest.fixture(scope="module", params=[False, True], ids=["tri", "quad"])
def mesh(request):
    return build_passage_mesh(a1_like_spec(60), "coarse", quads=request.param)


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # meshio warns that SU2 marker names are not integers
        return meshio.read(path)


def _blocks(read_back, kind):
    return [c.data for c in read_back.cells if c.type == kind]


def _same_cells(read_back, mesh):
    for kind, cells in (("triangle", mesh.triangles), ("quad", mesh.quads)):
        got = _blocks(read_back, kind)
        assert np.array_equal(np.concatenate(got) if got else np.zeros((0, cells.shape[1])), cells)


def test_registry():
    assert extensions() == [".msh", ".su2", ".vtu"]


def test_unknown_extension(mesh, tmp_path):
    with pytest.raises(MeshingError, match=r"unknown mesh format '\.stl'; use one of \.msh, \.su2, \.vtu"):
        write_mesh(mesh, tmp_path / "passage.stl")


def test_msh_round_trip(mesh, tmp_path):
    path = write_mesh(mesh, tmp_path / "passage.msh")
    back = _read(path)
    assert np.array_equal(back.points[:, :2], mesh.points)
    _same_cells(back, mesh)
    names = {tag: name for name, (tag, dim) in back.field_data.items()}
    lines = [(names[tags[0]], block.data) for block, tags in zip(back.cells, back.cell_data["gmsh:physical"])
             if block.type == "line"]
    assert {name: edges.tolist() for name, edges in lines} == {
        name: mesh.boundary_edges[name].tolist() for name in BOUNDARY_NAMES}
    (dim, (slave, master), affine, pairs), = back.gmsh_periodic
    assert (dim, names[slave], names[master]) == (1, "periodic_upper", "periodic_lower")
    assert affine[7] == mesh.pitch
    assert np.array_equal(np.asarray(pairs)[:, ::-1], mesh.periodic_pairs)


def test_msh_opens_in_gmsh_with_periodic_map(mesh, tmp_path):
    path = write_mesh(mesh, tmp_path / "passage.msh")
    with gmsh_session() as gmsh:
        gmsh.open(str(path))
        groups = {gmsh.model.getPhysicalName(d, t) for d, t in gmsh.model.getPhysicalGroups()}
        master, upper, lower, _ = gmsh.model.mesh.getPeriodicNodes(1, 4)
    assert groups == set(BOUNDARY_NAMES) | {"fluid"}
    assert master == 3
    pairs = np.stack([lower, upper], axis=1).astype(np.int64) - 1
    assert np.array_equal(np.unique(pairs, axis=0), np.unique(mesh.periodic_pairs, axis=0))


def test_vtu_round_trip(mesh, tmp_path):
    back = _read(write_mesh(mesh, tmp_path / "passage.vtu"))
    assert np.array_equal(back.points[:, :2], mesh.points)
    assert np.all(back.points[:, 2] == 0.0)
    _same_cells(back, mesh)
    tagged = list(zip(back.cells, back.cell_data["boundary"]))
    assert all(np.all(tags == 0) for block, tags in tagged if block.type != "line")
    # VTK stores one flat cell list: meshio reads the edges back as one block of lines
    edges = np.concatenate([block.data for block, _ in tagged if block.type == "line"])
    tags = np.concatenate([t for block, t in tagged if block.type == "line"])
    for tag, name in enumerate(BOUNDARY_NAMES, start=1):
        assert np.array_equal(edges[tags == tag], mesh.boundary_edges[name])
    assert np.all((tags >= 1) & (tags <= len(BOUNDARY_NAMES)))


def test_su2_round_trip_keeps_marker_names(mesh, tmp_path):
    path = write_mesh(mesh, tmp_path / "passage.su2")
    back = _read(path)
    assert np.array_equal(back.points, mesh.points)
    _same_cells(back, mesh)
    lines = np.concatenate(_blocks(back, "line"))
    assert np.array_equal(lines, np.concatenate([mesh.boundary_edges[n] for n in mesh.boundary_edges]))
    markers = read_markers(path)
    assert list(markers) == list(mesh.boundary_edges)
    for name in BOUNDARY_NAMES:
        assert np.array_equal(markers[name], mesh.boundary_edges[name])


def test_plot_writes_png(mesh, tmp_path):
    path = plot_mesh(mesh, tmp_path / "passage.png")
    image = matplotlib.image.imread(path)
    assert image.shape[0] > 500 and image.shape[1] > 500
    assert image[..., :3].std() > 0.05  # not a blank canvas


def test_sessions_do_not_nest():
    with gmsh_session():
        with pytest.raises(MeshingError, match="already open"):
            with gmsh_session():
                pass
