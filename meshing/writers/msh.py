"""gmsh MSH 4.1 ASCII (.msh) with physical names and the periodic node map.

Entities: curves 1..5 are the boundaries in BOUNDARY_NAMES order (physical tags 1..5 with
those names), surface 1 is `fluid` (physical tag 6); every node is listed in the surface block.
$Periodic holds one link, curve periodic_upper -> periodic_lower, with the affine translation
(0, S, 0) and every (upper, lower) node pair. Tags are 1-based (node tag = index + 1).
"""

import numpy as np

from meshing.gmsh_model import BOUNDARY_NAMES, translation
from meshing.writers.registry import register_writer

_GMSH_TYPES = {2: 1, 3: 2, 4: 3}  # nodes per element -> gmsh element type
_FLUID = len(BOUNDARY_NAMES) + 1


def _rows(array):
    return "".join(" ".join(map(str, row)) + "\n" for row in array.tolist())


def _bbox(points):
    return " ".join(repr(float(v)) for v in (*points.min(axis=0), 0.0, *points.max(axis=0), 0.0))


def write(mesh, path):
    curves = [(tag, mesh.boundary_edges[name]) for tag, name in enumerate(BOUNDARY_NAMES, start=1)]
    cells = [c for c in (mesh.triangles, mesh.quads) if len(c)]
    out = ["$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", f"$PhysicalNames\n{_FLUID}\n"]
    out += [f'1 {tag} "{name}"\n' for tag, name in enumerate(BOUNDARY_NAMES, start=1)]
    out.append(f'2 {_FLUID} "fluid"\n$EndPhysicalNames\n')

    out.append(f"$Entities\n0 {len(curves)} 1 0\n")
    out += [f"{tag} {_bbox(mesh.points[np.unique(e)])} 1 {tag} 0\n" for tag, e in curves]
    bounding = " ".join(str(tag) for tag, _ in curves)
    out.append(f"1 {_bbox(mesh.points)} 1 {_FLUID} {len(curves)} {bounding}\n$EndEntities\n")

    n = len(mesh.points)
    out.append(f"$Nodes\n1 {n} 1 {n}\n2 1 0 {n}\n")
    out.append("".join(f"{i}\n" for i in range(1, n + 1)))
    out.append("".join(f"{x!r} {y!r} 0\n" for x, y in mesh.points.tolist()))
    out.append("$EndNodes\n")

    blocks = [(1, tag, e) for tag, e in curves] + [(2, 1, c) for c in cells]
    total = sum(len(b[2]) for b in blocks)
    out.append(f"$Elements\n{len(blocks)} {total} 1 {total}\n")
    first = 1
    for dim, tag, elements in blocks:
        out.append(f"{dim} {tag} {_GMSH_TYPES[elements.shape[1]]} {len(elements)}\n")
        numbers = np.arange(first, first + len(elements))[:, None]
        out.append(_rows(np.hstack([numbers, elements + 1])))
        first += len(elements)
    out.append("$EndElements\n")

    upper = BOUNDARY_NAMES.index("periodic_upper") + 1
    lower = BOUNDARY_NAMES.index("periodic_lower") + 1
    affine = " ".join(repr(float(v)) for v in translation(mesh.pitch))
    out.append(f"$Periodic\n1\n1 {upper} {lower}\n16 {affine}\n{len(mesh.periodic_pairs)}\n")
    out.append(_rows(mesh.periodic_pairs[:, ::-1] + 1))
    out.append("$EndPeriodic\n")
    with open(path, "w", encoding="ascii") as handle:
        handle.write("".join(out))


register_writer([".msh"], write)
