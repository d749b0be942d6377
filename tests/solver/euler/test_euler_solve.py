"""solve_passage on a small cascade of cambered plates: convergence, conservation, flags."""

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerInputError, EulerSettings, EulerFlowConditions, solve_passage
from solver.gas import total_to_static_pressure_ratio, total_to_static_temperature_ratio

CONDITIONS = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)


@pytest.fixture(scope="module")
def plate_results():
    mesh = plate_cascade(n_up=8, n_blade=16, n_down=8, ny=8, cell="triangle", camber_deg=-30.0)
    return {flux: solve_passage(mesh, CONDITIONS, EulerSettings(flux=flux, progress=False))
            for flux in ("roe", "hllc")}


@pytest.mark.parametrize("flux", ["roe", "hllc"])
def test_converges_and_conserves_mass(plate_results, flux):
    """At convergence the inlet and outlet mass flows agree to 1e-6 (the scheme is conservative;
    the difference is the unconverged residual); the plates turn the flow (exit angle between
    the inlet 0 deg and the -30 deg metal angle); the entropy error is small."""
    r = plate_results[flux]
    assert r.converged, r.reason
    assert r.residual_drop > 6.0
    assert abs(r.mass_flow_error) < 1e-6
    assert -30.0 < r.exit_flow_angle_deg < -20.0
    assert abs(r.exit_mach - 0.6) < 0.01
    assert abs(r.loss) < 0.02
    assert r.residual_history[0] == 1.0 and len(r.residual_history) == r.iterations + 1


def test_roe_and_hllc_agree(plate_results):
    """Two consistent second-order fluxes give the same converged flow to discretisation error."""
    a, b = plate_results["roe"], plate_results["hllc"]
    assert abs(a.exit_flow_angle_deg - b.exit_flow_angle_deg) < 0.2
    assert np.abs(a.wall.mach_is - b.wall.mach_is).max() < 0.03


def test_wall_faces_and_entropy(plate_results):
    r = plate_results["roe"]
    assert r.wall.midpoints.shape == (32, 2) and r.wall.nodes.shape == (32, 2)
    assert np.allclose(np.hypot(*r.wall.normals.T), 1.0)
    assert np.allclose(r.wall.p_over_p01, r.wall.p / CONDITIONS.p01)
    assert r.entropy.shape == (r.cells,)
    assert np.abs(r.entropy).max() < 0.05 * CONDITIONS.gas_constant


def test_uniform_flow_postprocessing_is_exact():
    """Uniform flow (no blade): mass flow rho V cos(a) pitch, exit angle = a, M = M2is, loss 0."""
    mesh = plate_cascade(n_up=4, n_blade=4, n_down=4, ny=4, blade=False, wave=0.1)
    c = EulerFlowConditions(inlet_angle_deg=-20.0, exit_mach_is=0.5)
    r = solve_passage(mesh, c, EulerSettings(max_iterations=2, progress=False))
    t = c.T01 / total_to_static_temperature_ratio(0.5)
    rho = c.p01 / total_to_static_pressure_ratio(0.5) / (c.gas_constant * t)
    speed = 0.5 * np.sqrt(c.gamma * c.gas_constant * t)
    expected = rho * speed * np.cos(np.radians(-20.0)) * mesh.pitch
    assert r.mass_flow_in == pytest.approx(expected, rel=1e-12)
    assert r.mass_flow_out == pytest.approx(expected, rel=1e-12)
    assert r.exit_flow_angle_deg == pytest.approx(-20.0, abs=1e-10)
    assert r.mixed_out_angle_deg == pytest.approx(-20.0, abs=1e-10)
    assert r.exit_mach == pytest.approx(0.5, rel=1e-12)
    assert r.mixed_out_mach == pytest.approx(0.5, rel=1e-10)
    assert abs(r.loss) < 1e-10


def test_non_convergence_is_flagged():
    mesh = plate_cascade(n_up=4, n_blade=8, n_down=4, ny=4)
    r = solve_passage(mesh, CONDITIONS, EulerSettings(max_iterations=2, progress=False))
    assert not r.converged
    assert r.reason == "max_iterations = 2 reached"
    assert r.iterations == 2


