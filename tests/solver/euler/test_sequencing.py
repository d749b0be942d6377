"""Grid sequencing (``solver/euler/sequencing.py``) and its cell transfer (``transfer.py``): the
transfer reproduces linear fields to round-off (the periodic seam included for fields that are
periodic), and a sequenced solve reaches the direct solve's answer."""

import dataclasses

import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerFlowConditions, EulerSettings, pardiso, solve_passage
from solver.euler.mesh import build_face_mesh
from solver.euler.sequencing import (SEED_CFL_GROWTH, SEED_MAX_ITERATIONS, SEED_TOLERANCE_ORDERS,
                                     seed_settings, solve_sequenced)
from solver.euler.transfer import cell_transfer

PITCH = 0.8


def _pair():
    """(source FaceMesh, target FaceMesh): jittered triangle cascades, the target twice as fine."""
    coarse = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, pitch=PITCH, cell="triangle", jitter=0.3, seed=1)
    fine = plate_cascade(n_up=12, n_blade=24, n_down=12, ny=12, pitch=PITCH, cell="triangle", jitter=0.3, seed=2)
    return build_face_mesh(coarse), build_face_mesh(fine)


def test_a_linear_field_is_reproduced_to_round_off():
    """f = 1 + 2x - 3y at the target centres, exactly (1e-12) wherever the source cell's stencil
    and the chosen image do not cross the periodic seam (where a field that is not periodic has no
    meaning); most targets are such."""
    source, target = _pair()
    transfer = cell_transfer(source, target.centres, PITCH)

    def field(xy):
        return np.stack([1.0 + 2.0 * xy[:, 0] - 3.0 * xy[:, 1], -0.5 * xy[:, 0] + xy[:, 1]], axis=1)

    unshifted_image = np.all(np.abs(target.centres - transfer.offset - source.centres[transfer.source]) < 1e-12, axis=1)
    crossing = np.zeros(source.n_cells, bool)
    crossing[source.stencil_cell[np.any(source.stencil_shift != 0.0, axis=1)]] = True
    inside = unshifted_image & ~crossing[transfer.source]
    assert inside.mean() > 0.6
    error = np.abs(transfer(field(source.centres)) - field(target.centres))[inside]
    assert error.max() < 1e-12


def test_the_periodic_seam_is_no_seam():
    """A field linear in x is periodic: reproduced to round-off at every target, those whose
    nearest source is the image across the seam included (there are some). A smooth periodic
    field, x + sin(2 pi y / pitch), is as accurate at the seam's targets as elsewhere (the
    reconstruction's second-order error, no jump)."""
    source, fine = _pair()
    centres = fine.centres + [0.0, 0.04 * PITCH]  # the passage moved up: its top row lies across the seam
    transfer = cell_transfer(source, centres, PITCH)
    across = np.any(np.abs(centres - transfer.offset - source.centres[transfer.source]) > 1e-12, axis=1)
    assert across.sum() >= 20
    linear = transfer((1.0 + 2.0 * source.centres[:, 0])[:, None])[:, 0]
    assert np.abs(linear - (1.0 + 2.0 * centres[:, 0])).max() < 1e-12

    def wave(xy):
        return xy[:, 0] + np.sin(2.0 * np.pi * xy[:, 1] / PITCH)

    error = np.abs(transfer(wave(source.centres)[:, None])[:, 0] - wave(centres))
    assert error[across].max() < 2.0 * error[~across].max()
    nearest = np.abs(transfer.nearest(wave(source.centres)) - wave(centres))
    assert error.mean() < 0.5 * nearest.mean()  # the gradient term is at work


SUBSONIC = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6)
PLAIN = EulerSettings(limiter="none", progress=False, linear_solver="superlu")
"""The small ladders' flow and settings: no limiter, SuperLU (quick, and the same on every machine)."""


def _plates():
    """(coarse, fine): the small ladders' two flat-plate triangle cascades, the second twice as fine."""
    return (plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle"),
            plate_cascade(n_up=12, n_blade=24, n_down=12, ny=12, cell="triangle"))


def _rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


