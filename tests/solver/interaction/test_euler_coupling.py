"""The Euler solver coupled with the boundary layers (solver.interaction.euler_coupling):
the transpiration wall, the transfer between the Euler wall and the coupled stations, and the
coupled solution of A2 against the coupled panel method at a low exit Mach number."""

import dataclasses
import types

import numpy as np
import pytest

from solver.euler.bcs.transpiration import TranspirationWall
from solver.euler.bcs.wall import slip_wall
from solver.euler.state import physical_flux
from solver.interaction.euler_transfer import face_mass_flux, panel_sources, wall_places
from solver.interaction.influence import source_panels
from solver.interaction.layout import UPPER, WAKE, build_layout, inviscid_stagnation
from solver.interaction.panelling import repanel
from solver.panel.geometry import build_contour


def test_transpiration_wall_carries_the_mass_flux_and_reduces_to_the_slip_wall():
    rng = np.random.default_rng(3)
    q = np.c_[rng.uniform(0.5, 1.0, 6), rng.normal(size=6), rng.normal(size=6), rng.uniform(0.5, 1.0, 6)]
    angle = rng.uniform(0, 2 * np.pi, 6)
    normal = np.c_[np.cos(angle), np.sin(angle)]
    mdot = rng.uniform(-0.01, 0.01, 6)
    flux = physical_flux(TranspirationWall(mdot)(q, normal, None), normal, 1.4)
    np.testing.assert_allclose(flux[:, 0], -mdot, rtol=0, atol=1e-15)      # into the fluid: out of the domain < 0
    np.testing.assert_allclose(TranspirationWall(np.zeros(6))(q, normal, None), slip_wall(q, normal, None), atol=1e-15)
    tiled = TranspirationWall(mdot)(np.tile(q, (4, 1)), np.tile(normal, (4, 1)), None)   # the Jacobian's rows
    np.testing.assert_allclose(physical_flux(tiled, np.tile(normal, (4, 1)), 1.4)[:, 0], -np.tile(mdot, 4), atol=1e-15)
    with pytest.raises(ValueError, match="finite"):
        TranspirationWall(np.array([np.nan]))


def _section():
    """A cambered section (suction above), LE at the origin, a point trailing edge at (1, -0.3)."""
    t = 0.5 * (1 - np.cos(np.linspace(0, np.pi, 61)))
    camber = -0.3 * t + 0.15 * t * (1 - t)
    thick = 0.12 * (1.4845 * np.sqrt(t) - 0.63 * t - 1.758 * t**2 + 1.4215 * t**3 - 0.5075 * t**4)
    thick[-1] = 0.0
    return np.c_[t, camber + thick / 2], np.c_[t, camber - thick / 2]


def test_face_fluxes_inject_each_sides_trailing_edge_mass_defect():
    """The wall faces inject exactly the two trailing-edge m (a telescoping sum, to round-off), blow
    where m grows, and the panel sources of the same m sum to the same total and are the layout's D."""
    suction, pressure = _section()
    contour = build_contour(*repanel(suction, pressure, 41))
    panels = source_panels(contour, 0.0, 1.0, 10)
    layout = build_layout(panels, contour, inviscid_stagnation(panels.gamma, contour))
    mass = 1e-3 * (0.1 + layout.xi) ** 0.8                          # any positive m growing along xi
    # a "mesh" whose blade wall is the section's own points, finer than the contour
    points = np.vstack([suction, pressure[1:-1]])
    n_s = suction.shape[0]
    surface_nodes = {"suction": np.arange(n_s), "pressure": np.r_[0, np.arange(n_s, points.shape[0]), n_s - 1]}
    nodes = np.vstack([np.c_[ids[:-1], ids[1:]] for ids in surface_nodes.values()])
    length = np.hypot(*(points[nodes[:, 1]] - points[nodes[:, 0]]).T)
    faces = types.SimpleNamespace(nodes=nodes, length=length, owner=np.zeros(len(nodes), dtype=int))
    places = wall_places(types.SimpleNamespace(points=points, surface_nodes=surface_nodes), faces, contour)
    flux = face_mass_flux(places, layout, contour, mass)
    lower, upper = layout.trailing_edges
    assert flux @ places.length == pytest.approx(mass[lower] + mass[upper], rel=1e-12)
    assert np.all(flux >= 0.0)                 # m grows away from the stagnation point on both sides: blowing
    sigma = panel_sources(layout, contour, mass)
    assert sigma @ np.abs(np.diff(contour.nodes)) == pytest.approx(mass[lower] + mass[upper], rel=1e-12)
    # the sources of the layout's D: its change of the upper stations' speed equals D m there
    blade = layout.branch != WAKE
    d_gamma = panels.gamma_sigma[:, :sigma.size] @ sigma
    sign = np.where(layout.branch[blade] == UPPER, -1.0, 1.0)
    away = np.ones(blade.sum(), dtype=bool)
    away[list(layout.trailing_edges)] = False                          # extrapolated at a point TE
    wake_part = layout.influence[:, ~blade] @ mass[~blade]
    np.testing.assert_allclose((sign * d_gamma[layout.node[blade]])[away],
                               (layout.influence[blade] @ mass - wake_part[blade])[away], rtol=1e-9, atol=1e-12)


