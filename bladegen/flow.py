"""Flow results as designers read them: surface distributions, the summary, the plots.

Surface distributions run along each surface from the leading edge to the trailing edge, with s
the arc length from the leading edge. For the Euler solver each blade wall face is assigned to
the suction or pressure surface through the clustered surface points that are the mesh's blade
nodes (exact, no geometric guess), and placed at the mean s of its two nodes.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from solver.gas import total_to_static_pressure_ratio

from .points import SurfacePoints

SURFACE_COLUMNS = ("surface", "x", "y", "s", "p_over_p01", "mach_is")
PANEL_COLUMNS = ("v_over_v1", "v_over_v2", "cp")


def euler_surfaces(mesh, result, points: dict[str, SurfacePoints]) -> dict[str, dict[str, np.ndarray]]:
    """Wall-face values of an Euler result split into the two surfaces, each sorted LE -> TE."""
    wall = result.wall
    face_xy = mesh.points[wall.nodes]  # (F, 2 nodes, 2)
    out = {}
    lookups = {name: (cKDTree(p.xy), p) for name, p in points.items()}
    for name, (tree, p) in lookups.items():
        distance, index = tree.query(face_xy.reshape(-1, 2))
        distance, index = distance.reshape(-1, 2), index.reshape(-1, 2)
        on_surface = np.all(distance < 1e-9, axis=1) & (np.abs(index[:, 0] - index[:, 1]) == 1)
        s = 0.5 * (p.s[index[on_surface, 0]] + p.s[index[on_surface, 1]])
        order = np.argsort(s)
        out[name] = {
            "x": wall.midpoints[on_surface, 0][order],
            "y": wall.midpoints[on_surface, 1][order],
            "s": s[order],
            "p_over_p01": wall.p_over_p01[on_surface][order],
            "mach_is": wall.mach_is[on_surface][order],
        }
    assigned = sum(v["s"].size for v in out.values())
    if assigned != wall.nodes.shape[0]:
        raise RuntimeError(f"{wall.nodes.shape[0] - assigned} blade wall faces match no surface point pair")
    return out


def panel_surfaces(result, gamma: float) -> dict[str, dict[str, np.ndarray]]:
    """Panel-method surface values; p/p01 from the Karman-Tsien isentropic Mach number."""
    out = {}
    for name in ("suction", "pressure"):
        s = getattr(result, name)
        mach = s.mach_is if s.mach_is is not None else np.full(s.x.shape, np.nan)
        out[name] = {
            "x": s.x, "y": s.y, "s": s.s,
            "p_over_p01": 1.0 / total_to_static_pressure_ratio(mach, gamma),
            "mach_is": mach,
            "v_over_v1": s.v_over_v1, "v_over_v2": s.v_over_v2, "cp": s.cp,
        }
    return out


def write_surface_csv(surfaces: dict[str, dict[str, np.ndarray]], path) -> None:
    first = next(iter(surfaces.values()))
    columns = list(SURFACE_COLUMNS) + [c for c in PANEL_COLUMNS if c in first]
    lines = [",".join(columns)]
    for name, data in surfaces.items():
        for i in range(data["x"].size):
            lines.append(name + "," + ",".join(f"{data[c][i]:.10g}" for c in columns[1:]))
    path.write_text("\n".join(lines) + "\n")