def test_each_iteration_is_reported_as_data():
    """on_iteration gets (iteration, cap, r / r0) after every residual evaluation: the same numbers
    as the result's residual history."""
    mesh = plate_cascade(n_up=4, n_blade=8, n_down=4, ny=4)
    seen = []
    r = solve_passage(mesh, CONDITIONS, EulerSettings(max_iterations=5, progress=False),
                      lambda *step: seen.append(step))
    assert [i for i, _, _ in seen] == list(range(r.iterations + 1))
    assert all(cap == 5 for _, cap, _ in seen)
    np.testing.assert_allclose([res for _, _, res in seen], r.residual_history, rtol=1e-12)


@pytest.mark.parametrize(
    "field, kwargs, message",
    [
        ("exit_mach_is", {"inlet_angle_deg": 0.0, "exit_mach_is": 1.5}, "exit_mach_is = 1.5"),
        ("p01", {"inlet_angle_deg": 0.0, "exit_mach_is": 0.8, "p01": -1.0}, "p01 = -1.0"),
        ("inlet_angle_deg", {"inlet_angle_deg": 95.0, "exit_mach_is": 0.8}, "inlet_angle_deg = 95.0"),
    ],
)
def test_bad_conditions_raise(field, kwargs, message):
    with pytest.raises(EulerInputError, match=message):
        EulerFlowConditions(**kwargs)


def test_unknown_piece_names_raise():
    mesh = plate_cascade(n_up=2, n_blade=2, n_down=2, ny=3)
    with pytest.raises(EulerInputError, match="time stepper 'rk4' is not known"):
        solve_passage(mesh, CONDITIONS, EulerSettings(stepper="rk4", progress=False))


def test_a_passage_solves_again_on_its_factors_to_the_same_flow(plate_results):
    """solve.Passage: a second solve (here with a transpiration wall) on the first one's pieces
    starts with its LU factors (no factorisation while they serve) and reaches the flow a solve on
    new pieces reaches, to their convergence (8 orders: 1e-8 in the surface Mach number); a
    Passage of other settings is refused."""
    from solver.euler.bcs.transpiration import TranspirationWall
    from solver.euler.solve import Passage, state_from_result

    mesh = plate_cascade(n_up=8, n_blade=16, n_down=8, ny=8, cell="triangle", camber_deg=-30.0)
    settings = EulerSettings(progress=False, cfl_start=1e4)
    passage = Passage(mesh, CONDITIONS, settings)
    start = state_from_result(plate_results["roe"])
    first = solve_passage(mesh, CONDITIONS, settings, initial=start, passage=passage)
    blowing = {"blade": TranspirationWall(np.full(first.wall.midpoints.shape[0], 1e-3))}
    again = solve_passage(mesh, CONDITIONS, settings, initial=start, boundary_conditions=blowing, passage=passage)
    fresh = solve_passage(mesh, CONDITIONS, settings, initial=start, boundary_conditions=blowing)
    assert again.converged and fresh.converged
    assert again.factorisations < fresh.factorisations
    assert np.abs(again.wall.mach_is - fresh.wall.mach_is).max() < 1e-8
    assert abs(again.mass_flow_out - fresh.mass_flow_out) < 1e-8 * fresh.mass_flow_out
    with pytest.raises(ValueError, match="another mesh, flow or settings"):
        solve_passage(mesh, CONDITIONS, EulerSettings(progress=False), passage=passage)
    # tolerance_orders: this solve alone stops at that drop, on the same passage and settings
    loose = solve_passage(mesh, CONDITIONS, settings, initial=start, boundary_conditions=blowing, passage=passage,
                          tolerance_orders=1.0)
    assert loose.converged and loose.reason.startswith("residual dropped")
    assert 1.0 <= loose.residual_drop < settings.tolerance_orders
    assert loose.iterations < again.iterations


def test_a_passage_adopts_other_iteration_controls_but_not_another_discretisation():
    """Passage.adopt: settings that differ only in ITERATION_CONTROLS (a warm solve's CFL start,
    iterations, progress) are taken, and the solves on it then use them; a field its pieces were
    built from (the flux, the stepper's tolerance) is refused, named in the error."""
    from dataclasses import replace

    from solver.euler.solve import ITERATION_CONTROLS, Passage

    mesh = plate_cascade(n_up=4, n_blade=8, n_down=4, ny=4)
    built = EulerSettings(progress=False)
    passage = Passage(mesh, CONDITIONS, built)
    warm = replace(built, cfl_start=1e4, max_iterations=3, limiter_freeze_orders=5.0)
    passage.adopt(warm)
    assert passage.settings == warm
    result = solve_passage(mesh, CONDITIONS, warm, passage=passage)
    assert result.iterations == 3 and not result.converged
    with pytest.raises(ValueError, match="another mesh, flow or settings"):
        solve_passage(mesh, CONDITIONS, built, passage=passage)
    for field, value in (("flux", "hllc"), ("tolerance_orders", 2.0)):
        assert field not in ITERATION_CONTROLS
        with pytest.raises(ValueError, match=f"settings {field} differ"):
            passage.adopt(replace(warm, **{field: value}))
    assert passage.settings == warm