@pytest.fixture(scope="module")
def a2_coarse_low_mach():
    """A2 on the coarse mesh at exit Mach 0.3, Re 8e5, Tu 1 %: the coupled Euler and the coupled
    panel solutions on the same surface points."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec
    from bladegen.points import cluster
    from meshing.passage_mesh import build_passage_mesh
    from solver.boundary_layer import ViscousConditions
    from solver.euler import EulerSettings, EulerFlowConditions, solve_passage
    from solver.interaction import solve_cascade_coupled
    from solver.interaction.euler_coupling import solve_euler_coupled

    from pathlib import Path

    case = load_case(Path(__file__).resolve().parents[3] / "cases" / "A2")
    section = case_section(case)
    points = {s.name: cluster(s, 100) for s in section.surfaces()}
    mesh = build_passage_mesh(passage_spec(case, section, points), "coarse")
    flow = EulerFlowConditions(section.inlet_angle, 0.3, exit_angle_guess_deg=section.exit_angle)
    inviscid = solve_passage(mesh, flow, EulerSettings(progress=False))
    conditions = ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=0.3, pitch=float(mesh.pitch),
                                   exit_angle=inviscid.exit_flow_angle_deg)
    euler = solve_euler_coupled(mesh, flow, conditions, inviscid=inviscid)
    surface = {name: mesh.points[np.asarray(mesh.surface_nodes[name])] for name in ("suction", "pressure")}
    panel = solve_cascade_coupled(surface["suction"], surface["pressure"], section.inlet_angle, float(mesh.pitch),
                                  conditions)
    return euler, panel


@pytest.mark.slow
def test_coupled_euler_converges_and_conserves_mass(a2_coarse_low_mach):
    euler, _ = a2_coarse_low_mach
    assert euler.converged, euler.coupled.message
    assert euler.steps[-1].interface_residual < 1e-3
    assert len(euler.steps) <= 12
    assert euler.euler.converged
    # the outflow is the inflow plus what the blade wall blew in, to the solver's convergence (the
    # converged coupling's last Euler solution polished 2 orders further: 4 in all)
    assert abs(euler.mass_balance_error) < 1e-8
    assert 0.005 < euler.injected_fraction < 0.05
    assert euler.coupled.boundary_layers.methods["interaction"].startswith("euler")


@pytest.mark.slow
def test_the_low_mach_answer_is_mains(a2_coarse_low_mach):
    """The interaction law sets the path, not the answer (solver.interaction.euler_law): A2 at exit
    Mach 0.3 on the coarse mesh gave Y 0.022355 and suction transition x 0.2582 with the panel
    method's D (5 outer steps, interface residual 4.4e-4 V2; measured before the Veldman law), the
    trailing-edge stations' speed then extrapolated from upstream; with the Euler flow's own speed
    there (EulerSampler.panels; the law XFOIL's trailing-edge condition) Y 0.024267, the same
    transition (4 outer steps, 1.0e-4 V2; measured). 0.3 % in Y is a fifth of what an edge-speed
    error of the 1e-3 V2 tolerance moves it (theta ~ ue^-(H+2) through the momentum equation, H 1.4)."""
    euler, _ = a2_coarse_low_mach
    assert euler.coupled.boundary_layers.profile_loss.total_pressure_loss == pytest.approx(0.024267, rel=3e-3)
    assert euler.coupled.boundary_layers.suction.transition_x == pytest.approx(0.2582, abs=0.005)


@pytest.mark.slow
def test_coupled_euler_and_coupled_panel_agree_at_low_mach(a2_coarse_low_mach):
    """Both use the same layers, so what differs is the inviscid speed (Euler on the coarse mesh,
    the panel method with its Karman-Tsien correction). On the coarse mesh (measured) Y is 0.0243
    against 0.0250 (2.9 %; 0.0224 against 0.0214 before both took the trailing-edge deceleration in)
    and the suction transition 0.258 against 0.257: the tolerances, 5 % in Y and 0.03 chord in
    transition (the issue's transition floor), hold that."""
    euler, panel = a2_coarse_low_mach
    assert euler.converged, euler.coupled.message
    assert panel.converged
    ye, yp = euler.coupled.boundary_layers.profile_loss, panel.boundary_layers.profile_loss
    assert ye.total_pressure_loss == pytest.approx(yp.total_pressure_loss, rel=0.05)
    for side in ("suction", "pressure"):
        xe = getattr(euler.coupled.boundary_layers, side).transition_x
        xp = getattr(panel.boundary_layers, side).transition_x
        assert xe == pytest.approx(xp, abs=0.03), side


@pytest.mark.slow
def test_bladegen_run_couples_an_euler_case(a2_coarse_low_mach):
    """The application's path (bladegen run: the viscous stage gets the mesh and the fresh Euler
    solution) couples A2 at exit Mach 0.3 on the coarse mesh, converged, and its loss is the
    library coupling's on the same mesh (the same surface points and flow: 1e-6, round-off of
    the warm starts)."""
    import tomllib
    from pathlib import Path

    from bladegen.app.case import parse_case
    from bladegen.app.run.pipeline import evaluate
    from bladegen.app.viscous.inputs import boundary_layers

    euler, _ = a2_coarse_low_mach
    folder = Path(__file__).resolve().parents[3] / "cases" / "A2"
    with (folder / "case.toml").open("rb") as file:
        data = tomllib.load(file)
    data["flow"]["exit_mach"] = 0.3
    data["viscous"] = {"reynolds": 8e5, "turbulence_intensity": 1.0, "interaction": True}
    case = parse_case(data, "cases/A2/case.toml", folder)
    run = evaluate(case, "euler", "coarse")
    result = boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary,
                             euler=(run.mesh, run.solution.result, run.solution.passage))
    assert result.method == "coupled (euler)"
    assert result.converged, result.coupled.message
    y_app = result.solution.profile_loss.total_pressure_loss
    assert y_app == pytest.approx(euler.coupled.boundary_layers.profile_loss.total_pressure_loss, rel=1e-6)


def _euler_case(name: str, exit_mach: float, keep_passage: bool = False):
    """(mesh, flow, inviscid solution, conditions at Re 8e5, Tu 1 %, the Passage it was solved on if
    ``keep_passage`` else None) of a paper blade on the coarse mesh."""
    from pathlib import Path

    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec
    from bladegen.points import cluster
    from meshing.passage_mesh import build_passage_mesh
    from solver.boundary_layer import ViscousConditions
    from solver.euler import EulerSettings, EulerFlowConditions, solve_sequenced

    case = load_case(Path(__file__).resolve().parents[3] / "cases" / name)
    section = case_section(case)
    mesh = build_passage_mesh(passage_spec(case, section, {s.name: cluster(s, 100) for s in section.surfaces()}),
                              "coarse")
    flow = EulerFlowConditions(section.inlet_angle, exit_mach, exit_angle_guess_deg=section.exit_angle)
    solved = solve_sequenced([mesh], flow, EulerSettings(progress=False), keep_passage=keep_passage)  # a direct solve
    inviscid = solved.result
    conditions = ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=exit_mach, pitch=float(mesh.pitch),
                                   exit_angle=inviscid.exit_flow_angle_deg)
    return mesh, flow, inviscid, conditions, solved.passage


