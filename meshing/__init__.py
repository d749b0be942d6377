"""Periodic blade-passage meshes with gmsh: domain, session, sizing, quality, writers, plot.

    spec = PassageSpec(suction, pressure, pitch, inlet_angle, exit_angle)
    mesh = build_passage_mesh(spec, "medium")          # PassageMesh of numpy arrays
    write_mesh(mesh, "passage.su2"); plot_mesh(mesh, "passage.png"); mesh_quality(mesh)
"""

from meshing.errors import MeshingError
from meshing.passage import PassageSpec
from meshing.passage_mesh import PassageMesh, build_passage_mesh
from meshing.plot import plot_mesh
from meshing.quality import mesh_quality
from meshing.writers import write_mesh

__all__ = ["MeshingError", "PassageMesh", "PassageSpec", "build_passage_mesh", "mesh_quality",
           "plot_mesh", "write_mesh"]