def test_a_sequenced_solve_is_the_direct_solve():
    """Two plate cascades, coarse then fine (ILU(0)-GMRES on the fine one from CFL 1e4): the
    fine level converges to the direct solve's criterion (10 orders below the residual of the
    guessed start on its mesh) in fewer iterations, and its surface Mach numbers, exit angle and
    mass flow are the direct solve's to 1e-6."""
    coarse, fine = _plates()
    conditions = SUBSONIC
    common = dict(limiter="none", progress=False, tolerance_orders=10, output_tolerance=1e-14)
    direct = solve_passage(fine, conditions, EulerSettings(linear_solver="superlu", **common))
    sequenced = solve_sequenced([coarse, fine], conditions, EulerSettings(linear_solver="ilu0", **common),
                                first_settings=EulerSettings(linear_solver="superlu", **common))
    last = sequenced.result
    assert sequenced.converged and direct.converged, last.reason
    assert last.reason.startswith("residual dropped")
    assert last.iterations < direct.iterations
    assert len(sequenced.levels) == 2 and sequenced.levels[0].cells < last.cells
    assert _rms(last.wall.mach_is, direct.wall.mach_is) < 1e-6
    assert abs(last.exit_flow_angle_deg - direct.exit_flow_angle_deg) < 1e-6
    assert abs(last.mass_flow_in - direct.mass_flow_in) < 1e-6 * direct.mass_flow_in


def test_a_level_after_one_that_did_not_converge_is_solved_directly():
    """A first level stopped after 3 iterations (not converged) starts nothing: the next level is
    the direct solve of its mesh, bit for bit (the same iterations, surface Mach numbers), and the
    answer counts as converged."""
    coarse, fine = _plates()
    conditions, settings = SUBSONIC, PLAIN
    direct = solve_passage(fine, conditions, settings)
    sequenced = solve_sequenced([coarse, fine], conditions, settings,
                                first_settings=EulerSettings(limiter="none", progress=False, linear_solver="superlu",
                                                             max_iterations=3))
    first, last = sequenced.levels
    assert not first.converged and first.iterations == 3 and sequenced.converged
    assert last.converged and last.iterations == direct.iterations
    assert _rms(last.wall.mach_is, direct.wall.mach_is) == 0.0


def test_a_level_whose_transferred_start_does_not_converge_is_solved_directly(monkeypatch):
    """A sequenced level that does not converge from the transferred start (here: its result marked not
    converged) is solved again directly: the level's answer is the direct solve's, bit for bit
    (iterations, surface Mach numbers), and the ladder counts as converged."""
    from solver.euler import sequencing

    coarse, fine = _plates()
    conditions, settings = SUBSONIC, PLAIN
    direct = solve_passage(fine, conditions, settings)
    transferred = []

    def stopping_early(mesh, conditions, settings, **options):
        if options.get("initial") is None:
            return solve_passage(mesh, conditions, settings, **options)
        transferred.append(mesh)
        return dataclasses.replace(solve_passage(mesh, conditions, settings, **options), converged=False)

    monkeypatch.setattr(sequencing, "solve_passage", stopping_early)
    sequenced = solve_sequenced([coarse, fine], conditions, settings)
    first, last = sequenced.levels
    assert transferred == [fine] and first.converged and sequenced.converged
    assert last.converged and last.iterations == direct.iterations
    assert _rms(last.wall.mach_is, direct.wall.mach_is) == 0.0


def test_a_sequenced_levels_cfl_falls_to_the_direct_solves_floor(monkeypatch):
    """A sequenced level starts at SEQUENCED_CFL_START but its CFL number may fall to the direct
    solve's floor, CFL_FLOOR times the settings' cfl_start (0.1), not to CFL_FLOOR times its own
    raised start (100, where the Mark II fit's medium level stayed for 200 iterations): with every
    update of the fine level relaxed to 0.01 (the law cuts the CFL number fivefold a step) the CFL
    numbers of its solve from the transferred start pass below 100 and stop at 0.1 (that solve
    does not converge in 10 iterations; the direct solve that follows is not looked at)."""
    from solver.euler import implicit, solve
    from solver.euler.sequencing import SEQUENCED_CFL_START

    coarse, fine = _plates()
    settings = dataclasses.replace(PLAIN, max_iterations=10)
    cfl = {}  # CFL numbers by stepper (one a solve), in the order of the solves
    step = implicit.NewtonKrylov.step

    def recorded(self, U, residual, number, residual_function):
        cfl.setdefault((self.disc.fm.n_cells, id(self)), []).append(number)
        return step(self, U, residual, number, residual_function)

    relaxation, fine_cells = solve._relaxation, build_face_mesh(fine).n_cells

    def relaxed(U, dU, gamma, cap):
        scale = relaxation(U, dU, gamma, cap)
        return min(0.01, scale) if len(U) == fine_cells else scale

    monkeypatch.setattr(implicit.NewtonKrylov, "step", recorded)
    monkeypatch.setattr(solve, "_relaxation", relaxed)
    ladder = solve_sequenced([coarse, fine], SUBSONIC, settings, first_settings=PLAIN)
    numbers = next(value for (cells, _), value in cfl.items() if cells == fine_cells)  # the transferred start's solve
    assert ladder.levels[0].converged
    floor = solve.CFL_FLOOR * settings.cfl_start
    assert numbers[0] == SEQUENCED_CFL_START
    assert min(numbers) == pytest.approx(floor, rel=1e-12) and floor < solve.CFL_FLOOR * SEQUENCED_CFL_START


