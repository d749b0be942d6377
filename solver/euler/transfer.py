"""Transfer of a cell field from one passage mesh to another (grid sequencing's interpolation).

For every target cell centre x_t the nearest source centre x_s (a k-d tree over the source
centres and their images shifted by -pitch, +pitch in y, so the periodic seam is no seam) gives

    q_t = q_s + grad q_s . (x_t - x_s),

grad q_s the source mesh's least-squares gradient (``gradients.least_squares``: exact for linear
fields; its stencil crosses the periodic faces with the shifted centres). A field linear in x and
y is reproduced to round-off wherever it is periodic-consistent (every target whose source cell's
stencil does not cross the seam; across the seam only periodic fields are meaningful, and those
are reproduced to the reconstruction's second order). The source is the nearest centre, which
lies on the target's side of the blade (a Delaunay interpolant over the centres would reach
across the blade's hole near the wall).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .gradients import GRADIENTS


@dataclass(frozen=True)
class CellTransfer:
    """The linear map source cells -> target cells: ``source`` (T,) nearest source cell of each
    target, ``offset`` (T, 2) x_t - x_s with x_s the source centre's image nearest x_t, and the
    source mesh's gradient operators ``gx``, ``gy`` (sparse (S, S))."""

    source: np.ndarray
    offset: np.ndarray
    gx: object
    gy: object

    def __call__(self, field: np.ndarray) -> np.ndarray:
        """The field (S, k) of the source cells at the target centres (T, k), linearly reconstructed."""
        field = np.asarray(field, dtype=np.float64)
        grad_x, grad_y = self.gx @ field, self.gy @ field
        s = self.source
        return field[s] + self.offset[:, :1] * grad_x[s] + self.offset[:, 1:2] * grad_y[s]

    def nearest(self, field: np.ndarray) -> np.ndarray:
        """The field of each target's source cell (first order)."""
        return np.asarray(field)[self.source]


def cell_transfer(source_fm, target_centres: np.ndarray, pitch: float, gradient: str = "least_squares") -> CellTransfer:
    """The transfer from the cells of ``source_fm`` (a FaceMesh) to ``target_centres`` (T, 2) of a
    passage of the same ``pitch`` (periodic in y)."""
    centres = source_fm.centres
    shifts = np.array([0.0, -pitch, pitch])
    images = np.concatenate([centres + [0.0, s] for s in shifts])
    _, index = cKDTree(images).query(target_centres)
    source = index % len(centres)
    offset = target_centres - images[index]
    gx, gy = GRADIENTS.get(gradient)(source_fm)
    return CellTransfer(source=source, offset=offset, gx=gx, gy=gy)
