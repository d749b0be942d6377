"""Slope limiters, chosen by name: ``LIMITERS.get(name)`` is the limiter's code for
``limiter_functions.limit(code, d1, d2, eps2) -> phi`` (one value, compiled; ``kernels.py`` calls
it per cell face). This module imports no numba: a case's settings are checked without it.

d2 = grad q . (x_face - x_cell) is the unlimited change to a face; d1 = q_max - q if d2 > 0,
else q_min - q (extremes over the cell's node-neighbour stencil); eps2 = (K h)^3 with
h = sqrt(cell area). The cell's limiter is the minimum of phi over its faces.
"""

from __future__ import annotations

from .registry import Registry

LIMITERS = Registry("limiter")
VENKATAKRISHNAN, BARTH_JESPERSEN, UNLIMITED = 0, 1, 2

LIMITERS.register("venkatakrishnan")(VENKATAKRISHNAN)
LIMITERS.register("barth_jespersen")(BARTH_JESPERSEN)
LIMITERS.register("none")(UNLIMITED)
