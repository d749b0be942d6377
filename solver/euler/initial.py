"""Initial flow: isentropic, angle blended linearly from inlet to exit over 0 <= x <= 1 (the
blade's axial extent), Mach number from continuity of the axial mass flux per unit pitch.

Mass flux per unit area rho V cos(alpha) = m is taken from the isentropic exit state (M2is,
alpha2); at each x the subsonic Mach number with rho(M) a(M) M cos(alpha(x)) = m is found by
bisection (vectorised). Blade blockage is ignored. The exit angle is the given guess, or the
direction of a least-squares line through the blade nodes within 0.1 chord of the trailing edge
(widened to at least three distinct x values on coarse meshes).
"""

from __future__ import annotations

import numpy as np

from solver.gas import total_to_static_pressure_ratio, total_to_static_temperature_ratio

from .state import to_conservative


def trailing_edge_angle_deg(mesh) -> float | None:
    """Direction of the blade near its trailing edge [deg], None if the mesh has no blade."""
    edges = np.asarray(mesh.boundary_edges["blade"]).reshape(-1, 2)
    if len(edges) == 0:
        return None
    xy = np.asarray(mesh.points)[np.unique(edges)]
    distinct = np.unique(xy[:, 0])
    start = min(xy[:, 0].max() - 0.1, distinct[max(len(distinct) - 3, 0)])  # >= 3 distinct x
    near = xy[xy[:, 0] >= start]
    slope = np.polyfit(near[:, 0], near[:, 1], 1)[0]
    return float(np.degrees(np.arctan(slope)))


def _mass_flux(mach, gamma):
    """rho a M in units of rho0 a0 (non-dimensional, isentropic)."""
    t = 1.0 / total_to_static_temperature_ratio(mach, gamma)
    return t ** (1.0 / (gamma - 1.0)) * np.sqrt(t) * mach


def initial_state(centres, inlet_angle_deg, exit_angle_deg, exit_mach, gamma):
    """Conservative state (C, 4), non-dimensional (p01 = 1, R T01 = 1)."""
    x = centres[:, 0]
    blend = np.clip(x, 0.0, 1.0)
    alpha = np.radians(inlet_angle_deg + blend * (exit_angle_deg - inlet_angle_deg))
    target = _mass_flux(exit_mach, gamma) * np.cos(np.radians(exit_angle_deg)) / np.cos(alpha)
    # one bisection a distinct target (the cells up- and downstream of the blade share theirs:
    # 54 % of A2 medium's), on all of them at once; mass flux grows with M on [0, 1]
    target, cell_target = np.unique(target, return_inverse=True)
    lo, hi = np.zeros_like(target), np.ones_like(target)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        below = _mass_flux(mid, gamma) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    mach = np.minimum(0.5 * (lo + hi), 0.95)[cell_target]
    t = 1.0 / total_to_static_temperature_ratio(mach, gamma)
    p = 1.0 / total_to_static_pressure_ratio(mach, gamma)
    speed = mach * np.sqrt(gamma * t)
    q = np.stack([p / t, speed * np.cos(alpha), speed * np.sin(alpha), p], axis=1)
    return to_conservative(q, gamma)


def guessed_state(mesh, centres, conditions) -> np.ndarray:
    """The solver's start on ``mesh`` (cell ``centres``) for ``conditions`` (EulerFlowConditions):
    ``initial_state`` with the exit angle guess, else the trailing edge's direction, else the inlet angle."""
    exit_guess = conditions.exit_angle_guess_deg
    if exit_guess is None:
        exit_guess = trailing_edge_angle_deg(mesh)
    if exit_guess is None:
        exit_guess = conditions.inlet_angle_deg
    return initial_state(centres, conditions.inlet_angle_deg, exit_guess, conditions.exit_mach_is, conditions.gamma)
