"""Flow field output: ``write_flow_vtu(mesh, result, path)`` (VTK unstructured grid via meshio)."""

from __future__ import annotations

import meshio
import numpy as np


def cell_mach(result) -> np.ndarray:
    """Mach number per cell |V| / sqrt(gamma p / rho) [-]."""
    return np.hypot(result.u, result.v) / np.sqrt(result.conditions.gamma * result.p / result.rho)


def write_flow_vtu(mesh, result, path) -> None:
    """Cell data: density [kg/m^3], velocity (u, v, 0) [m/s], pressure [Pa], Mach [-] and entropy
    s - s_inlet [J/(kg K)]. Cells are written as the solver numbers them: triangles, then quads."""
    tri = np.asarray(mesh.triangles).reshape(-1, 3)
    quad = np.asarray(mesh.quads).reshape(-1, 4)
    fields = {
        "density": result.rho,
        "velocity": np.stack([result.u, result.v, np.zeros_like(result.u)], axis=1),
        "pressure": result.p,
        "mach": cell_mach(result),
        "entropy": result.entropy,
    }
    blocks = [(kind, cells, sl) for kind, cells, sl in
              (("triangle", tri, slice(0, len(tri))), ("quad", quad, slice(len(tri), len(tri) + len(quad))))
              if len(cells)]
    points = np.column_stack([mesh.points, np.zeros(len(mesh.points))])
    meshio.Mesh(
        points, [(kind, cells) for kind, cells, _ in blocks],
        cell_data={name: [value[sl] for _, _, sl in blocks] for name, value in fields.items()},
    ).write(str(path))
