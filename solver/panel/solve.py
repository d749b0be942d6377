"""Linear-vorticity panel solution for a linear cascade (or an isolated airfoil).

Unknowns: the vortex density gamma_k at the n + 1 nodes of the clockwise contour (see
geometry.py), linear along each panel. With the flow on the right of the direction of travel
and the fluid inside the blade at rest, the surface speed is the sheet strength: V = gamma on
the suction surface (travelled LE -> TE) and V = -gamma on the pressure surface.

Equations (n + 1):
  * zero normal velocity at the n panel midpoints m_i with outward normal n_i = -i tau_i:
        Re[(conj(V_m) + sum_k K_ik gamma_k) n_i] = 0,
    K from kernel.nodal_influence (periodic kernel when a pitch S is given);
  * Kutta condition gamma_0 + gamma_n = 0 (equal speed on both sides of the TE point, or of
    the closure point of a finite TE).

Far field (cascade). Each row of vortex panels adds v = -+Gamma/(2S) far up/downstream, where
Gamma = int gamma ds (counter-clockwise positive) = sum_k w_k gamma_k (trapezoid weights, exact
for linear gamma). Posing the onset flow as the vector mean V_m = V1 + i Gamma/(2S) makes the
velocity far upstream exactly V1 (cos a1, sin a1); the Gamma term is linear in gamma and goes
into the matrix. (Posing V1 upstream directly, with the kernel coth + 1 that vanishes upstream,
is the same linear system; the velocity field, hence V/V1, does not depend on the choice.)
Downstream the velocity is V_m + i Gamma/(2S), so, with the axial velocity Vx = V1 cos a1
unchanged (continuity, incompressible),

    tan a2 = tan a1 + Gamma / (S Vx),   i.e.  S Vx (tan a1 - tan a2) = -Gamma,

so a turbine (clockwise turning, a2 < a1) has Gamma < 0. Isolated airfoil (pitch None): the
onset flow is V1 and there is no turning far away (exit angle = inlet angle, V2 = V1).

Everything is computed for V1 = 1 and reported as V/V1 = |gamma|, V/V2 and Gamma / (V1 b).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .compressible import inlet_mach_from_exit, surface_mach
from .geometry import build_contour, check_flow
from .kernel import nodal_from_panels, panel_influence


@dataclass(frozen=True)
class SurfaceSolution:
    """One blade surface, LE -> TE, at the panel corners (the input points).

    x, y: corner coordinates [b]; s: arc length along the panels from the LE [b];
    v_over_v1, v_over_v2: surface speed ratios [-]; cp: 1 - (V/V1)^2 (incompressible, inlet
    dynamic head) [-]; mach_is: Karman-Tsien isentropic Mach [-] (None without exit_mach,
    NaN where the correction is undefined).
    The last (TE) entry is the least reliable value: the Kutta condition only equates the two
    TE speeds, and at a wedge TE (exact speed 0) the node value can be an outlier (measured
    1.09 to 2.44 V2 against 0.85 to 0.96 V2 one node upstream on blade A2, depending on the
    TE spacing).
    """

    x: np.ndarray
    y: np.ndarray
    s: np.ndarray
    v_over_v1: np.ndarray
    v_over_v2: np.ndarray
    cp: np.ndarray
    mach_is: np.ndarray | None


@dataclass(frozen=True)
class PanelResult:
    """Panel-method solution. Angles in degrees; circulation Gamma/(V1 b), counter-clockwise
    positive (negative for a turbine); wall_s: wall-clock time of the solve_cascade call [s];
    inlet_mach (from continuity) and exit_mach: None without exit_mach."""

    suction: SurfaceSolution
    pressure: SurfaceSolution
    inlet_flow_angle_deg: float
    exit_flow_angle_deg: float
    circulation: float
    inlet_mach: float | None
    exit_mach: float | None
    wall_s: float
    warnings: list[str]


def vorticity_system(nodes: np.ndarray, inlet_angle_deg: float, pitch: float | None, coefficients=None):
    """(matrix, rhs, weights) of the panel equations (module docstring) for V1 = 1: the n + 1
    nodal vortex densities solve matrix @ gamma = rhs; weights @ gamma is the circulation.
    coefficients: the panels' (c_a, c_b) at their own midpoints (kernel.panel_influence with
    self_panel), if the caller has them already."""
    dz = np.diff(nodes)
    length = np.abs(dz)
    normal = -1j * dz / length
    mid = 0.5 * (nodes[:-1] + nodes[1:])
    n = dz.size
    weights = np.zeros(n + 1)
    weights[:-1] += 0.5 * length
    weights[1:] += 0.5 * length

    matrix = np.empty((n + 1, n + 1))
    if coefficients is None:
        coefficients = panel_influence(mid, nodes[:-1], nodes[1:], pitch, self_panel=np.arange(n))
    influence = nodal_from_panels(*coefficients)
    matrix[:n] = (influence * normal[:, None]).real
    if pitch is not None:
        matrix[:n] += normal.imag[:, None] * weights[None, :] / (2.0 * pitch)
    matrix[n] = 0.0
    matrix[n, [0, n]] = 1.0
    rhs = np.zeros(n + 1)
    rhs[:n] = -(np.exp(-1j * np.radians(inlet_angle_deg)) * normal).real
    return matrix, rhs, weights


def solve_vorticity(nodes: np.ndarray, inlet_angle_deg: float, pitch: float | None):
    """Nodal vortex densities gamma (n+1,) and circulation Gamma for V1 = 1 at inlet_angle_deg.

    nodes: complex (n+1,) closed clockwise contour, nodes[0] == nodes[-1] at the (closure) TE
    point (geometry.build_contour).
    """
    matrix, rhs, weights = vorticity_system(nodes, inlet_angle_deg, pitch)
    gamma = np.linalg.solve(matrix, rhs)
    return gamma, float(weights @ gamma)


def exit_angle_deg(inlet_angle_deg: float, circulation: float, pitch: float | None) -> float:
    """Exit flow angle from tan a2 = tan a1 + Gamma/(S V1 cos a1) (V1 = 1); a1 when isolated."""
    if pitch is None:
        return float(inlet_angle_deg)
    a1 = np.radians(inlet_angle_deg)
    return float(np.degrees(np.arctan(np.tan(a1) + circulation / (pitch * np.cos(a1)))))


def _x_ranges(x: np.ndarray, mask: np.ndarray) -> str:
    """'x = a..b, c..d' for the contiguous runs of True in mask."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(int), [0]])))
    return ", ".join(f"{x[i]:.3f}..{x[j - 1]:.3f}" for i, j in zip(edges[::2], edges[1::2]))