@pytest.mark.slow
def test_a2_at_the_papers_exit_mach_couples_and_converges():
    """A2 at exit Mach 0.8: a supersonic pocket on the suction surface (peak isentropic Mach 1.037
    at x 0.2) ending in a recompression to 0.76 by x 0.31, where the layer turns turbulent. Measured
    on this mesh: 4 outer steps (interface residual 2.3e-2, 6.1e-3, 1.0e-3, 2.5e-4 V2), the first
    Newton solution in 22 iterations; main's coupling did not converge (its start put the shape
    factor of the turbulent stations behind transition on the floor)."""
    from solver.interaction.euler_coupling import solve_euler_coupled

    mesh, flow, inviscid, conditions, passage = _euler_case("A2", 0.8, keep_passage=True)
    assert 1.0 < float(np.max(inviscid.wall.mach_is)) < 1.1
    result = solve_euler_coupled(mesh, flow, conditions, inviscid=inviscid)
    assert result.converged, result.coupled.message
    assert len(result.steps) <= 6 and all(step.newton_converged for step in result.steps)
    assert result.steps[-1].interface_residual < 1e-3 and result.euler.converged
    assert result.steps[0].newton_tolerance == 1e-4          # an early step's layers, to 1e-4 ...
    assert result.steps[-1].newton_tolerance == 1e-6         # ... but the answer's to the settings' tolerance
    assert abs(result.mass_balance_error) < 1e-8
    layers = result.coupled.boundary_layers
    assert 0.22 < layers.suction.transition_x < 0.30        # at the recompression behind the pocket
    assert 0.01 < layers.profile_loss.total_pressure_loss < 0.05
    # on the inviscid solve's Passage and LU factors (the application's route): the same answer to
    # well within what the 1e-3 V2 interface tolerance moves it (~1.5 % in Y: test_the_low_mach_answer_is_mains)
    reused = solve_euler_coupled(mesh, flow, conditions, inviscid=inviscid, passage=passage)
    assert reused.converged, reused.coupled.message
    assert abs(reused.mass_balance_error) < 1e-8
    again = reused.coupled.boundary_layers
    assert again.profile_loss.total_pressure_loss == pytest.approx(layers.profile_loss.total_pressure_loss, rel=1e-3)
    assert again.suction.transition_x == pytest.approx(layers.suction.transition_x, abs=1e-3)
    with pytest.raises(ValueError, match="another mesh or flow"):
        solve_euler_coupled(mesh, dataclasses.replace(flow, exit_mach_is=0.7), conditions, inviscid=inviscid,
                            passage=passage)


