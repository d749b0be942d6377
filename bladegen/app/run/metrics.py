"""Figures of merit of a surface Mach distribution used to judge a design iteration.

suction_bump: the paper's A1 defect, a rise and fall of the suction-surface Mach number near the
leading edge. Over a window lo < x < hi, for every local maximum M_i (of the distribution
sorted by x) the drop to the lowest value that follows it inside the window,
    bump = max_i ( M_i - min_{j > i, x_j < hi} M_j ),
so a monotonically accelerating surface scores 0 and a bump scores its depth. The window
0.02 < x < 0.30 leaves out the stagnation region and ends before the throat region.
"""

from __future__ import annotations

import numpy as np

BUMP_WINDOW = (0.02, 0.30)


def suction_bump(x: np.ndarray, mach: np.ndarray, window: tuple[float, float] = BUMP_WINDOW) -> dict:
    """Depth [-] and location of the largest rise-and-fall of `mach` inside the x window."""
    order = np.argsort(x)
    x, mach = np.asarray(x)[order], np.asarray(mach)[order]
    inside = (x > window[0]) & (x < window[1]) & np.isfinite(mach)
    x, m = x[inside], mach[inside]
    if m.size < 3:
        raise ValueError(f"fewer than 3 surface points in {window[0]} < x < {window[1]}")
    following_min = np.minimum.accumulate(m[::-1])[::-1]  # min over j >= i
    is_max = np.zeros(m.size, dtype=bool)
    is_max[1:-1] = (m[1:-1] >= m[:-2]) & (m[1:-1] > m[2:])
    if not np.any(is_max):
        return {"depth": 0.0, "x_max": None, "mach_max": None, "x_min": None}
    drops = np.where(is_max, m - following_min, -np.inf)
    i = int(np.argmax(drops))
    j = i + int(np.argmin(m[i:]))
    return {"depth": float(drops[i]), "x_max": float(x[i]), "mach_max": float(m[i]), "x_min": float(x[j])}


def peak(x: np.ndarray, mach: np.ndarray) -> dict:
    """The largest finite value of `mach` and its x."""
    finite = np.isfinite(mach)
    i = int(np.argmax(np.where(finite, mach, -np.inf)))
    return {"mach": float(mach[i]), "x": float(x[i])}
