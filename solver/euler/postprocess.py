"""Quantities derived from a converged (or not) state: wall distribution, mass flows, exit angle
and Mach number, mixed-out loss, entropy. Inputs are non-dimensional (p01 = 1, rho01 = 1,
R T01 = 1, lengths in axial chords); see ``solve.py`` for the conversion to SI.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from solver.gas import isentropic_mach, total_to_static_pressure_ratio

from .state import sound_speed


@dataclass(frozen=True)
class WallFaces:
    """Blade wall faces: midpoints (n, 2), unit normals out of the fluid (into the blade) (n, 2),
    face node indices (n, 2), wall pressure reconstructed to the face p [Pa], p/p01 [-] and the
    isentropic Mach number from p/p01 [-]."""

    midpoints: np.ndarray
    normals: np.ndarray
    nodes: np.ndarray
    p: np.ndarray
    p_over_p01: np.ndarray
    mach_is: np.ndarray


def wall_faces(fm, evaluation, gamma, p01) -> WallFaces:
    faces = fm.boundaries["blade"]
    p_ratio = evaluation.boundary["blade"][1][:, 3]
    return WallFaces(faces.midpoint, faces.normal, faces.nodes, p_ratio * p01, p_ratio,
                     isentropic_mach(p_ratio, gamma))


def mass_flows(evaluation):
    """(inflow, outflow) per unit span and passage, non-dimensional (rho01 sqrt(R T01) chord)."""
    return (-evaluation.boundary["inlet"][2][:, 0].sum(), evaluation.boundary["outlet"][2][:, 0].sum())


def exit_averages(evaluation, gamma):
    """Mass-averaged outlet flow angle [deg], atan2(v, u), and Mach number |V|/a at the outlet
    faces, weighted by the face mass flows."""
    _, q_b, flux = evaluation.boundary["outlet"]
    weight = flux[:, 0] / flux[:, 0].sum()
    angle = np.degrees(np.arctan2(q_b[:, 2], q_b[:, 1]))
    mach = np.hypot(q_b[:, 1], q_b[:, 2]) / sound_speed(q_b, gamma)
    return float(weight @ angle), float(weight @ mach)


def outlet_axial_mach(evaluation, gamma, normal):
    """Mass-averaged Mach number of the velocity normal to the outlet, (V . n)/a, over its faces
    (``normal`` (n, 2) the outlet's unit normals): the outlet fixes a pressure only while it is < 1."""
    _, q_b, flux = evaluation.boundary["outlet"]
    weight = flux[:, 0] / flux[:, 0].sum()
    return float(weight @ ((q_b[:, 1] * normal[:, 0] + q_b[:, 2] * normal[:, 1]) / sound_speed(q_b, gamma)))


@dataclass(frozen=True)
class MixedOut:
    """Uniform state far downstream with the outlet's fluxes of mass, momentum and energy
    (non-dimensional p, rho; angle [deg]); p0 its total pressure over p01."""

    p: float
    rho: float
    mach: float
    angle_deg: float
    p0: float


def mixed_out(evaluation, pitch, gamma) -> MixedOut:
    """Control volume from the outlet to a line x = const far downstream (periodic sides cancel):
    m = rho u W, Ix = m u + p W, Iy = m v, m H = energy flux, W = pitch. Eliminating p and rho,
    -(g+1)/(2(g-1)) u^2 + g/(g-1) (Ix/m) u + v^2/2 - H = 0; the subsonic (smaller) root is u."""
    flux = evaluation.boundary["outlet"][2].sum(axis=0)
    m, ix, iy, energy = flux
    v = iy / m
    total_enthalpy = energy / m
    a2 = -(gamma + 1.0) / (2.0 * (gamma - 1.0))
    b2 = gamma / (gamma - 1.0) * ix / m
    c2 = 0.5 * v * v - total_enthalpy
    u = (-b2 + np.sqrt(max(b2 * b2 - 4.0 * a2 * c2, 0.0))) / (2.0 * a2)
    p = (ix - m * u) / pitch
    rho = m / (u * pitch)
    mach = np.hypot(u, v) / np.sqrt(gamma * p / rho)
    p0 = p * float(total_to_static_pressure_ratio(mach, gamma))
    return MixedOut(p=float(p), rho=float(rho), mach=float(mach),
                    angle_deg=float(np.degrees(np.arctan2(v, u))), p0=float(p0))


def loss_coefficient(mixed: MixedOut, exit_pressure):
    """(p01 - p02_mixed) / (p01 - p2), p2 the imposed outlet static pressure (here p01 = 1)."""
    return (1.0 - mixed.p0) / (1.0 - exit_pressure)


def entropy(q, gamma, gas_constant):
    """s - s_inlet = R/(gamma-1) ln((p/p01) (rho01/rho)^gamma) [J/(kg K)]."""
    return gas_constant / (gamma - 1.0) * np.log(q[:, 3] / q[:, 0] ** gamma)
