"""Slope limiters, chosen by name: ``LIMITERS.get(name)(d1, d2, eps2) -> phi`` (elementwise).

d2 = grad q . (x_face - x_cell) is the unlimited change to a face; d1 = q_max - q if d2 > 0,
else q_min - q (extremes over the cell's node-neighbour stencil); eps2 = (K h)^3 with
h = sqrt(cell area). The cell's limiter is the minimum of phi over its faces.
"""

from __future__ import annotations

import numpy as np

from .registry import Registry

LIMITERS = Registry("limiter")


@LIMITERS.register("venkatakrishnan")
def venkatakrishnan(d1, d2, eps2):
    """phi = min(1, (d1^2 + eps2 + 2 d1 d2) / (d1^2 + 2 d2^2 + d1 d2 + eps2)): ~1 where the changes
    are small against eps (smooth flow), ~d1/d2 at sharp extrema. The rational function exceeds 1
    for d1/d2 > 2 (up to ~1.08): the cap keeps the reconstruction within the neighbour range."""
    return np.minimum(1.0, (d1 * d1 + eps2 + 2.0 * d1 * d2) / (d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2))


@LIMITERS.register("barth_jespersen")
def barth_jespersen(d1, d2, eps2):
    """phi = min(1, d1/d2) (no new extrema; not differentiable, stalls convergence unfrozen)."""
    safe = np.where(d2 == 0.0, 1.0, d2)
    return np.where(d2 == 0.0, 1.0, np.minimum(1.0, d1 / safe))


@LIMITERS.register("none")
def unlimited(d1, d2, eps2):
    """phi = 1 (unlimited second order; smooth subsonic flows only)."""
    return np.ones_like(d2)
