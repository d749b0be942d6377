"""Reading and validating blade coordinate files in Selig order.

File format (text): an optional first line holding a name (its first word is not a number),
then one point ``x y`` per line, in axial chords b, in the cascade frame (x axial, y
tangential). Blank lines are skipped and ``#`` starts a comment running to the end of the line.

Selig order runs trailing edge -> upper surface -> leading edge -> lower surface -> trailing
edge, i.e. counter-clockwise: the signed polygon area
    A = 1/2 sum_i (x_i y_{i+1} - x_{i+1} y_i)        [b^2]  (closed over the last -> first side)
is positive. A finite trailing edge leaves a small gap between the first and the last point.

Checks, each raising one :class:`CaseError` naming the file, the line and the value:
the file is readable text; every data line holds two finite numbers; at least MIN_POINTS points;
no two consecutive points closer than REPEAT_TOLERANCE chords; the loop is closed (first-to-last
gap at most CLOSURE_TOLERANCE chords, the chord c being the largest distance of a point from the
trailing-edge midpoint, i.e. from the trailing edge to the leading edge); counter-clockwise;
not self-intersecting (no two sides of the closed polygon properly cross).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .checks import polylines_cross
from .errors import CaseError

MIN_POINTS = 20
CLOSURE_TOLERANCE = 0.01  # largest first-to-last gap / chord [-]
REPEAT_TOLERANCE = 1e-9  # smallest distance / chord between consecutive points [-] (files print ~1e-10)
SELIG_ORDER = "Selig order runs trailing edge -> upper surface -> leading edge -> lower surface -> trailing edge"


@dataclass(frozen=True)
class SeligFile:
    """Points of a coordinate file with the line number of each point (1-based)."""

    path: Path
    name: str | None  # the name line, if any
    points: np.ndarray  # (N, 2) [b]
    lines: np.ndarray  # (N,) line number of each point

    def where(self, index: int) -> str:
        """'line L (x, y)' for point `index`, for messages."""
        x, y = self.points[index]
        return f"line {self.lines[index]} ({x:.10g}, {y:.10g})"


def _number(path: Path, number: int, axis: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CaseError(f"{path}: line {number}: {axis} = {text!r} is not a number; "
                        f"expected two numbers 'x y' per line") from None
    if not math.isfinite(value):
        raise CaseError(f"{path}: line {number}: {axis} = {text!r} is not finite; "
                        f"coordinates must be finite numbers")
    return value


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def parse_selig(path: str | Path) -> SeligFile:
    """Parse the file into points and line numbers (format errors only, no geometric checks)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CaseError(f"{path}: cannot read the coordinate file ({exc.strerror or exc})") from None
    except UnicodeDecodeError as exc:
        raise CaseError(f"{path}: not UTF-8 text ({exc}); expected a Selig coordinate file") from None
    name, points, lines = None, [], []
    for number, raw in enumerate(text.splitlines(), start=1):
        content = raw.split("#", 1)[0].strip()
        if not content:
            continue
        words = content.split()
        if not points and name is None and not _is_number(words[0]):
            name = content
            continue
        if len(words) != 2:
            raise CaseError(f"{path}: line {number}: {raw.strip()!r} has {len(words)} values; expected two "
                            f"numbers 'x y' per line (only the first line may be a name)")
        points.append((_number(path, number, "x", words[0]), _number(path, number, "y", words[1])))
        lines.append(number)
    return SeligFile(path, name, np.array(points, dtype=float).reshape(-1, 2), np.array(lines, dtype=int))


def signed_area(points: np.ndarray) -> float:
    """Shoelace area of the polygon closed from the last to the first point [b^2], + counter-clockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def chord(points: np.ndarray) -> float:
    """Largest distance of a point from the trailing-edge midpoint (first + last) / 2 [b]."""
    middle = 0.5 * (points[0] + points[-1])
    return float(np.max(np.linalg.norm(points - middle, axis=1)))


def _check_crossing(selig: SeligFile) -> None:
    loop = selig.points
    closed = np.vstack([loop, loop[:1]]) if np.any(loop[0] != loop[-1]) else loop
    crossing = polylines_cross(closed, closed)
    if crossing.shape[0] == 0:
        return
    midpoints = 0.5 * (closed[1:] + closed[:-1])
    i = int(np.nonzero(np.all(midpoints == crossing[0], axis=1))[0][0])
    other = polylines_cross(closed, closed[i:i + 2])
    j = int(np.nonzero(np.all(midpoints == other[0], axis=1))[0][0])
    side = lambda k: f"{selig.where(k % len(loop))} - {selig.where((k + 1) % len(loop))}"
    raise CaseError(f"{selig.path}: self-intersecting loop: the side {side(i)} crosses the side {side(j)}; "
                    f"the points must trace a simple closed outline ({SELIG_ORDER})")


def validate(selig: SeligFile) -> None:
    """Geometric checks of a parsed file (see the module docstring); raises CaseError."""
    path, p = selig.path, selig.points
    if p.shape[0] < MIN_POINTS:
        raise CaseError(f"{path}: {p.shape[0]} points; at least {MIN_POINTS} are needed ('x y' per line)")
    c = chord(p)
    step = np.linalg.norm(np.diff(p, axis=0), axis=1)
    repeated = np.nonzero(step <= REPEAT_TOLERANCE * c)[0]
    if repeated.size:
        i = int(repeated[0])
        raise CaseError(f"{path}: repeated point: {selig.where(i)} and {selig.where(i + 1)} are "
                        f"{step[i]:.3g} apart; consecutive points must be more than "
                        f"{REPEAT_TOLERANCE:g} chords ({REPEAT_TOLERANCE * c:.3g}) apart")
    gap = float(np.linalg.norm(p[-1] - p[0]))
    if gap > CLOSURE_TOLERANCE * c:
        raise CaseError(f"{path}: loop not closed: the first point {selig.where(0)} and the last point "
                        f"{selig.where(-1)} are {gap:.6g} apart, {100 * gap / c:.3g}% of the chord "
                        f"{c:.6g}; at most {100 * CLOSURE_TOLERANCE:g}% is allowed ({SELIG_ORDER})")
    area = signed_area(p)
    if area <= 0.0:
        raise CaseError(f"{path}: the points run clockwise (signed area {area:.6g} b^2); {SELIG_ORDER}, "
                        f"counter-clockwise: reverse the order of the points")
    _check_crossing(selig)


def read_selig(path: str | Path) -> np.ndarray:
    """The validated (N, 2) points of a Selig coordinate file [b]; raises CaseError."""
    return load_selig(path).points


def load_selig(path: str | Path) -> SeligFile:
    """Parse and validate a Selig coordinate file, keeping its name line and line numbers."""
    selig = parse_selig(path)
    validate(selig)
    return selig
