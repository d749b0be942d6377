"""Boundary conditions, chosen by name: ``BCS.get(name)(q_in, normal, data) -> q_b``.

q_in: primitive state reconstructed from inside at the boundary faces (n, 4); normal: unit
normals pointing out of the domain (n, 2); data: ``BoundaryData`` (non-dimensional). The
boundary flux is the physical flux of q_b, F(q_b).n: the same for every condition. A condition
whose data depend on the whole boundary (the mean-pressure outlet) also has
``face_data(q_in, normal, length, data) -> BoundaryData``, called before it on the same faces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..registry import Registry

BCS = Registry("boundary condition")


@dataclass(frozen=True)
class BoundaryData:
    """Non-dimensional boundary data: p0 = 1, T0 = 1 and R = 1 at the inlet (a0^2 = gamma)."""

    gamma: float
    inlet_direction: np.ndarray  # (cos alpha1, sin alpha1)
    exit_pressure: float | np.ndarray  # p2 / p01, or one value per face (see ``face_data``)


from . import inlet, outlet, wall  # noqa: E402, F401 - imported to register; below the names they import from here
