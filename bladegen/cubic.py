"""Cubic parametric spline through the same nodes, for the paper's Figure-3 comparison.

Segment i: X_i(s) = x_i + f_i s + (3 (x_{i+1} - x_i) - 2 f_i - f_{i+1}) s^2
                    + (2 (x_i - x_{i+1}) + f_i + f_{i+1}) s^3,
second-derivative continuity at interior nodes, f_{i-1} + 4 f_i + f_{i+1} = 3 (x_{i+1} - x_{i-1}),
and the quartic's end slopes r'(P1) = A1 (cos b1, sin b1), r'(Pn) = An (cos bn, sin bn) with the
same A (a clamped cubic has no freedom left for the curvature at P1). It is C2: curvature is
continuous at the knots but its slope jumps.
"""

from __future__ import annotations

import numpy as np

from .polycurve import PiecewiseCurve
from .quartic import unit


def cubic_spline(nodes: np.ndarray, start_angle: float, end_angle: float, a_start: float, a_end: float) -> PiecewiseCurve:
    nodes = np.asarray(nodes, dtype=float)
    n = nodes.shape[0]
    matrix = np.zeros((n, n))
    rhs = np.zeros((n, 2))
    matrix[0, 0] = matrix[-1, -1] = 1.0
    rhs[0] = a_start * unit(start_angle)
    rhs[-1] = a_end * unit(end_angle)
    for i in range(1, n - 1):
        matrix[i, i - 1 : i + 2] = [1.0, 4.0, 1.0]
        rhs[i] = 3.0 * (nodes[i + 1] - nodes[i - 1])
    f = np.linalg.solve(matrix, rhs)
    x0, x1, f0, f1 = nodes[:-1], nodes[1:], f[:-1], f[1:]
    a2 = 3.0 * (x1 - x0) - 2.0 * f0 - f1
    a3 = 2.0 * (x0 - x1) + f0 + f1
    return PiecewiseCurve(np.stack([x0, f0, a2, a3], axis=-2))
