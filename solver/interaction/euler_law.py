"""The interaction law of the Euler coupling (solver.interaction.euler_coupling): how the layers'
Newton solution takes the edge speed to respond to a change of their sources.

    law = InteractionLaw(base, exit_mach)
    law.record(sigma_k, gamma_k, wake_k)      # after each Euler solve
    panels = law.base()                        # SourcePanels with the law's source influence

At outer step k the vortex density at the contour nodes (and the velocity at the wake points)
that the layers see is

    gamma = gamma_E,k + G (sigma - sigma_k) + G_w sigma_w,

gamma_E,k that of the Euler solution with the transpiration of the blade sources sigma_k of the
last layers (solver.interaction.euler_transfer), G the law's blade-source columns and G_w the
panel method's wake-source columns. G is

1. the panel method's source influence G_p over beta = sqrt(1 - M2^2) (Prandtl-Glauert about the
   exit state, as the panel method's speeds are corrected about it; at least BETA_MIN): an
   incompressible law underestimates the compressible response. A2 at exit Mach 0.8, coarse
   mesh: 8 outer steps with G_p (interface residual falling 0.6 a step), 4 with G_p/0.6 (0.3 a
   step); medium: G_p diverged (the residual at the suction shock, x 0.22, 4e-2 -> 1.3e-1 in 4
   steps), G_p/0.6 fell only 0.85 a step (12 steps, not converged);
   each contour node's row then scaled by beta / beta_n, beta_n = sqrt(1 - M_n^2) of the node's
   own Mach number M_n in the inviscid Euler solution (at least BETA_MIN, ``node_mach``): the
   small-disturbance response of the speed at a point grows as 1/beta there, so the law is
   Prandtl-Glauert about the local state where the suction surface is near sonic. Without it
   the A2 medium coupling at exit Mach 0.8 took 5 outer steps, the interface residual held at
   the three stations about the shock and the bubble (xi 0.24-0.28) at every other step (1.9e-2,
   1.7e-2, 2.3e-3, 2.2e-3, 4.3e-4 V2, the layers' mass defect there overshooting by -0.5 to
   -0.65 of each change); with it 3 (1.8e-2, 3.1e-3, 9.2e-4 V2; measured). On the coarse mesh
   at exit Mach 0.8 / 0.85 / 0.9: 4 / 9 / 14 outer steps with it as without (the exit's own
   beta is at BETA_MIN at 0.9, so the rows change little there; measured);
2. corrected by the Euler solver's own responses measured so far, a least-squares multi-secant
   update (the interface quasi-Newton method IQN-ILS, Degroote, Bathe & Vierendeels 2009,
   Comput. Struct. 87): with the changes of the sources S = [Delta sigma_j] and of the Euler
   speeds Y = [Delta gamma_E,j] between consecutive Euler solves with layers (``record``ed), G =
   G0 + (Y - G0 S) S^+, so that G S = Y (every measured response is reproduced) and G = G0 across
   the span of S. On A2 at exit Mach 0.8 medium: 4 outer steps (interface residual 2.4e-2,
   1.4e-2, 4.3e-3, 6.4e-4 V2). The change from the inviscid solution to the first layers' is not
   one of them (euler_coupling records from the first solve with layers): it is the layers' whole
   displacement, beyond the range where the response is linear (the shock moves with it). Left
   in, A2 on the coarse mesh took 12 outer steps at exit Mach 0.85 and did not converge in 12 at
   0.9; left out, 9 and 8, and 4 at 0.8 as before (measured).

A point trailing edge's speed (the Euler flow's there, euler_coupling.EulerSampler.panels) takes
the same law: its blade-source row t (the panel method's trailing-edge condition,
solver.interaction.influence.trailing_edge_speed) over beta, corrected by the measured changes
of the Euler trailing-edge speed (gamma_0 - gamma_n)/2, t = t0 + (Y_te - t0 S) S^+. Left the
panel method's incompressible row, it was the largest interface residual of every step on A2 at
exit Mach 0.8 (medium mesh; the trailing-edge stations, falling only 0.35 a step: 4.7e-2, 1.8e-2,
6.2e-3, 2.0e-3, 7.9e-4 V2, 5 outer steps); with it the shock's stations are (1.9e-2, 1.7e-2,
2.3e-3, 1.9e-3, 1.9e-4 V2: the same 5 steps, the last residual a quarter; measured).

G_w is not changed: it carries the wake's displacement, which the Euler mesh does not have. At
convergence (sigma = sigma_k) G and t drop out, so the coupled solution, ue = ue_E(m) + D_w m_w,
is the same whatever they are; they only set the path to it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .influence import SourcePanels

BETA_MIN = 0.4
"""Smallest Prandtl-Glauert factor (exit Mach 0.92)."""
SECANT_RCOND = 1e-3
"""Relative cut-off of the singular values of S in S^+ (numpy.linalg.pinv): nearly parallel
source changes do not blow the correction up."""


def prandtl_glauert(mach):
    """beta = sqrt(1 - M^2), at least BETA_MIN (a float for a float, an array for an array)."""
    beta = np.maximum(np.sqrt(np.maximum(1.0 - np.square(mach), 0.0)), BETA_MIN)
    return float(beta) if np.ndim(beta) == 0 else beta


class InteractionLaw:
    """G of the module docstring for the panel solution ``base`` (blade panels first in its
    source columns) at exit Mach number ``exit_mach``; ``node_mach``: the Mach number at the
    contour nodes (n+1,) whose rows are scaled to the local Prandtl-Glauert factor (item 1)."""

    def __init__(self, base: SourcePanels, exit_mach: float, node_mach: np.ndarray | None = None):
        self.panels = base
        self.n = base.nodes.size - 1
        beta = prandtl_glauert(exit_mach)
        rows = np.ones(self.n + 1) if node_mach is None else beta / prandtl_glauert(np.asarray(node_mach, float))
        self.gamma0 = base.gamma_sigma[:, :self.n] / beta * rows[:, None]
        self.wake0 = base.wake_sigma[:, :self.n] / beta
        self.te0 = None if base.trailing_edge is None else base.trailing_edge.speed_sigma[:self.n] / beta
        self.history: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.law = self._with(self.gamma0, self.wake0, self.te0)

    def _with(self, gamma_blade: np.ndarray, wake_blade: np.ndarray, te_blade: np.ndarray | None) -> SourcePanels:
        base = self.panels
        te = base.trailing_edge
        if te is not None:
            te = dataclasses.replace(te, speed_sigma=np.concatenate([te_blade, te.speed_sigma[self.n:]]))
        return dataclasses.replace(base, gamma_sigma=np.hstack([gamma_blade, base.gamma_sigma[:, self.n:]]),
                                   wake_sigma=np.hstack([wake_blade, base.wake_sigma[:, self.n:]]),
                                   trailing_edge=te)

    def base(self) -> SourcePanels:
        """The panel solution with the law's source influence (its gamma and wake velocity the
        panel method's: euler_coupling.EulerSampler.panels sets them about the Euler solution)."""
        return self.law

    def record(self, sigma: np.ndarray, gamma: np.ndarray, wake: np.ndarray) -> None:
        """One Euler solution: its blade sources sigma (n,), gamma at the contour nodes (n+1,), the
        velocity u - i v at the wake points (K,); the law (and a point trailing edge's row) is
        corrected by every change so far."""
        self.history.append((np.asarray(sigma, float), np.asarray(gamma, float), np.asarray(wake, complex)))
        if len(self.history) < 2:
            return
        s, g, w = (np.stack([b[i] - a[i] for a, b in zip(self.history[:-1], self.history[1:])], axis=1)
                   for i in range(3))
        inverse = np.linalg.pinv(s, rcond=SECANT_RCOND)
        te = None if self.te0 is None else self.te0 + (0.5 * (g[0] - g[-1]) - self.te0 @ s) @ inverse
        self.law = self._with(self.gamma0 + (g - self.gamma0 @ s) @ inverse,
                              self.wake0 + (w - self.wake0 @ s) @ inverse, te)