def test_relaxation_caps_the_change_and_keeps_cells_positive():
    """_relaxation: an update that changes one cell's rho and p by -30 % is scaled to the cap
    (0.2 -> 2/3, 0.5 -> none); one that would make the cell negative (dU = -2 U) is scaled by the
    linearised change, cap / 2, exactly (rho and p are then both U's scaled, relative change = cap);
    a non-finite update gets 0."""
    from solver.euler.solve import _relaxation
    from solver.euler.state import to_conservative

    U = to_conservative(np.tile([1.0, 0.5, 0.1, 0.8], (5, 1)), 1.4)
    dU = np.zeros_like(U)
    dU[2] = -0.3 * U[2]
    assert _relaxation(U, dU, 1.4, 0.2) == pytest.approx(2.0 / 3.0, rel=1e-12)
    assert _relaxation(U, dU, 1.4, 0.5) == 1.0
    dU[2] = -2.0 * U[2]
    for cap in (0.2, 0.5):
        scale = _relaxation(U, dU, 1.4, cap)
        assert scale == pytest.approx(cap / 2.0, rel=1e-12)
    dU[3, 1] = np.nan
    assert _relaxation(U, dU, 1.4, 0.5) == 0.0


def test_a_relaxed_step_on_lagged_factors_is_taken_again_on_fresh_ones(monkeypatch):
    """solve._retake_on_fresh_factors, watched on the plates with the cap after the first order
    lowered to 1e-5 (their steps there change cells by less than 0.1 %) so that the steps there
    are relaxed: every backward-Euler step on factors RETAKE_LAG or more steps old relaxed after
    the residual fell START_ORDERS is followed by renew() and a step on the same state that
    factorises (lag 0); no other step is retaken; and some were."""
    import solver.euler.solve as solve_module
    from solver.euler.implicit import BackwardEuler

    monkeypatch.setattr(solve_module, "MAX_RELATIVE_CHANGE", 1e-5)
    events, drops = [], []
    step, renew, relaxation = BackwardEuler.step, BackwardEuler.renew, solve_module._relaxation

    def watched_step(self, U, residual, cfl, residual_function):
        before = self.factorisations
        dU = step(self, U, residual, cfl, residual_function)
        events.append(("step", U, self.lag, self.factorisations > before, drops[-1]))
        return dU

    def watched_renew(self):
        events.append(("renew",))
        renew(self)

    def watched_relaxation(U, dU, gamma, cap):
        scale = relaxation(U, dU, gamma, cap)
        events.append(("relax", scale))
        return scale

    monkeypatch.setattr(BackwardEuler, "step", watched_step)
    monkeypatch.setattr(BackwardEuler, "renew", watched_renew)
    monkeypatch.setattr(solve_module, "_relaxation", watched_relaxation)
    mesh = plate_cascade(n_up=8, n_blade=16, n_down=8, ny=8, cell="triangle", camber_deg=-30.0)
    solve_passage(mesh, CONDITIONS, EulerSettings(stepper="backward_euler", progress=False, max_iterations=15),
                  on_iteration=lambda i, n, r: drops.append(-np.log10(r)))
    retaken = 0
    for k, event in enumerate(events[:-1]):
        if event[0] != "step" or events[k + 1][0] != "relax":
            continue
        _, U, lag, _, drop = event
        due = lag >= solve_module.RETAKE_LAG and events[k + 1][1] < 1.0 and drop >= solve_module.START_ORDERS
        follows = events[k + 2:k + 4]
        if due:
            retaken += 1
            assert follows[0] == ("renew",)
            kind, U_again, lag_again, factorised, _ = follows[1]
            assert kind == "step" and factorised and lag_again == 0 and U_again is U
        else:
            assert not follows or follows[0] != ("renew",)
    assert retaken >= 1
