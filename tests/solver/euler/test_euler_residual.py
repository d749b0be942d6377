"""Uniform flow through skewed periodic channels, and the sparse Jacobian against finite
differences of the first-order residual."""

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerSettings, EulerFlowConditions, solve_passage
from solver.euler.bcs import BoundaryData
from solver.euler.discretisation import Discretisation
from solver.euler.jacobian import JacobianAssembler
from solver.euler.mesh import build_face_mesh
from solver.euler.state import to_conservative
from solver.gas import total_to_static_pressure_ratio, total_to_static_temperature_ratio

GAMMA = 1.4


def _uniform(mach, angle_deg):
    t = 1.0 / total_to_static_temperature_ratio(mach, GAMMA)
    p = 1.0 / total_to_static_pressure_ratio(mach, GAMMA)
    speed = mach * np.sqrt(GAMMA * t)
    a = np.radians(angle_deg)
    return np.array([p / t, speed * np.cos(a), speed * np.sin(a), p])


@pytest.mark.parametrize("cell", ["quad", "triangle"])
def test_uniform_flow_stays_uniform(cell):
    """Uniform flow at M = M2is and the inlet angle satisfies every boundary condition: the
    residual vanishes to round-off, and the solver keeps the flow uniform (1e-12 relative)."""
    mesh = plate_cascade(n_up=6, n_blade=6, n_down=6, ny=6, cell=cell, blade=False, wave=0.15,
                         jitter=0.4)
    conditions = EulerFlowConditions(inlet_angle_deg=25.0, exit_mach_is=0.6)
    fm = build_face_mesh(mesh)
    q = _uniform(0.6, 25.0)
    data = BoundaryData(GAMMA, np.array([np.cos(np.radians(25.0)), np.sin(np.radians(25.0))]), q[3])
    disc = Discretisation(fm, EulerSettings(), data)
    U = to_conservative(np.tile(q, (fm.n_cells, 1)), GAMMA)
    for second_order in (False, True):
        assert np.abs(disc.evaluate(U, second_order).residual).max() < 1e-14
    result = solve_passage(mesh, conditions, EulerSettings(max_iterations=3, progress=False))
    scale = conditions.p01 / (conditions.gas_constant * conditions.T01)
    assert np.abs(result.rho / scale - q[0]).max() < 1e-12
    assert np.abs(result.v / result.u - np.tan(np.radians(25.0))).max() < 1e-12
    assert np.abs(result.p / conditions.p01 - q[3]).max() < 1e-12


@pytest.mark.parametrize("flux", ["roe", "hllc"])
def test_jacobian_matches_finite_differences(flux):
    """J = dR1/dU assembled from face blocks equals central differences of the whole first-order
    residual (step 1e-6: truncation ~1e-12, round-off ~1e-10; tolerance 1e-7 of max |J|)."""
    fm = build_face_mesh(plate_cascade(n_up=3, n_blade=4, n_down=3, ny=3, cell="triangle",
                                       wave=0.1, jitter=0.3))
    disc = Discretisation(fm, EulerSettings(flux=flux), BoundaryData(GAMMA, np.array([1.0, 0.0]), 0.7))
    c = fm.centres
    rng = np.random.default_rng(1)
    q = np.stack([0.9 + 0.1 * np.sin(c[:, 0]), 0.5 + 0.1 * rng.random(len(c)),
                  0.1 * np.cos(3 * c[:, 0]), 0.75 + 0.05 * rng.random(len(c))], axis=1)
    U = to_conservative(q, GAMMA)
    diagonal = rng.random(fm.n_cells)
    J = JacobianAssembler(disc).matrix(U, diagonal).toarray() - np.kron(np.diag(diagonal), np.eye(4))
    h = 1e-6
    columns = []
    for k in range(U.size):  # one column per unknown (small test mesh)
        step = np.zeros(U.size)
        step[k] = h
        up = disc.evaluate(U + step.reshape(U.shape), False).residual
        down = disc.evaluate(U - step.reshape(U.shape), False).residual
        columns.append(((up - down) / (2 * h)).ravel())
    assert np.abs(J - np.array(columns).T).max() < 1e-7 * np.abs(J).max()


def test_jacobian_dissipation_scales_only_the_upwind_part():
    """J(sigma) = sigma J(1) + (1 - sigma) J(0): the flux differentiated is sigma F + (1 - sigma)
    times the central flux, so the blocks are linear in sigma (to the forward differences'
    round-off, ~1e-8 relative; tolerance 1e-6 of max |J|), and sigma < 1 does change them."""
    fm = build_face_mesh(plate_cascade(n_up=3, n_blade=4, n_down=3, ny=3, cell="triangle", wave=0.1, jitter=0.3))
    disc = Discretisation(fm, EulerSettings(), BoundaryData(GAMMA, np.array([1.0, 0.0]), 0.7))
    c = fm.centres
    q = np.stack([0.9 + 0.1 * np.sin(c[:, 0]), 0.5 + 0.05 * np.cos(c[:, 1]), 0.1 * np.cos(3 * c[:, 0]),
                  0.75 + 0.02 * np.sin(2 * c[:, 1])], axis=1)
    U = to_conservative(q, GAMMA)
    diagonal = np.ones(fm.n_cells)
    assembler = JacobianAssembler(disc)
    full, central, scaled = (assembler.matrix(U, diagonal, sigma).toarray() for sigma in (1.0, 0.0, 0.75))
    scale = np.abs(full).max()
    assert np.abs(scaled - (0.75 * full + 0.25 * central)).max() < 1e-6 * scale
    assert np.abs(scaled - full).max() > 1e-3 * scale
