"""Writers of the tables: blade.csv, blade.dat (Selig order), surface.csv and JSON reports."""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from bladegen.geometry_report import plain
from bladegen.points import SurfacePoints, cluster
from bladegen.section import BladeSection
from solver.interface import SurfaceFlow

CSV_POINTS_PER_SURFACE = 400


def export_points(blade: BladeSection, points_per_surface: int = CSV_POINTS_PER_SURFACE) -> dict[str, SurfacePoints]:
    """The curvature-clustered points of both surfaces that blade.csv and blade.dat list."""
    return {surface.name: cluster(surface, points_per_surface) for surface in blade.surfaces()}


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence]) -> None:
    """A CSV table by the csv module (a field with a comma, a quote or a line break is quoted),
    one header line, "\\n" line ends."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)


def write_blade_csv(points: Mapping[str, SurfacePoints], path: Path) -> None:
    """surface,s,x,y,curvature,dcurvature_ds; each surface LE -> TE."""
    write_csv(path, ("surface", "s", "x", "y", "curvature", "dcurvature_ds"),
              ([name] + [f"{v:.12g}" for v in row] for name, p in points.items()
               for row in zip(p.s, p.xy[:, 0], p.xy[:, 1], p.curvature, p.dcurvature_ds)))


def selig_points(blade: BladeSection, points: Mapping[str, SurfacePoints]) -> np.ndarray:
    """Selig order: trailing edge along the upper surface to the LE, then the lower surface back
    to the trailing edge (counter-clockwise); the shared leading-edge point appears once."""
    upper, lower = (points[s.name].xy for s in blade.upper_and_lower())
    return np.vstack([upper[::-1], lower[1:]])


def write_selig(blade: BladeSection, points: Mapping[str, SurfacePoints], path: Path) -> None:
    body = "\n".join(f"{x:.10f} {y:.10f}" for x, y in selig_points(blade, points))
    path.write_text(f"{blade.name}\n{body}\n")


def write_surface_csv(surfaces: Mapping[str, SurfaceFlow], path: Path) -> None:
    """surface,x,y,s,p_over_p01,mach_is (and the solver's extra columns); each surface LE -> TE."""
    columns = list(next(iter(surfaces.values())).columns())
    data = {name: flow.columns() for name, flow in surfaces.items()}
    write_csv(path, ["surface"] + columns,
              ([name] + [f"{data[name][c][i]:.10g}" for c in columns]
               for name, flow in surfaces.items() for i in range(flow.x.size)))


def write_json(data, path: Path) -> None:
    """``data`` (a dict or a typed result with to_json) as indented JSON."""
    path.write_text(json.dumps(plain(data), indent=2) + "\n")