def test_the_last_levels_passage_is_handed_back_only_when_asked():
    """keep_passage: the finest level's Passage (its mesh, its LU factors) in SequencedResult.passage,
    on which a solve of that mesh from the answer converges at once on those factors (none made);
    without it None (freed with its factors)."""
    from solver.euler.solve import state_from_result

    coarse, fine = _plates()
    conditions, settings = SUBSONIC, PLAIN
    assert solve_sequenced([coarse, fine], conditions, settings).passage is None
    kept = solve_sequenced([coarse, fine], conditions, settings, keep_passage=True)
    passage = kept.passage
    assert passage is not None and passage.mesh is fine and passage.fm.n_cells == kept.result.cells
    assert passage.stepper is not None and passage.stepper.cfl_factorised is not None
    again = solve_passage(fine, conditions, passage.settings, initial=state_from_result(kept.result),
                          passage=passage, reference_residual=kept.result.residual_history[0])
    assert again.converged and again.factorisations == 0
    assert _rms(again.wall.mach_is, kept.result.wall.mach_is) < 1e-8


def test_a_sequenced_levels_r0_is_evaluated_on_its_solves_threads(monkeypatch):
    """The reference residual r0 of a transferred level runs its kernels on the thread count its
    Passage chose (here forced to 1), not on all of numba's: on a busy machine two threads there
    spun at every barrier (docs/euler.md, task MD)."""
    import numba

    from solver.euler import cores, sequencing

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here: every count is 1")
    counts = []
    measure = sequencing.reference_residual

    def counted(passage, settings):
        counts.append((passage.threads, numba.get_num_threads()))
        return measure(passage, settings)

    monkeypatch.setattr(cores, "threads_since", lambda since: 1)
    monkeypatch.setattr(sequencing, "reference_residual", counted)
    coarse, fine = _plates()
    settings = EulerSettings(limiter="none", progress=False, linear_solver="superlu", tolerance_orders=3)
    ladder = solve_sequenced([coarse, fine], SUBSONIC, settings)
    assert ladder.levels[0].converged and ladder.converged
    assert counts == [(1, 1)]
    assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS  # restored after the block


def test_seed_settings_ask_for_a_start_not_an_answer():
    """The ladder's first level: SEED_TOLERANCE_ORDERS and SEED_MAX_ITERATIONS where the settings
    ask for more, the settings' own where they ask for less, SEED_CFL_GROWTH where they ask for
    less; nothing else changes."""
    seed = seed_settings(EulerSettings(progress=False))
    assert (seed.tolerance_orders, seed.max_iterations) == (SEED_TOLERANCE_ORDERS, SEED_MAX_ITERATIONS)
    assert seed.limiter_freeze_orders == EulerSettings().limiter_freeze_orders > seed.tolerance_orders
    assert seed.tolerance_orders < EulerSettings().tolerance_orders and seed.cfl_start == EulerSettings().cfl_start
    assert seed.cfl_growth == SEED_CFL_GROWTH > EulerSettings().cfl_growth
    loose = seed_settings(EulerSettings(progress=False, tolerance_orders=1.5, max_iterations=20, cfl_growth=5.0))
    assert (loose.tolerance_orders, loose.max_iterations) == (1.5, 20)
    assert loose.cfl_growth == 5.0


