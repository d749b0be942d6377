"""The coupled Newton iteration's linear algebra (solver.interaction.block_system) and its
complex-step Jacobian (solver.interaction.newton.Coupling.jacobian, compiled), each against an
independent computation of the same numbers: the dense matrix solved by LAPACK, and the
residual's complex step one colour and one variable at a time (the method before the
vectorised one), on mid-iteration states of NACA 0012 (laminar, transition, turbulent and wake
rows)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.naca import naca

from solver.boundary_layer import ViscousConditions
from solver.boundary_layer.edge import EdgeGas
from solver.boundary_layer.transition.en import critical_n
from solver.interaction.block_system import NewtonSystem
from solver.interaction.equations import residual
from solver.interaction.influence import source_panels
from solver.interaction.layout import build_layout, inviscid_stagnation
from solver.interaction.newton import STEP, Coupling
from solver.interaction.panelling import repanel
from solver.interaction.solve import edge_speed_map, initial_iterate
from solver.panel.geometry import build_contour

PITCH = 20.0


def states(steps: tuple[int, ...]):
    """(coupling, iterate, xi) of NACA 0012 at Re 1e6, 2 deg (41 nodes a side, 12 wake stations)
    after each number of Newton steps."""
    upper, lower = naca("0012", 81)
    c = ViscousConditions(reynolds=1e6, turbulence_intensity=0.07, exit_mach=0.01, pitch=PITCH, exit_angle=2.0)
    contour = build_contour(*repanel(upper, lower, 41))
    panels = source_panels(contour, 2.0, PITCH, 12)
    layout = build_layout(panels, contour, inviscid_stagnation(panels.gamma, contour))
    coupling = Coupling(panels, contour, layout, EdgeGas(c), critical_n(0.07), 0.0, edge_speed_map(c), 1.0)
    xi = coupling.set_xi(layout.xi.copy())
    it = initial_iterate(coupling, xi, c.reynolds)
    done, out = 0, []
    with np.errstate(all="ignore"):
        for target in steps:
            for _ in range(target - done):
                _, _, xi = coupling.step(it, xi)
            done = target
            out.append((coupling, it.__class__(**{k: np.copy(v) for k, v in it.__dict__.items()}), xi.copy()))
    return out


def colour_jacobian(coupling, frozen, c3, theta, dstar, ue_c):
    """dR/d(own station), dR/d(upstream station) (N, 3, 4): the whole residual by complex step, one
    variable at a time, the stations of even and of odd position along their branch perturbed
    together (a row depends on its own station and the one upstream only)."""
    lay = coupling.layout
    n = theta.size
    colours = np.zeros(n, dtype=int)
    for b in np.unique(lay.branch):
        ids = np.flatnonzero(lay.branch == b)
        colours[ids] = np.arange(ids.size) % 2
    own, up = np.zeros((n, 3, 4)), np.zeros((n, 3, 4))
    prev = lay.previous
    has_prev = prev >= 0
    args = [c3, theta, dstar, ue_c]
    for colour in (0, 1):
        mask = colours == colour
        for q in range(4):
            perturbed = [a.astype(complex) for a in args]
            perturbed[q] = perturbed[q] + 1j * STEP * mask
            d = residual(frozen, *perturbed).imag / STEP
            own[mask, :, q] = d[mask]
            sel = has_prev & ~mask & (colours[np.where(has_prev, prev, 0)] == colour)
            up[sel, :, q] = d[sel]
    return own, up


@pytest.mark.parametrize("steps", [(0, 3, 6)])
def test_vectorised_jacobian_equals_the_colour_by_colour_complex_step(steps):
    """The vectorised Jacobian (4 closure copies, 8 row copies) against the colour-by-colour one,
    and its residual against equations.residual, on three states: equal to 1e-12 of each row's
    largest derivative (both are exact derivatives; they differ by rounding only), the residual
    to 1e-13 of its largest (a row is a sum of O(1) terms: 4e-15 measured). The junction rows
    (wake station 0) are differentiated by hand in both and are left out."""
    for coupling, it, xi in states(steps):
        _, ue_c, _, dstar = coupling.state(it)
        frozen = coupling.frozen(it.kind, xi)
        with np.errstate(all="ignore"):
            r, own, up = coupling.jacobian(frozen, it.c3, it.theta, dstar, ue_c)
            own_ref, up_ref = colour_jacobian(coupling, frozen, it.c3, it.theta, dstar, ue_c)
            r_ref = residual(frozen, it.c3, it.theta, dstar, ue_c)
        rows = np.arange(it.theta.size) != coupling.layout.wake_start
        scale = np.maximum(np.abs(own_ref).max(axis=2, keepdims=True), np.abs(up_ref).max(axis=2, keepdims=True)) + 1e-300
        assert np.abs((own - own_ref) / scale)[rows].max() < 1e-12
        assert np.abs((up - up_ref) / scale)[rows].max() < 1e-12
        assert np.allclose(r, r_ref, rtol=1e-12, atol=1e-13 * np.abs(r_ref).max())
        assert np.any(it.kind == 0) and np.any(it.kind == 1)   # laminar and turbulent rows both tested


def test_structured_solve_equals_the_dense_solve_on_newton_systems():
    """NewtonSystem.solve (Woodbury on L + J D S) against numpy.linalg.solve of its dense matrix on
    the assembled systems of three states: the same step to 1e-9 of its largest component (the
    dense solution's own error is cond(M) eps; cond(M) of these systems is up to ~1e5), and M x
    within 1e-10 of b (SOLVE_TOLERANCE)."""
    for coupling, it, xi in states((0, 3, 6)):
        with np.errstate(all="ignore"):
            system, _, rhs, *_ = coupling.assemble(coupling.frozen(it.kind, xi), it)
        dense = system.dense()
        x = system.solve(-rhs)
        reference = np.linalg.solve(dense, -rhs)
        assert np.abs(x - reference).max() < 1e-9 * np.abs(reference).max()
        assert np.linalg.norm(dense @ x + rhs) <= 1e-10 * np.linalg.norm(rhs)
        assert np.allclose(system.product(x), dense @ x, rtol=1e-13, atol=1e-13 * np.abs(dense @ x).max())


def random_system(rng, n: int, singular_block: int | None = None) -> NewtonSystem:
    """Two branches of (n - 10) // 2 stations and a junction station joining their ends, then a
    wake of the rest, with random blocks (diagonal blocks dominant unless singular_block is zeroed) and a
    random dense D."""
    half = (n - 10) // 2
    diagonal = rng.normal(size=(n, 3, 3)) + 4.0 * np.eye(3)
    if singular_block is not None:
        diagonal[singular_block] = 0.0
    rows = [i for i in range(1, n) if i not in (half, 2 * half)] + [2 * half, 2 * half]
    cols = [i - 1 for i in range(1, n) if i not in (half, 2 * half)] + [half - 1, 2 * half - 1]
    rows, cols = np.array(rows), np.array(cols)
    speed = np.zeros((n, 3, n))
    speed[np.arange(n), :, np.arange(n)] = rng.normal(size=(n, 3))
    speed[rows, :, cols] += rng.normal(size=(rows.size, 3))
    return NewtonSystem(diagonal, rng.normal(size=(rows.size, 3, 3)), rows, cols, speed.reshape(3 * n, n),
                        0.1 * rng.normal(size=(n, n)))


@pytest.mark.parametrize("singular_block", [None, 5])
def test_structured_solve_of_a_random_system(singular_block):
    """A random system of the same structure (two branches, a junction, a wake): the solution of
    the dense matrix to 1e-10 relative, also where a diagonal block of L is singular (the boundary
    layer alone singular at a separation point; M itself is not), where the solve falls back to
    the dense one."""
    rng = np.random.default_rng(3)
    system = random_system(rng, 40, singular_block)
    b = rng.normal(size=120)
    reference = np.linalg.solve(system.dense(), b)
    assert np.abs(system.solve(b) - reference).max() < 1e-10 * np.abs(reference).max()
    if singular_block is None:
        z = system.lower_solve(np.eye(120))
        local = system.dense()
        local[:, 2::3] -= system.speed @ system.influence
        assert np.allclose(local @ z, np.eye(120), atol=1e-12)
