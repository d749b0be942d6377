"""Blades for the fit tests: the paper's four exported by `bladegen design`, noisy copies, the
Kiock cascade in the bladegen frame, and the count of slope-of-curvature sign changes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from helpers import CASES, SHARED

from bladegen.app.cli import main
from bladegen.coordinates import read_coordinates
from bladegen.fit import BladePoints
from bladegen.fit.model import ThroatCircle
from bladegen.fit.start import start_parameters
from bladegen.fit.throat import measure_throat

KIOCK = SHARED / "validation" / "kiock"
KIOCK_STAGGER = 33.3  # [deg] chord frame -> cascade frame, clockwise (Kiock README)
KIOCK_PITCH = 0.71  # pitch / chord
KIOCK_INLET = 30.0  # [deg]
KIOCK_EXIT = -67.5  # [deg] the Euler exit angle of validation/kiock.py (the README gives none)


def split_selig(loop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(suction, pressure), both LE -> TE, from a Selig loop whose leading edge is the origin."""
    i = int(np.argmin(np.linalg.norm(loop, axis=1)))
    return loop[:i + 1][::-1].copy(), loop[i:].copy()


def exported(name: str, out: Path) -> tuple[np.ndarray, np.ndarray]:
    """The suction and pressure points of blade.dat written by `bladegen design cases/<name>`."""
    assert main(["--quiet", "design", str(CASES / name), "--out", str(out)]) == 0
    return split_selig(read_coordinates(out / name / "blade.dat"))


def exported_start(name: str, cascade, out: Path) -> tuple[dict, ThroatCircle, object]:
    """({"suction", "pressure": points}, throat circle, the fit's start with four nodes per surface) of the
    blade.dat `bladegen design cases/<name>` writes; `cascade` the case's (its pitch and inlet angle)."""
    suction, pressure = exported(name, out)
    centre = pressure[-1] + np.array([0.0, cascade.resolved_pitch])
    measured = measure_throat(suction, centre)
    start = start_parameters(suction, pressure, (4, 4), measured.index, cascade.inlet_angle)
    return {"suction": suction, "pressure": pressure}, ThroatCircle(centre, measured.radius), start


def with_noise(points: np.ndarray, sigma: float, seed: int) -> np.ndarray:
    """Gaussian noise of standard deviation sigma on x and y of every point but the two ends
    (the leading edge at the origin and the trailing edge define the frame)."""
    noisy = points.copy()
    noisy[1:-1] += sigma * np.random.default_rng(seed).standard_normal(noisy[1:-1].shape)
    return noisy


def slope_sign_changes(surface, per_part: int = 400) -> int:
    """Sign changes of dC/ds along a surface, the origin (a singular point) left out."""
    tau = surface.sample_parameters(per_part)[1:]
    slope = surface.geometry(tau)["dcurvature_ds"]
    signs = np.sign(slope[np.abs(slope) > 1e-9 * np.max(np.abs(slope))])
    return int(np.sum(signs[1:] != signs[:-1]))


def kiock_points() -> BladePoints:
    """The Kiock blade in the bladegen frame: the chord-frame points rotated clockwise by the
    stagger, the leading edge the point most upstream along the inlet flow (as
    bladegen.coordinate_blade chooses it), moved to the origin, lengths divided by the axial chord (from
    the leading edge to the file's trailing-edge point); the rounded trailing edge is cut where
    bladegen.fit.rounding_start finds it begins."""
    from bladegen.fit import rounding_start

    suction, pressure = (np.loadtxt(KIOCK / f"{side}_surface.dat") for side in ("suct", "press"))
    t = np.radians(KIOCK_STAGGER)
    rotation = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
    loop = (np.vstack([suction[::-1], pressure[1:]]) - suction[0]) @ rotation
    inlet = np.array([np.cos(np.radians(KIOCK_INLET)), np.sin(np.radians(KIOCK_INLET))])
    origin = loop[int(np.argmin(loop @ inlet))]
    axial = loop[0, 0] - origin[0]
    upper, lower = split_selig((loop - origin) / axial)
    return BladePoints(upper, lower, KIOCK_PITCH / axial, KIOCK_INLET, KIOCK_EXIT,
                       trailing_edge_start=rounding_start(upper, lower))
