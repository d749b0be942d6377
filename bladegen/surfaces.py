"""Blade surfaces as point arrays: what the mesher and the solvers take from bladegen."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .area import blade_area
from .blade import Blade, build_blade
from .case import load_case
from .points import cluster


@dataclass(frozen=True)
class BladeSurfaces:
    """Curvature-clustered surface points, each surface from the leading edge to the trailing edge."""

    suction: np.ndarray  # (N, 2) [b]
    pressure: np.ndarray  # (N, 2) [b]
    pitch: float  # S/b [-]
    inlet_angle: float  # alpha1 [deg]
    exit_angle: float  # alpha2 [deg]
    blade_area: float  # exact enclosed area of the blade [b^2]


def blade_surfaces(blade: Blade, points_per_surface: int) -> BladeSurfaces:
    suction = cluster(blade.suction, points_per_surface).xy
    pressure = cluster(blade.pressure, points_per_surface).xy
    area = blade_area(blade.suction, blade.pressure)
    return BladeSurfaces(suction, pressure, blade.pitch, blade.inlet_angle, blade.exit_angle, area)


def load_surfaces(case_dir: str | Path, points_per_surface: int = 200) -> BladeSurfaces:
    """Build the case's blade and return its clustered surfaces."""
    return blade_surfaces(build_blade(load_case(case_dir)), points_per_surface)