@pytest.mark.slow
def test_a1_at_the_papers_exit_mach():
    """A1 at exit Mach 0.8 (peak 0.963) converged with the coupling before the Veldman law too: Y
    0.027597, suction transition x 0.0708 on this mesh (interface residual 8.4e-4 V2; converged to
    6e-6 V2 the answer was Y 0.027571, and at the default tolerance both laws were within 0.1 % of
    it, so 0.3 % holds them), the trailing-edge stations' speed then extrapolated from upstream. With
    the Euler flow's own speed there (EulerSampler.panels): Y 0.030091, transition 0.0709, 3 outer
    steps, 9.1e-4 V2 (measured)."""
    from solver.interaction.euler_coupling import solve_euler_coupled

    mesh, flow, inviscid, conditions, _ = _euler_case("A1", 0.8)
    result = solve_euler_coupled(mesh, flow, conditions, inviscid=inviscid)
    assert result.converged, result.coupled.message
    assert len(result.steps) <= 4
    layers = result.coupled.boundary_layers
    assert layers.profile_loss.total_pressure_loss == pytest.approx(0.030091, rel=3e-3)
    assert layers.suction.transition_x == pytest.approx(0.0709, abs=0.005)


def test_interaction_law_reproduces_every_measured_response_and_keeps_the_wake_columns():
    """InteractionLaw (solver.interaction.euler_law) against a synthetic linear Euler response
    gamma = g0 + E sigma, wake = w0 + F sigma: before any change G is the panel influence over
    beta = 0.6 (exit Mach 0.8); after q changes, G S = Y to round-off, G is G0 across the span of S,
    and the wake-source columns are the panel method's throughout; the same for the point trailing
    edge's row, whose measured speed is (gamma_0 - gamma_n)/2."""
    from solver.interaction.euler_law import InteractionLaw

    suction, pressure = _section()
    contour = build_contour(*repanel(suction, pressure, 41))
    base = source_panels(contour, 0.0, 1.0, 10)
    n = contour.nodes.size - 1
    law = InteractionLaw(base, 0.8)
    rng = np.random.default_rng(5)
    big_e = rng.normal(size=(n + 1, n))
    big_f = rng.normal(size=(base.wake.size - 1, n)) + 1j * rng.normal(size=(base.wake.size - 1, n))
    g0, w0 = rng.normal(size=n + 1), rng.normal(size=base.wake.size - 1) + 0j
    sigmas = [np.zeros(n)] + [rng.normal(size=n) for _ in range(3)]
    law.record(sigmas[0], g0, w0)
    np.testing.assert_allclose(law.base().gamma_sigma[:, :n], base.gamma_sigma[:, :n] / 0.6, rtol=1e-14)
    assert base.trailing_edge is not None                  # a point trailing edge: its speed's row too
    np.testing.assert_allclose(law.base().trailing_edge.speed_sigma[:n], base.trailing_edge.speed_sigma[:n] / 0.6,
                               rtol=1e-14)
    for sigma in sigmas[1:]:
        law.record(sigma, g0 + big_e @ sigma, w0 + big_f @ sigma)
    g = law.base().gamma_sigma[:, :n]
    w = law.base().wake_sigma[:, :n]
    steps = np.diff(np.stack(sigmas, axis=1), axis=1)
    np.testing.assert_allclose(g @ steps, big_e @ steps, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(w @ steps, big_f @ steps, rtol=1e-10, atol=1e-10)
    te = law.base().trailing_edge.speed_sigma
    np.testing.assert_allclose(te[:n] @ steps, 0.5 * (big_e[0] - big_e[-1]) @ steps, rtol=1e-10, atol=1e-10)
    np.testing.assert_array_equal(te[n:], base.trailing_edge.speed_sigma[n:])
    across = rng.normal(size=n)
    across -= steps @ np.linalg.lstsq(steps, across, rcond=None)[0]      # orthogonal to every change
    np.testing.assert_allclose(g @ across, base.gamma_sigma[:, :n] @ across / 0.6, rtol=1e-9, atol=1e-12)
    assert te[:n] @ across == pytest.approx(base.trailing_edge.speed_sigma[:n] @ across / 0.6, rel=1e-9, abs=1e-12)
    np.testing.assert_array_equal(law.base().gamma_sigma[:, n:], base.gamma_sigma[:, n:])
    np.testing.assert_array_equal(law.base().wake_sigma[:, n:], base.wake_sigma[:, n:])


def test_warm_solves_stop_a_tenth_of_the_tolerance_below_the_last_interface_residual():
    """warm_orders (solver.interaction.euler_coupling): 2 orders on the first step and while the interface
    residual r is 10 x the tolerance or more, then log10(10 r / tolerance), never fewer than 1."""
    from solver.interaction.euler_coupling import OuterStep, warm_orders

    def after(residual):
        return [OuterStep(5, True, 7, True, residual, 0.01, 1e-6)]

    assert warm_orders([], 1e-3) == 2.0
    assert warm_orders(after(5e-2), 1e-3) == 2.0
    assert warm_orders(after(1.86e-3), 1e-3) == pytest.approx(np.log10(18.6), rel=1e-12)
    assert warm_orders(after(2e-4), 1e-3) == 1.0


def test_interaction_law_rows_are_prandtl_glauert_about_each_nodes_mach():
    """InteractionLaw(node_mach=...): each contour node's blade-source row of G0 is the panel
    influence over beta_n = sqrt(1 - M_n^2) (at least BETA_MIN) instead of the exit's beta; at the
    exit Mach number everywhere it is the law without node_mach; the wake rows, the point trailing
    edge's row and the wake-source columns are the exit's."""
    from solver.interaction.euler_law import BETA_MIN, InteractionLaw

    suction, pressure = _section()
    contour = build_contour(*repanel(suction, pressure, 41))
    base = source_panels(contour, 0.0, 1.0, 10)
    n = contour.nodes.size - 1
    mach = np.linspace(0.2, 1.1, n + 1)
    law = InteractionLaw(base, 0.8, mach).base()
    beta_n = np.maximum(np.sqrt(np.maximum(1.0 - mach**2, 0.0)), BETA_MIN)
    np.testing.assert_allclose(law.gamma_sigma[:, :n], base.gamma_sigma[:, :n] / beta_n[:, None], rtol=1e-14)
    assert beta_n[-1] == BETA_MIN                            # supersonic nodes take the floor
    np.testing.assert_allclose(law.wake_sigma[:, :n], base.wake_sigma[:, :n] / 0.6, rtol=1e-14)
    np.testing.assert_allclose(law.trailing_edge.speed_sigma[:n], base.trailing_edge.speed_sigma[:n] / 0.6, rtol=1e-14)
    np.testing.assert_array_equal(law.gamma_sigma[:, n:], base.gamma_sigma[:, n:])
    np.testing.assert_allclose(InteractionLaw(base, 0.8, np.full(n + 1, 0.8)).base().gamma_sigma,
                               InteractionLaw(base, 0.8).base().gamma_sigma, rtol=1e-14)


def test_node_mach_inverts_the_isentropic_edge_speed():
    """EulerSampler.node_mach of gamma = -V2 ue/u2 (either sign) is the Mach number whose isentropic
    speed ue/u2 (EdgeGas.velocity_from_mach) gave it."""
    from solver.boundary_layer import ViscousConditions
    from solver.boundary_layer.edge import EdgeGas
    from solver.interaction.euler_coupling import EulerSampler

    gas = EdgeGas(ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=0.8, pitch=1.0, exit_angle=-60.0))
    mach = np.array([0.0, 0.3, 0.8, 1.05, 1.3])
    gamma = 1.7 * gas.velocity_from_mach(mach) * np.array([-1.0, 1.0, -1.0, 1.0, -1.0])
    sampler = types.SimpleNamespace(gas=gas, v2=1.7)
    np.testing.assert_allclose(EulerSampler.node_mach(sampler, gamma), mach, rtol=1e-13, atol=1e-15)


def test_a_step_predicted_to_be_the_last_solves_the_full_orders():
    """warm_orders after two steps: WARM_ORDERS when r_k^2 / r_k-1 is below the tolerance (the next
    step is predicted to end the coupling), otherwise the rule of one step."""
    from solver.interaction.euler_coupling import WARM_ORDERS, OuterStep, warm_orders

    def after(*residuals):
        return [OuterStep(5, True, 7, True, r, 0.01, 1e-6) for r in residuals]

    assert warm_orders(after(1.83e-2, 3.05e-3), 1e-3) == WARM_ORDERS         # 5.1e-4 predicted
    assert warm_orders(after(5e-3, 4e-3), 1e-3) == pytest.approx(np.log10(40.0), rel=1e-12)   # 3.2e-3 predicted
    assert warm_orders(after(3.05e-3), 1e-3) == pytest.approx(np.log10(30.5), rel=1e-12)
