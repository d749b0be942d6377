"""The slope limiters of ``limiters.py`` as compiled functions of one face change (see there for
d1, d2 and eps2)."""

from __future__ import annotations

from .compiled import compiled
from .limiters import BARTH_JESPERSEN, VENKATAKRISHNAN


@compiled
def venkatakrishnan(d1, d2, eps2):
    """phi = min(1, (d1^2 + eps2 + 2 d1 d2) / (d1^2 + 2 d2^2 + d1 d2 + eps2)): ~1 where the changes
    are small against eps (smooth flow), ~d1/d2 at sharp extrema. The rational function exceeds 1
    for d1/d2 > 2 (up to ~1.08): the cap keeps the reconstruction within the neighbour range."""
    return min(1.0, (d1 * d1 + eps2 + 2.0 * d1 * d2) / (d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2))


@compiled
def barth_jespersen(d1, d2):
    """phi = min(1, d1/d2) (no new extrema; not differentiable, stalls convergence unfrozen)."""
    return 1.0 if d2 == 0.0 else min(1.0, d1 / d2)


@compiled
def limit(code, d1, d2, eps2):
    """The limiter ``code`` of one face change; limiters.UNLIMITED: phi = 1 (smooth subsonic flows only)."""
    if code == VENKATAKRISHNAN:
        return venkatakrishnan(d1, d2, eps2)
    if code == BARTH_JESPERSEN:
        return barth_jespersen(d1, d2)
    return 1.0
