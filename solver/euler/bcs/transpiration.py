"""Transpiration wall: a slip wall through which a given mass flux enters the fluid.

The displacement of a boundary layer is carried into the inviscid flow by blowing through the
wall (Lighthill 1958, "On displacement thickness", J. Fluid Mech. 4; Lock & Williams 1987,
Prog. Aerospace Sci. 24): the mass flux per unit wall area into the fluid is

    rho_w v_n = d(rho_e ue delta*)/ds     (s along the wall, downstream),

which is what the coupling (solver.interaction.euler_coupling) hands over, one value per blade
wall face. The boundary state keeps the density, the pressure and the tangential velocity
reconstructed from inside and takes the normal velocity that carries that flux:
q_b = (rho, V - (V.n) n - (mdot/rho) n, p), n the unit normal out of the fluid (into the blade),
so F(q_b).n = (-mdot, -mdot V_b + p n, -mdot H_b): mdot enters with the momentum and total
enthalpy of the fluid next to the wall. mdot = 0 is the slip wall (solver.euler.bcs.wall).
Non-dimensional as the solver: rho by rho01, velocities by sqrt(R T01).
"""

from __future__ import annotations

import numpy as np


class TranspirationWall:
    """The boundary condition q_b(q_in, normal, data) of a wall with the face mass fluxes ``mass_flux``
    (n,) into the fluid [rho01 sqrt(R T01)], in the order of the mesh's blade faces.

    The solver's Jacobian (solver.euler.jacobian) calls a condition on its faces' rows repeated
    for the perturbed columns (k n rows): the fluxes are repeated alike."""

    def __init__(self, mass_flux: np.ndarray):
        mass_flux = np.asarray(mass_flux, dtype=float)
        if mass_flux.ndim != 1 or not np.all(np.isfinite(mass_flux)):
            raise ValueError(f"mass_flux must be a finite 1-D array of face values (shape {mass_flux.shape})")
        self.mass_flux = mass_flux

    def __call__(self, q_in, normal, data):
        n = self.mass_flux.size
        if len(q_in) % n:
            raise ValueError(f"the wall has {n} faces with a mass flux, the state {len(q_in)} rows")
        blowing = np.tile(self.mass_flux, len(q_in) // n) / q_in[:, 0]
        un = q_in[:, 1] * normal[:, 0] + q_in[:, 2] * normal[:, 1] + blowing
        return np.stack(
            [q_in[:, 0], q_in[:, 1] - un * normal[:, 0], q_in[:, 2] - un * normal[:, 1], q_in[:, 3]],
            axis=1,
        )
