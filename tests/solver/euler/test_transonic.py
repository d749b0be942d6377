"""Transonic exits (issue 25): exact answers the Euler solver and its post-processing must give.

- A uniform flow at isentropic exit Mach 1.2 with a subsonic axial component (inlet angle -55 deg,
  axial Mach 0.69) is a steady solution of the channel: both outlets return it to the
  convergence tolerance (residual 8 orders down: 1e-8 on the outputs).
- The mixed-out state of a stream whose axial component is supersonic is the state behind a
  normal shock on that component (Rankine-Hugoniot; the tangential velocity is kept): Mach
  number, pressure ratio and total-pressure ratio to round-off. So the mixed-out loss of a
  shock is its entropy rise, exp(-ds/R) = p02/p01.
- The mean-pressure outlet imposes p2 as the mass-averaged pressure and keeps the pitchwise
  deviation from inside, exactly.
- An outlet whose axial Mach number is supersonic is flagged, and the panel method refuses a
  sonic exit with a message that names the Euler solver.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerSettings, FlowConditions, solve_passage
from solver.euler.bcs import BCS, BoundaryData
from solver.euler.discretisation import ResidualEvaluation
from solver.euler.postprocess import mixed_out
from solver.euler.state import physical_flux
from solver.gas import total_to_static_pressure_ratio
from solver.panel import solve_cascade
from solver.panel.geometry import PanelInputError

GAMMA = 1.4
OUTLETS = ("subsonic_outlet", "mean_pressure_outlet")


def _settings(outlet, **changes):
    return EulerSettings(progress=False, boundary_conditions={"inlet": "subsonic_inlet", "outlet": outlet,
                                                              "blade": "slip_wall"}, **changes)


@pytest.mark.parametrize("outlet", OUTLETS)
def test_uniform_transonic_flow_is_a_solution(outlet):
    mesh = plate_cascade(n_up=4, n_blade=4, n_down=4, ny=4, blade=False, wave=0.1, camber_deg=0.0)
    r = solve_passage(mesh, FlowConditions(inlet_angle_deg=-55.0, exit_mach_is=1.2), _settings(outlet))
    assert r.converged and r.residual_drop > 8.0, r.reason
    assert r.exit_mach == pytest.approx(1.2, abs=1e-8)
    assert r.mixed_out_mach == pytest.approx(1.2, abs=1e-8)
    assert r.exit_flow_angle_deg == pytest.approx(-55.0, abs=1e-6)
    assert abs(r.loss) < 1e-8
    assert abs(r.mass_flow_error) < 1e-10


def _outlet_evaluation(q, n_faces=7, pitch=1.0):
    """A ResidualEvaluation whose outlet (normal +x, faces of equal length) carries the uniform state q."""
    q_b = np.tile(q, (n_faces, 1))
    normal = np.tile([1.0, 0.0], (n_faces, 1))
    flux = physical_flux(q_b, normal, GAMMA) * (pitch / n_faces)
    return ResidualEvaluation(residual=np.zeros((1, 4)), phi=None, boundary={"outlet": (q_b, q_b, flux)})


@pytest.mark.parametrize("normal_mach, tangential_mach", [(1.3, 0.0), (1.6, 0.0), (1.3, 0.8)])
def test_mixed_out_state_of_a_supersonic_axial_stream_is_the_normal_shock(normal_mach, tangential_mach):
    """Rankine-Hugoniot for M1n: M2n^2 = (1 + (g-1)/2 M1n^2)/(g M1n^2 - (g-1)/2),
    p2/p1 = 1 + 2g/(g+1) (M1n^2 - 1), rho2/rho1 = (g+1) M1n^2/((g-1) M1n^2 + 2), v unchanged."""
    g, m1 = GAMMA, normal_mach
    rho1, p1 = 0.6, 0.5
    a1 = np.sqrt(g * p1 / rho1)
    q1 = np.array([rho1, m1 * a1, tangential_mach * a1, p1])
    mixed = mixed_out(_outlet_evaluation(q1), pitch=1.0, gamma=g)
    pressure_ratio = 1.0 + 2.0 * g / (g + 1.0) * (m1**2 - 1.0)
    density_ratio = (g + 1.0) * m1**2 / ((g - 1.0) * m1**2 + 2.0)
    u2, v2 = m1 * a1 / density_ratio, tangential_mach * a1
    a2 = np.sqrt(g * p1 * pressure_ratio / (rho1 * density_ratio))
    assert mixed.p == pytest.approx(p1 * pressure_ratio, rel=1e-12)
    assert mixed.rho == pytest.approx(rho1 * density_ratio, rel=1e-12)
    assert mixed.mach == pytest.approx(np.hypot(u2, v2) / a2, rel=1e-12)
    assert mixed.angle_deg == pytest.approx(np.degrees(np.arctan2(v2, u2)), abs=1e-10)
    p01 = p1 * total_to_static_pressure_ratio(np.hypot(m1, tangential_mach), g)
    entropy_rise = (np.log(pressure_ratio) - g * np.log(density_ratio)) / (g - 1.0)  # ds/cv -> ds/R
    assert mixed.p0 / p01 == pytest.approx(np.exp(-entropy_rise), rel=1e-12)


def test_mean_pressure_outlet_imposes_the_mass_averaged_pressure():
    outlet = BCS.get("mean_pressure_outlet")
    rng = np.random.default_rng(3)
    n = 9
    q_in = np.column_stack([rng.uniform(0.5, 0.7, n), rng.uniform(0.4, 0.6, n), rng.uniform(-0.9, -0.7, n),
                            rng.uniform(0.45, 0.55, n)])
    normal, length = np.tile([1.0, 0.0], (n, 1)), rng.uniform(0.05, 0.15, n)
    data = outlet.face_data(q_in, normal, length, BoundaryData(GAMMA, np.array([1.0, 0.0]), 0.48))
    q_b = outlet(q_in, normal, data)
    mass = q_in[:, 0] * q_in[:, 1] * length
    assert mass @ q_b[:, 3] / mass.sum() == pytest.approx(0.48, abs=1e-15)
    np.testing.assert_allclose(q_b[:, 3] - q_b[:, 3].mean(), q_in[:, 3] - q_in[:, 3].mean(), atol=1e-15)
    uniform = BCS.get("subsonic_outlet")(q_in, normal, dataclasses.replace(data, exit_pressure=q_b[:, 3]))
    np.testing.assert_array_equal(uniform, q_b)  # the same characteristic state, per-face pressure


def test_a_supersonic_axial_outflow_is_flagged():
    mesh = plate_cascade(n_up=4, n_blade=4, n_down=4, ny=4, blade=False, wave=0.1, camber_deg=0.0)
    r = solve_passage(mesh, FlowConditions(inlet_angle_deg=0.0, exit_mach_is=1.2), _settings("subsonic_outlet"))
    assert not r.converged
    assert "axial Mach number is 1.2" in r.reason and "lower exit_mach" in r.reason


@pytest.mark.parametrize("outlet", OUTLETS)
def test_plate_cascade_at_a_transonic_exit_converges_and_conserves_mass(outlet):
    """Plates turning the flow to -55 deg at M2is 1.2 (supersonic exit, shocks from the trailing
    edges): converged by default, mass conserved to 1e-6, the loss positive (shocks) and the
    mixed-out Mach number supersonic with a subsonic axial component."""
    mesh = plate_cascade(n_up=8, n_blade=24, n_down=16, ny=12, cell="triangle", camber_deg=-55.0)
    r = solve_passage(mesh, FlowConditions(inlet_angle_deg=0.0, exit_mach_is=1.2), _settings(outlet))
    assert r.converged, r.reason
    assert abs(r.mass_flow_error) < 1e-6
    assert 0.0 < r.loss < 0.1
    assert 1.1 < r.mixed_out_mach < 1.25
    assert r.mixed_out_mach * np.cos(np.radians(r.mixed_out_angle_deg)) < 1.0


def test_the_panel_method_has_no_answer_at_a_sonic_exit():
    x = np.linspace(0.0, 1.0, 60)
    suction = np.column_stack([x, 0.1 * np.sin(np.pi * x) - 0.5 * x**2])
    pressure = np.column_stack([x, 0.02 * np.sin(np.pi * x) - 0.5 * x**2])
    with pytest.raises(PanelInputError, match=r"exit_mach=1\.1: the panel method has no answer .*\(--solver euler\)"):
        solve_cascade(suction, pressure, inlet_angle=0.0, pitch=0.8, exit_mach=1.1)