def test_no_meshes_is_a_clear_error():
    with pytest.raises(ValueError, match="give at least one mesh"):
        solve_sequenced([], SUBSONIC)


@pytest.fixture(scope="module")
def a2_meshes():
    """A2's ladder start and medium passages as the pipeline builds them."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec
    from bladegen.points import cluster
    from meshing.passage_mesh import build_passage_mesh

    case = load_case("cases/A2")
    section = case_section(case)
    meshes = {}
    for level, points in (("start", 50), ("medium", 200)):
        spec = passage_spec(case, section, {s.name: cluster(s, points) for s in section.surfaces()})
        meshes[level] = build_passage_mesh(spec, level)
    return section, meshes


@pytest.mark.slow
@pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")
def test_sequenced_a2_medium_is_the_direct_solve(a2_meshes):
    """A2 at exit Mach 0.8, default settings, the application's route: the ladder's start (7,274
    cells) to SEED_TOLERANCE_ORDERS, then medium from it. The medium level is the direct medium
    solve to RMS 1e-7 in surface Mach number (measured 1.7e-8: both freeze the limiter past 5
    orders, the direct solve at 5.25, the sequenced level after a Newton step, and both converge to 8 orders;
    issue 25's floor is 1e-6), its exit angle to 1e-6 deg and its mass balance to 1e-8, in fewer
    iterations and one factorisation (made as the Newton phase's, ``NewtonKrylov.measure_from``)."""
    section, meshes = a2_meshes
    conditions = EulerFlowConditions(section.inlet_angle, 0.8, exit_angle_guess_deg=section.exit_angle)
    settings = EulerSettings(progress=False)
    medium = solve_passage(meshes["medium"], conditions, settings)
    sequenced = solve_sequenced([meshes["start"], meshes["medium"]], conditions, settings,
                                first_settings=seed_settings(settings))
    assert sequenced.converged and medium.converged, [r.reason for r in sequenced.levels]
    first, last = sequenced.levels
    assert first.residual_drop >= SEED_TOLERANCE_ORDERS and first.residual_drop < settings.tolerance_orders
    assert _rms(last.wall.mach_is, medium.wall.mach_is) < 1e-7
    assert abs(last.exit_flow_angle_deg - medium.exit_flow_angle_deg) < 1e-6
    assert abs(last.mass_flow_error - medium.mass_flow_error) < 1e-8
    assert last.iterations < medium.iterations and last.factorisations == 1 < medium.factorisations


def test_the_limiter_freezes_late_or_when_the_residual_rises():
    """solve._freeze_limiter, on every path: at the settings' limiter_freeze_orders (5 by
    default), or at a rise of the residual past LIMITER_RISE_ORDERS (3), never before them unless
    the residual has stalled (see the next test)."""
    from solver.euler.solve import LIMITER_RISE_ORDERS, _freeze_limiter

    settings = EulerSettings(progress=False)
    assert settings.limiter_freeze_orders == 5.0 and LIMITER_RISE_ORDERS == 3.0
    falling, rising = [1.0, 0.5], [0.5, 1.0]
    assert not _freeze_limiter(3.5, falling, settings) and not _freeze_limiter(4.9, falling, settings)
    assert _freeze_limiter(3.5, rising, settings)
    assert not _freeze_limiter(2.9, rising, settings)
    assert _freeze_limiter(5.0, falling, settings)
    assert not _freeze_limiter(3.5, [0.5], settings)  # the first residual has nothing to rise from


def test_the_limiter_freezes_when_the_residual_stalls_under_full_steps():
    """solve._stalled: STALL_WINDOW (10) unrelaxed steps over which the residual fell less than
    STALL_ORDERS (0.05 orders) freeze the limiter at any drop (Mark II at exit Mach 1.04 stalled
    at 1.8 orders); relaxed steps among them, a fall of more than 0.05 orders, or fewer steps do not."""
    from solver.euler.solve import STALL_ORDERS, STALL_WINDOW, _freeze_limiter

    settings = EulerSettings(progress=False)
    assert (STALL_WINDOW, STALL_ORDERS) == (10, 0.05)
    flat = [1.0] + [10.0 ** -1.8] * (STALL_WINDOW + 1)  # the drop measured from history[0]
    full, one_relaxed = [1.0] * (len(flat) - 1), [1.0] * (len(flat) - 2) + [0.6]
    assert _freeze_limiter(1.8, flat, settings, full)
    assert not _freeze_limiter(1.8, flat, settings, one_relaxed)
    assert not _freeze_limiter(1.8, flat[-STALL_WINDOW:], settings, full[-STALL_WINDOW + 1:])
    falling = list(10.0 ** -np.linspace(1.0, 1.0 + 1.01 * STALL_ORDERS, STALL_WINDOW + 1))
    assert not _freeze_limiter(1.06, falling, settings, [1.0] * STALL_WINDOW)
    barely = list(10.0 ** -np.linspace(1.0, 1.0 + 0.99 * STALL_ORDERS, STALL_WINDOW + 1))
    assert _freeze_limiter(1.05, barely, settings, [1.0] * STALL_WINDOW)


@pytest.mark.slow
@pytest.mark.skipif(not pardiso.available(), reason="MKL (the fast extra) is not installed")
@pytest.mark.parametrize("exit_mach", [1.1, 1.2])
def test_sequenced_a2_medium_at_a_transonic_exit_converges(a2_meshes, exit_mach):
    """A2 at exit Mach 1.1 and 1.2 (shocks; the limiter frozen at the residual's first rise past 3
    orders), the application's route (start, then medium): the sequenced medium level converges
    in fewer factorisations than the direct solve, to its exit angle within 1e-3 deg and its loss
    within 1e-4 (measured at 1.1 1.1e-5 deg and 1e-7, at 1.2 6.6e-5 deg and 1.1e-6: the frozen
    limiter's path at the shocks; the grid levels coarse, medium, fine differ by 3-4e-3 deg). At 1.2
    the transferred level's factors made with NEWTON_DISSIPATION through its ramp stalled it."""
    section, meshes = a2_meshes
    conditions = EulerFlowConditions(section.inlet_angle, exit_mach, exit_angle_guess_deg=section.exit_angle)
    settings = EulerSettings(progress=False)
    direct = solve_passage(meshes["medium"], conditions, settings)
    sequenced = solve_sequenced([meshes["start"], meshes["medium"]], conditions, settings,
                                first_settings=seed_settings(settings))
    last = sequenced.result
    assert sequenced.converged and last.reason.startswith("residual dropped"), last.reason
    assert last.factorisations < direct.factorisations and last.iterations < direct.iterations
    assert abs(last.exit_flow_angle_deg - direct.exit_flow_angle_deg) < 1e-3
    assert abs(last.loss - direct.loss) < 1e-4


def test_a_start_of_the_wrong_shape_is_a_clear_error():
    mesh = plate_cascade(n_up=6, n_blade=12, n_down=6, ny=6, cell="triangle")
    cells = len(mesh.triangles) + len(mesh.quads)
    with pytest.raises(ValueError, match=rf"initial has shape \(3, 4\); the mesh needs \({cells}, 4\)"):
        solve_passage(mesh, SUBSONIC,
                      EulerSettings(progress=False, linear_solver="superlu"), initial=np.zeros((3, 4)))


# Recorded (2026-12-21, main d3e9aac): the drops -log10(r/r0) of every residual and the relaxation of
# every update, to 2 decimals. The Mark II fit's medium level (`bladegen fit cases/MARKII` on main d3e9aac, 18,817 cells,
# iterations 0-60) cycles: 39 of its first 60 updates relaxed, never 10 full ones in a row, the
# residual at 1.6-2.7 orders for 185 iterations. The file's Mark II coarse (validation/markii.py,
# 9,342 cells, iterations 0-55) walks its shock with relaxed steps at 1.1-1.5 orders, then stalls
# under full steps and freezes by ``_stalled`` at iteration 55.
FIT_MEDIUM_DROPS = [
    0.67, 0.72, 0.8, 0.92, 1.22, 1.57, 1.54, 1.54, 1.58, 1.74, 1.8, 1.91, 1.92, 2.04, 1.85, 1.89, 2.19, 2.17, 2.14,
    2.4, 2.14, 2.27, 2.32, 2.36, 2.14, 2.34, 2.28, 2.21, 2.19, 2.43, 1.96, 1.94, 1.98, 2.31, 2.11, 2.53, 2.28, 2.32,
    2.5, 2.47, 2.15, 2.1, 2.11, 1.6, 1.57, 1.79, 1.9, 1.79, 1.82, 1.84, 2.09, 2.22, 2.08, 2.33, 2.25, 2.38, 2.13,
    2.19, 2.02, 2.3, 2.73]
FIT_MEDIUM_RELAXATIONS = [
    0.09, 0.14, 0.27, 0.64, 1.0, 1.0, 0.92, 1.0, 1.0, 0.96, 0.41, 0.41, 0.32, 0.51, 0.18, 0.77, 0.2, 0.54, 0.66, 1.0,
    0.57, 0.67, 1.0, 0.8, 0.66, 0.73, 0.99, 0.58, 0.74, 1.0, 0.79, 0.81, 1.0, 1.0, 0.36, 0.79, 0.95, 0.85, 1.0, 1.0,
    1.0, 1.0, 0.83, 1.0, 0.34, 1.0, 0.4, 0.28, 0.2, 0.19, 0.34, 0.73, 1.0, 0.85, 0.67, 1.0, 0.85, 0.33, 0.53, 0.36]
MARKII_COARSE_DROPS = [
    0.0, 0.22, 0.52, 0.62, 0.69, 0.77, 0.87, 0.96, 1.05, 0.96, 1.08, 1.05, 1.23, 1.27, 1.33, 1.33, 1.42, 1.44, 1.37,
    1.16, 1.09, 1.32, 1.43, 1.52, 1.31, 1.45, 1.39, 1.34, 1.32, 1.24, 1.16, 1.2, 1.16, 1.1, 1.11, 1.07, 1.28, 1.38,
    1.26, 1.19, 1.32, 1.39, 1.34, 1.18, 1.37, 1.61, 1.38, 1.46, 1.46, 1.53, 1.59, 1.61, 1.6, 1.57, 1.61, 1.63]
MARKII_COARSE_RELAXATIONS = [
    0.67, 1.0, 1.0, 1.0, 0.2, 0.29, 0.4, 0.45, 1.0, 0.53, 1.0, 0.87, 1.0, 0.86, 1.0, 0.69, 0.27, 0.48, 0.64, 0.81,
    0.53, 0.42, 0.53, 0.49, 0.68, 0.52, 0.34, 0.41, 0.5, 0.55, 0.56, 0.66, 0.57, 0.59, 0.81, 0.57, 1.0, 1.0, 1.0, 0.8,
    1.0, 0.73, 0.68, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]


A2_DIRECT_12_DROPS = [
    0.0, 0.15, 0.42, 0.51, 0.57, 0.87, 1.13, 1.43, 1.48, 1.85, 2.19, 2.33, 2.26, 2.19, 2.25, 2.3, 2.35, 2.41, 2.49,
    2.51, 2.69, 2.66, 2.68, 2.7, 2.71, 2.6, 2.6, 2.51, 2.5, 2.42, 2.46, 2.37, 2.28, 2.3, 2.22, 2.26, 2.24, 2.25,
    2.35, 2.35, 2.33, 2.57, 2.88, 3.05, 3.16, 3.17, 3.25, 3.21]
A2_DIRECT_12_RELAXATIONS = [
    0.47, 0.87, 1.0, 1.0, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.47, 0.33, 0.25, 0.24, 0.22, 0.29, 0.15, 0.48,
    0.49, 0.69, 0.53, 0.51, 0.65, 0.6, 0.64, 0.6, 0.61, 0.52, 0.62, 0.62, 0.56, 0.6, 0.55, 0.66, 0.6, 0.61, 0.56,
    1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
"""A2 medium solved directly at exit Mach 1.2 (iterations 0-47, main d3e9aac): its shock walks with every
step relaxed (iterations 13-39) at 2.2-2.7 orders, no new best for 17 steps; the limiter freezes at
the rise past 3 orders (iteration 47)."""


def _first_freeze(drops, relaxations, rule):
    """The first iteration at which ``rule(drop, history, relaxations)`` holds on a recorded solve
    (r0 = 1), None if it never does."""
    history = [10.0 ** -d for d in drops]
    return next((k for k in range(len(drops)) if rule(drops[k], history[:k + 1], relaxations[:k])), None)


def test_the_limiter_freezes_in_a_cycle_of_relaxed_steps():
    """solve._cycling on recorded solves: the Mark II fit's medium cycle, which ``_stalled`` never
    sees (its windows always hold a relaxed step), freezes at iteration 55 (best 2.53 orders at 35,
    none better in the 20 steps since, this one 2.38 within CYCLE_BAND of it); the file's Mark II
    coarse, whose shock walks with relaxed steps and no new best for 22 steps below 2 orders, still
    freezes where ``_stalled`` froze it (iteration 55), not earlier; A2's walking shock at exit Mach
    1.2 (every step relaxed) not before the rise past 3 orders."""
    from solver.euler.solve import CYCLE_BAND, CYCLE_FULL, CYCLE_ORDERS, CYCLE_WINDOW, _cycling, _freeze_limiter, _stalled

    settings = EulerSettings(progress=False)
    assert (CYCLE_WINDOW, CYCLE_ORDERS, CYCLE_BAND, CYCLE_FULL) == (20, 2.0, 0.3, 5)
    freeze = lambda drop, history, relaxations: _freeze_limiter(drop, history, settings, relaxations)
    stalled = lambda drop, history, relaxations: _stalled(history, relaxations)
    cycling = _cycling
    assert _first_freeze(FIT_MEDIUM_DROPS, FIT_MEDIUM_RELAXATIONS, stalled) is None
    assert _first_freeze(FIT_MEDIUM_DROPS, FIT_MEDIUM_RELAXATIONS, freeze) == 55
    assert _first_freeze(MARKII_COARSE_DROPS, MARKII_COARSE_RELAXATIONS, cycling) is None
    assert _first_freeze(MARKII_COARSE_DROPS, MARKII_COARSE_RELAXATIONS, freeze) == 55
    assert _first_freeze(MARKII_COARSE_DROPS, MARKII_COARSE_RELAXATIONS, stalled) == 55
    assert _first_freeze(A2_DIRECT_12_DROPS, A2_DIRECT_12_RELAXATIONS, cycling) is None  # a walking shock
    assert _first_freeze(A2_DIRECT_12_DROPS, A2_DIRECT_12_RELAXATIONS, freeze) == 47


def test_a_cycle_freezes_only_past_two_orders_and_near_its_best():
    """solve._cycling: CYCLE_WINDOW residuals none STALL_ORDERS below the best before them freeze the
    limiter only once that best is CYCLE_ORDERS below r0, at a residual within CYCLE_BAND of it and
    with CYCLE_FULL full steps among the window's updates; a new best by more than STALL_ORDERS
    within the window does not."""
    from solver.euler.solve import CYCLE_BAND, CYCLE_FULL, CYCLE_ORDERS, CYCLE_WINDOW, STALL_ORDERS, _cycling

    def flat(best, last, then=None, full=CYCLE_FULL):
        drops = [best] + [best - 0.5] * (CYCLE_WINDOW - 1) + [then if then is not None else best - 0.5, last]
        relaxations = [0.5] * (len(drops) - 1 - full) + [1.0] * full
        return drops[-1], [10.0 ** -d for d in drops], relaxations

    assert _cycling(*flat(CYCLE_ORDERS, CYCLE_ORDERS - 0.9 * CYCLE_BAND))
    assert not _cycling(*flat(CYCLE_ORDERS - 0.01, CYCLE_ORDERS - 0.01))  # the best short of 2 orders
    assert not _cycling(*flat(CYCLE_ORDERS, CYCLE_ORDERS - 1.1 * CYCLE_BAND))  # too far above the best
    assert not _cycling(*flat(CYCLE_ORDERS, CYCLE_ORDERS - 0.1, CYCLE_ORDERS + 1.1 * STALL_ORDERS))  # a new best
    assert _cycling(*flat(CYCLE_ORDERS, CYCLE_ORDERS - 0.1, CYCLE_ORDERS + 0.9 * STALL_ORDERS))
    assert not _cycling(*flat(CYCLE_ORDERS, CYCLE_ORDERS - 0.1, full=CYCLE_FULL - 1))  # a shock on its way
    few = [CYCLE_ORDERS] + [CYCLE_ORDERS - 0.1] * (CYCLE_WINDOW - 1)
    assert not _cycling(few[-1], [10.0 ** -d for d in few], [1.0] * (CYCLE_WINDOW - 1))  # too few residuals
