"""SU2 native mesh (.su2), written directly so the marker names survive.

meshio's SU2 writer only writes integer marker tags; here each boundary of the PassageMesh is
a `MARKER_TAG= <name>` block of line elements (VTK type 3). Cells are VTK types 5 (triangle)
and 9 (quad); indices are 0-based, each element and point line ends with its index.
"""

import numpy as np

from meshing.errors import MeshingError
from meshing.writers.registry import register_writer

_VTK_TYPES = {3: 5, 4: 9}  # corners -> VTK cell type
_LINE = 3


def _element_lines(vtk_type, cells, first_index):
    index = np.arange(first_index, first_index + len(cells))[:, None]
    rows = np.hstack([np.full((len(cells), 1), vtk_type), cells, index])
    return "".join(" ".join(map(str, row)) + "\n" for row in rows.tolist())


def write(mesh, path):
    blocks = [(_VTK_TYPES[c.shape[1]], c) for c in (mesh.triangles, mesh.quads) if len(c)]
    parts = ["NDIME= 2\n", f"NELEM= {len(mesh.triangles) + len(mesh.quads)}\n"]
    start = 0
    for vtk_type, cells in blocks:
        parts.append(_element_lines(vtk_type, cells, start))
        start += len(cells)
    parts.append(f"NPOIN= {len(mesh.points)}\n")
    parts.extend(f"{x!r} {y!r} {i}\n" for i, (x, y) in enumerate(mesh.points.tolist()))
    parts.append(f"NMARK= {len(mesh.boundary_edges)}\n")
    for name, edges in mesh.boundary_edges.items():
        parts.append(f"MARKER_TAG= {name}\nMARKER_ELEMS= {len(edges)}\n")
        parts.extend(f"{_LINE} {a} {b}\n" for a, b in edges.tolist())
    with open(path, "w", encoding="ascii") as handle:
        handle.write("".join(parts))


def read_markers(path):
    """{marker name: (E, 2) int64 node pairs} of an SU2 file (2D, line markers only)."""
    with open(path, encoding="ascii") as handle:
        lines = iter(handle.read().splitlines())
    markers, name = {}, None
    for line in lines:
        key, _, value = line.partition("=")
        if key.strip() == "MARKER_TAG":
            name = value.strip()
        elif key.strip() == "MARKER_ELEMS":
            rows = [next(lines).split() for _ in range(int(value))]
            if any(row[0] != str(_LINE) for row in rows):
                raise MeshingError(f"{path}: marker {name!r} holds non-line elements")
            markers[name] = np.array([row[1:3] for row in rows], dtype=np.int64).reshape(-1, 2)
    return markers


register_writer([".su2"], write)
