"""Finite-volume residual of the 2D Euler equations on a ``FaceMesh``.

R_i = sum over faces of cell i of F(q_L, q_R, n) |face| (out of the cell), so that the
semi-discrete equations read V_i dU_i/dt = -R_i. Second order: primitive variables are
reconstructed linearly, q_face = q_i + phi_i grad q_i . (x_face - x_i), with the limiter phi
(optionally frozen); a face whose reconstructed density or pressure is not positive falls back
to first order. Every piece (flux, gradient, limiter, boundary conditions) comes from a registry.
The loops over cells and faces are the compiled kernels of ``kernels.py`` (A2 medium, 23,548
cells: see ``evaluate``); the boundary conditions stay numpy functions of their faces' states.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from . import kernels
from .bcs import BCS, BoundaryData
from .errors import MeshError
from .fluxes import FLUXES
from .gradients import GRADIENTS
from .limiters import LIMITERS
from .mesh import index_array
from .state import physical_flux, to_primitive


@dataclass(frozen=True)
class ResidualEvaluation:
    """Residual (C, 4), limiter used (C, 4) or None, and per boundary: q inside, q_b, flux."""

    residual: np.ndarray
    phi: np.ndarray | None
    boundary: dict


class Discretisation:
    """Residual evaluation; ``second_order=False`` gives the first-order residual."""

    def __init__(self, fm, settings, data: BoundaryData):
        self.fm = fm
        self.gamma = data.gamma
        self.data = data
        self.flux = FLUXES.get(settings.flux)
        if set(settings.boundary_conditions) != set(fm.boundaries):
            raise MeshError(f"the mesh's physical boundaries {sorted(fm.boundaries)} are not those of the boundary "
                            f"conditions {sorted(settings.boundary_conditions)}")
        self.bcs = {tag: BCS.get(name) for tag, name in settings.boundary_conditions.items()}
        self.limiter = LIMITERS.get(settings.limiter)
        gx, gy = GRADIENTS.get(settings.gradient)(fm)  # one canonical CSR pattern (see gradients.py)
        if not (np.array_equal(gx.indptr, gy.indptr) and np.array_equal(gx.indices, gy.indices)):
            raise ValueError(f"gradient {settings.gradient!r}: Gx and Gy must share one CSR pattern")
        self.gradient_pattern = (index_array(gx.indptr), index_array(gx.indices),
                                 np.ascontiguousarray(gx.data, dtype=np.float64), np.ascontiguousarray(gy.data, dtype=np.float64))
        length = np.sqrt(fm.areas)
        if settings.limiter_length is not None:
            length = np.full(fm.n_cells, settings.limiter_length)
        self.eps2 = (settings.limiter_k * length) ** 3
        # cell -> face offsets r = x_face - x_cell (interior both sides, then boundaries)
        self.r_owner = fm.face_midpoint - fm.centres[fm.face_owner]
        self.r_neighbour = fm.face_midpoint - fm.face_shift - fm.centres[fm.face_neighbour]
        self.r_boundary = {t: b.midpoint - fm.centres[b.owner] for t, b in fm.boundaries.items()}
        inc_cell = np.concatenate(
            [fm.face_owner, fm.face_neighbour] + [b.owner for b in fm.boundaries.values()]
        )
        inc_r = np.concatenate([self.r_owner, self.r_neighbour] + list(self.r_boundary.values()))
        order = np.argsort(inc_cell, kind="stable")
        # each cell's face offsets, grouped by cell (offsets of the groups with the total appended)
        self.cell_face_r = np.ascontiguousarray(inc_r[order])
        self.cell_face_start = index_array(np.searchsorted(inc_cell[order], np.arange(fm.n_cells + 1)))
        self.node_start = index_array(np.append(fm.node_start, len(fm.node_cells)))
        self.cell_start = index_array(np.append(fm.cell_start, len(fm.cell_nodes)))

    def boundary_data(self, tag, q_in, copies=1):
        """The data of boundary ``tag``'s condition for its inside states q_in, per-face values
        repeated ``copies`` times (the Jacobian stacks that many perturbed copies of the faces)."""
        face_data = getattr(self.bcs[tag], "face_data", None)
        if face_data is None:
            return self.data
        faces = self.fm.boundaries[tag]
        data = face_data(q_in, faces.normal, faces.length, self.data)
        return dataclasses.replace(data, exit_pressure=np.tile(data.exit_pressure, copies))

    def gradients(self, q):
        """(C, 2, 4): d q / dx, d q / dy."""
        grad = np.empty((len(q), 2, 4))
        kernels.gradients(q, *self.gradient_pattern, grad)
        return grad

    def limiter_values(self, q, grad):
        """Cell limiter (C, 4) = min over the cell's faces of the registered limiter; q_max, q_min
        over the cell and its node neighbours (through the node groups, see ``FaceMesh``)."""
        fm = self.fm
        phi = np.empty((len(q), 4))
        kernels.limiter_values(self.limiter, q, grad, fm.node_cells, self.node_start, fm.cell_nodes,
                               self.cell_start, self.cell_face_r, self.cell_face_start, self.eps2, phi)
        return phi

    def evaluate(self, U, second_order=True, phi=None) -> ResidualEvaluation:
        """Residual of the conservative state U (C, 4); ``phi`` given: frozen limiter.

        A2 medium (23,548 cells, 35,094 interior faces), CPU per evaluation on the 2-core machine at
        load 13: 7.6-9.5 ms with the limiter, 4.9-7.3 ms with it frozen (a Jacobian-vector product),
        against 21-26 and 13-14 ms for the numpy code before, in the same minutes."""
        fm, g = self.fm, self.gamma
        q = to_primitive(U, g)
        grad, limited = np.empty((1, 2, 4)), np.empty((1, 4))  # unused at first order
        if second_order:
            grad = self.gradients(q)
            if phi is None:
                phi = self.limiter_values(q, grad)
            limited = np.ascontiguousarray(phi, dtype=np.float64)
        else:
            phi = None
        residual = np.zeros((fm.n_cells, 4))
        kernels.interior_residual(self.flux.code, second_order, q, grad, limited, fm.face_owner, fm.face_neighbour,
                                  self.r_owner, self.r_neighbour, fm.face_normal, fm.face_length, g, residual)
        boundary = {}
        for tag, faces in fm.boundaries.items():
            q_in = np.empty((len(faces.owner), 4))
            kernels.boundary_states(second_order, q, grad, limited, faces.owner, self.r_boundary[tag], q_in)
            q_b = self.bcs[tag](q_in, faces.normal, self.boundary_data(tag, q_in))
            b_flux = physical_flux(q_b, faces.normal, g) * faces.length[:, None]
            kernels.scatter_add(faces.owner, b_flux, residual)
            boundary[tag] = (q_in, q_b, b_flux)
        return ResidualEvaluation(residual=residual, phi=phi, boundary=boundary)
