"""Writers of the geometry outputs: blade.csv, blade.dat (Selig order) and JSON reports."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .blade import Blade
from .points import cluster

CSV_POINTS_PER_SURFACE = 400


def write_blade_csv(blade: Blade, path: Path, points_per_surface: int = CSV_POINTS_PER_SURFACE) -> None:
    """surface,s,x,y,curvature,dcurvature_ds; each surface LE -> TE, curvature-clustered points."""
    lines = ["surface,s,x,y,curvature,dcurvature_ds"]
    for surface in blade.surfaces():
        p = cluster(surface, points_per_surface)
        for row in zip(p.s, p.xy[:, 0], p.xy[:, 1], p.curvature, p.dcurvature_ds):
            lines.append(surface.name + "," + ",".join(f"{v:.12g}" for v in row))
    path.write_text("\n".join(lines) + "\n")


def selig_points(blade: Blade, points_per_surface: int = CSV_POINTS_PER_SURFACE) -> np.ndarray:
    """Selig order: trailing edge along the suction (upper) surface to the LE, then the pressure
    surface back to the trailing edge; the shared leading-edge point appears once."""
    suction = cluster(blade.suction, points_per_surface).xy
    pressure = cluster(blade.pressure, points_per_surface).xy
    return np.vstack([suction[::-1], pressure[1:]])


def write_selig(blade: Blade, path: Path, points_per_surface: int = CSV_POINTS_PER_SURFACE) -> None:
    body = "\n".join(f"{x:.10f} {y:.10f}" for x, y in selig_points(blade, points_per_surface))
    path.write_text(f"{blade.name}\n{body}\n")


def _plain(value):
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def write_json(data: dict, path: Path) -> None:
    path.write_text(json.dumps(_plain(data), indent=2) + "\n")
