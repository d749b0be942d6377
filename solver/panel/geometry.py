"""Input checking and the closed panel contour of one blade.

The two surfaces (each ordered LE -> TE, sharing the LE point) are joined into one list of panel
corners ("nodes") traversed clockwise, so that the flow region lies on the right of the
direction of travel:

    [closure ->] pressure TE -> ... -> LE -> ... -> suction TE [-> closure].

For a point TE the first and last nodes are the TE point. A finite TE (last points differ, gap
h) is closed by a short wedge standing in for the dead-air base region: two straight sides from
the TE corners to a closure point h * CLOSURE_LENGTH downstream of the gap midpoint, along the
bisector of the two last surface panels (the gap's outward normal if those nearly oppose each
other), each side split into panels no longer than the adjacent surface panel. The Kutta
condition then acts at the closure point: the flow passes both corners and leaves at the
closure point, and no fluid passes through the gap. Speeds on the closure are not reported.
Lengths are in units of the axial chord b (any consistent unit works).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NoReturn

import numpy as np

from bladegen.angles import AXIAL_LIMIT
from solver.gas import GAMMA_MAX, GAMMA_MIN, SUBSONIC_EXIT_MACH_MAX


class PanelInputError(ValueError):
    """Bad input to the panel solver; the message names the field, its value and what is allowed."""


def _fail(field: str, value, allowed: str) -> NoReturn:
    raise PanelInputError(f"{field}={value!r}: {allowed}")


CLOSURE_LENGTH = 1.0


@dataclass(frozen=True)
class Contour:
    """Closed clockwise panel contour of one blade.

    nodes: complex (n+1,), panel corners x + i y, nodes[0] == nodes[-1]; panel j runs from
    nodes[j] to nodes[j+1]. suction, pressure: node indices of the input points, LE -> TE.
    """

    nodes: np.ndarray
    suction: np.ndarray
    pressure: np.ndarray


def _closure_side(corner: complex, tip: complex, max_length: float) -> np.ndarray:
    """Points strictly between corner and tip, equally spaced, steps <= max_length."""
    count = int(np.ceil(abs(tip - corner) / max_length))
    return corner + (tip - corner) * np.arange(1, count) / count


def check_surface(name: str, points) -> np.ndarray:
    """Return `points` as a float (N, 2) array, N >= 3, finite, without repeated neighbours."""
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2:
        _fail(f"{name}.shape", np.shape(points), "expected an (N, 2) array of (x, y) points")
    if arr.shape[0] < 3:
        _fail(f"{name} point count", arr.shape[0], "need at least 3 points (2 panels) per surface")
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        _fail(f"{name}[{i}]", arr[i].tolist(), "all coordinates must be finite (no NaN/inf)")
    seg = np.hypot(*np.diff(arr, axis=0).T)
    scale = np.ptp(arr, axis=0).max()
    short = seg <= 1e-12 * scale
    if short.any():
        i = int(np.flatnonzero(short)[0])
        _fail(f"{name}[{i}:{i + 2}]", arr[i : i + 2].tolist(), "consecutive points must differ")
    return arr


def build_contour(suction, pressure) -> Contour:
    """Check both surfaces (LE -> TE each) and join them into the clockwise contour.

    Raises PanelInputError for malformed surfaces, LE points that differ, or a contour that is not
    clockwise (suction and pressure swapped: the suction surface must be the upper one).
    """
    suc = check_surface("suction", suction)
    pre = check_surface("pressure", pressure)
    scale = max(np.ptp(suc, axis=0).max(), np.ptp(pre, axis=0).max())
    if np.hypot(*(suc[0] - pre[0])) > 1e-9 * scale:
        _fail("suction[0] vs pressure[0]", (suc[0].tolist(), pre[0].tolist()),
              "both surfaces must start at the same leading-edge point")
    te_gap = np.hypot(*(suc[-1] - pre[-1]))
    z_suc = suc[:, 0] + 1j * suc[:, 1]
    z_pre = pre[:, 0] + 1j * pre[:, 1]
    if te_gap <= 1e-9 * scale:
        z_suc[-1] = z_pre[-1]
        head, tail = np.empty(0, complex), np.empty(0, complex)
    else:
        direction = (z_suc[-1] - z_suc[-2]) / abs(z_suc[-1] - z_suc[-2]) \
            + (z_pre[-1] - z_pre[-2]) / abs(z_pre[-1] - z_pre[-2])
        if abs(direction) < 0.5:   # last panels nearly opposed: use the gap's outward normal
            direction = -1j * (z_pre[-1] - z_suc[-1])
        tip = 0.5 * (z_suc[-1] + z_pre[-1]) + CLOSURE_LENGTH * te_gap * direction / abs(direction)
        tail = np.append(_closure_side(z_suc[-1], tip, abs(z_suc[-1] - z_suc[-2])), tip)
        head = np.insert(_closure_side(z_pre[-1], tip, abs(z_pre[-1] - z_pre[-2]))[::-1], 0, tip)
    nodes = np.concatenate([head, z_pre[::-1], z_suc[1:], tail])
    # Signed area (shoelace) of the closed polygon: negative for clockwise travel.
    area = 0.5 * np.imag(np.sum(np.conj(nodes[:-1]) * nodes[1:]))
    if area >= 0.0:
        _fail("suction/pressure", f"enclosed signed area {area:.3g}",
              "the suction surface must lie above the pressure surface (clockwise contour "
              "pressure TE -> LE -> suction TE); are the surfaces swapped?")
    le = head.size + pre.shape[0] - 1
    return Contour(nodes=nodes, suction=np.arange(le, le + suc.shape[0]),
                   pressure=np.arange(le, head.size - 1, -1))


NO_SONIC_ANSWER = (f"the panel method has no answer at a sonic or supersonic exit (its Karman-Tsien "
                   f"compressibility correction needs exit_mach < {SUBSONIC_EXIT_MACH_MAX:g}); solve transonic "
                   "exits with the Euler solver (--solver euler)")


def check_flow(inlet_angle, pitch, exit_mach, gamma) -> None:
    """Validate the scalar flow inputs (angles in degrees, pitch in chord units)."""
    if not (np.isfinite(inlet_angle) and abs(inlet_angle) < AXIAL_LIMIT):
        _fail("inlet_angle", inlet_angle, f"must be finite with |inlet_angle| < {AXIAL_LIMIT:g} deg")
    if pitch is not None and not (np.isfinite(pitch) and pitch > 0.0):
        _fail("pitch", pitch, "must be a finite number > 0, or None for an isolated airfoil")
    if exit_mach is not None and np.isfinite(exit_mach) and exit_mach >= SUBSONIC_EXIT_MACH_MAX:
        _fail("exit_mach", exit_mach, NO_SONIC_ANSWER)
    if exit_mach is not None and not (np.isfinite(exit_mach) and exit_mach > 0.0):
        _fail("exit_mach", exit_mach, f"must be in (0, {SUBSONIC_EXIT_MACH_MAX:g}) (subsonic), or None")
    if not (np.isfinite(gamma) and GAMMA_MIN < gamma <= GAMMA_MAX):
        _fail("gamma", gamma, f"ratio of specific heats must be in ({GAMMA_MIN:g}, 5/3]")
