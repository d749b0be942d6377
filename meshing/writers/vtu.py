"""VTK unstructured grid (.vtu) through meshio: the fluid cells only, z = 0."""

import meshio
import numpy as np

from meshing.writers.registry import register_writer


def write(mesh, path):
    points = np.column_stack([mesh.points, np.zeros(len(mesh.points))])
    cells = [(kind, c) for kind, c in (("triangle", mesh.triangles), ("quad", mesh.quads)) if len(c)]
    meshio.write(str(path), meshio.Mesh(points, cells), file_format="vtu")


register_writer([".vtu"], write)