def solve_cascade(suction, pressure, inlet_angle: float, pitch: float | None,
                  exit_mach: float | None = None, gamma: float = 1.4) -> PanelResult:
    """Solve the incompressible potential flow through a linear cascade (pitch S along y) or
    about an isolated airfoil (pitch None).

    suction, pressure: (N, 2), (M, 2) corner points, each LE -> TE, sharing the LE point; the
    last points equal for a point TE, otherwise the TE gap is closed by a short wedge
    (geometry.py); results are at the input points only.
    inlet_angle: alpha1 [deg], |alpha1| < 90. exit_mach: isentropic exit Mach for the
    Karman-Tsien estimate (solver.panel.compressible), or None. gamma: cp/cv.
    Raises PanelInputError (a ValueError) for bad input.
    """
    start = time.perf_counter()
    check_flow(inlet_angle, pitch, exit_mach, gamma)
    contour = build_contour(suction, pressure)
    vort, circulation = solve_vorticity(contour.nodes, inlet_angle, pitch)
    alpha2 = exit_angle_deg(inlet_angle, circulation, pitch)
    v2 = np.cos(np.radians(inlet_angle)) / np.cos(np.radians(alpha2))

    inlet_mach = None if exit_mach is None else inlet_mach_from_exit(exit_mach, inlet_angle,
                                                                     alpha2, gamma)
    warnings: list[str] = []

    def surface(name, idx):
        z = contour.nodes[idx]
        arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(z)))])
        speed = np.abs(vort[idx])
        mach = None
        if exit_mach is not None:
            mach, valid = surface_mach(speed / v2, exit_mach, gamma)
            if not valid.all():
                warnings.append(
                    f"{name} surface: Karman-Tsien estimate outside its range (local M > 0.9, "
                    f"beyond the vacuum limit, or corrected p > p0) at x = "
                    f"{_x_ranges(z.real, ~valid)}")
        return SurfaceSolution(x=z.real, y=z.imag, s=arc, v_over_v1=speed, v_over_v2=speed / v2,
                               cp=1.0 - speed**2, mach_is=mach)

    return PanelResult(
        suction=surface("suction", contour.suction),
        pressure=surface("pressure", contour.pressure),
        inlet_flow_angle_deg=float(inlet_angle),
        exit_flow_angle_deg=alpha2,
        circulation=circulation,
        inlet_mach=inlet_mach,
        exit_mach=exit_mach,
        wall_s=time.perf_counter() - start,
        warnings=warnings,
    )
