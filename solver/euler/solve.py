"""Entry point: ``solve_passage(mesh, conditions, settings) -> EulerResult``.

Steady 2D Euler flow in a periodic blade passage by implicit pseudo-time stepping with switched
evolution relaxation: CFL_n = CFL_{n-1} cfl_growth min(1, r_{n-1}/r_n) omega_{n-1} (clipped to
[CFL_FLOOR cfl_start, cfl_max], or to the solve's ``cfl_floor`` from below), r the L2 norm of the
density residual R_rho/V and omega the relaxation of the last update (it keeps rho and p changes
below a cap, see MAX_RELATIVE_CHANGE): the CFL number grows geometrically while the residual falls
and is cut when it rises or steps are relaxed; a relaxed step on LU factors two or more steps old is
taken again on fresh ones (see ``_retake_on_fresh_factors``). Converged when r/r0 <=
10^-tolerance_orders, or when mass flows, exit angle and surface Mach numbers all change by less
than ``output_tolerance`` for ``output_window`` consecutive iterations. Otherwise the result has
converged=False and a reason; so has a solution whose mass-averaged axial Mach number at the outlet
is not below ``solver.gas.AXIAL_MACH_MAX`` (the outlet pressure is then not a condition the flow
takes). Internally non-dimensional (see ``state.py``); results are SI with a 1 m axial chord.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, fields, replace

import numpy as np
from tqdm import tqdm

from solver.gas import AXIAL_MACH_MAX, isentropic_mach, total_to_static_pressure_ratio

from . import cores, postprocess
from .bcs import BoundaryData
from .conditions import EulerSettings, EulerFlowConditions
from .discretisation import Discretisation
from .implicit import STEPPERS
from .initial import guessed_state
from .jacobian import JacobianAssembler
from .mesh import build_face_mesh
from .state import to_conservative, to_primitive

MAX_RELATIVE_CHANGE = 0.5
"""Largest relative change of rho or p in any cell per step once the residual has fallen
START_ORDERS (the update is scaled to keep it); START_RELATIVE_CHANGE before. A captured shock
that travels changes the cells it sweeps by its jump (pressure ratios 1.5-2 behind A2's trailing
edge at exit Mach 1.1): with 0.2 throughout, every step there was halved, the CFL number could not
grow (its law multiplies by the relaxation) and the factors were renewed every step while the
shock walked to its place, about a cell an iteration (A2 medium, exit Mach 1.1: 89 iterations, 69
factorisations; 0.5 after 1 order and the positive scaling of ``_relaxation``: 50 and 29). A halving
of p or rho in one step is as far as it is safe to go (1.0 from the first step, without the
positive scaling: 55 iterations against 51 for 0.5)."""
START_RELATIVE_CHANGE = 0.2
"""The cap while the residual has fallen less than START_ORDERS: the first steps from the guessed
start need it (0.5 from the first step: B2 coarse at exit Mach 0.8, 32 iterations and 12
factorisations against 22 and 6, the CFL ramp overshooting; A2 medium at 0.8 with 0.5 from the
first step: 18 iterations, 7 factorisations, surface Mach 1.1e-6 RMS from before; with 0.2 first
as now: 21 and 6 as before, 1.9e-7)."""
START_ORDERS = 1.0
RETAKE_LAG = 2
"""A relaxed step is retaken on fresh factors when its own were made this many steps before it or
more (see ``_retake_on_fresh_factors``). With 1 (every relaxed step on older factors) A2 medium at
exit Mach 1.0 / 1.1 / 1.2 took 31 / 43 / 46 iterations instead of 39 / 49 / 48, but B2 medium at
0.8 took 32 iterations and 16 factorisations instead of 29 and 12 and its surface Mach numbers
moved 1.8e-6 RMS (the frozen limiter's path); with 2, 29 and 11, 8.9e-7 RMS. A2 at 0.8 on the
coarse, medium and fine levels and B1 medium never relax a step on old factors after the first
order (with 1 or 2) and keep their path to the bit."""
RELAXATION_HALVINGS = 10  # of a linearised scale that still leaves a cell non-positive
CFL_FLOOR = 0.01
"""The CFL number never falls below this fraction of cfl_start (unless the solve is given its own
floor, ``solve_passage(cfl_floor=...)``: a sequenced level starts at a raised cfl_start but keeps the
direct solve's floor, see solver.euler.sequencing)."""


def _retake_on_fresh_factors(relax, drop, stepper) -> bool:
    """Whether to take the step again on renewed factors: once the residual has fallen
    START_ORDERS, a backward-Euler step on factors made RETAKE_LAG or more steps before it whose
    update had to be relaxed (it would change rho or p somewhere by more than the cap) is taken
    again on factors made at its state and CFL number (``stepper.renew()``; the iteration counts
    once, both factorisations and solves count). Why: on A2's finer level at exit Mach 0.8 (84,624
    cells) the step at CFL 8,970 on factors made three steps earlier at CFL 1,120 changed cells
    0.01 chord ahead of the leading edge by 51 %; the residual rose 2.8-fold and the disturbance
    there grew (changes of 90-2,800 % a step, Mach 1.6 in one cell at iteration 22) while the
    relaxed steps (0.04-0.55) held the CFL number at 2,000-9,000 for ten steps: 45 iterations, 19
    factorisations; with the step retaken, 22 and 7. Fresh factors whose step still needs relaxing
    are kept (nothing better is at hand)."""
    return relax < 1.0 and drop >= START_ORDERS and stepper.lag is not None and stepper.lag >= RETAKE_LAG


LIMITER_RISE_ORDERS = 3.0
"""Past this drop a rise of the residual freezes the limiter before ``limiter_freeze_orders``
(see ``_freeze_limiter``)."""
STALL_WINDOW = 10
STALL_ORDERS = 0.05
"""The limiter is frozen when the residual has fallen less than STALL_ORDERS over the last
STALL_WINDOW steps, all of them unrelaxed (see ``_freeze_limiter``). Mark II at exit Mach 1.04,
default settings: coarse 73 iterations, 37 factorisations, 8.3 orders; medium (direct) 97, 59,
8.4. A window of 5 froze coarse at 1.2 orders, in the CFL ramp (iteration 50: 57 iterations; the
surface Mach number 1.8e-3 RMS from the window of 10, max 0.015 at the shock); 12 moved it 1.3e-4
RMS from 10. A2 medium at exit Mach 0.8, 1.0, 1.1 and 1.2 never stalls (the same bits as before
the rule), nor do the coarse robustness runs (the same iterations, factorisations and drops)."""


def _stalled(history, relaxations) -> bool:
    """Whether the residual has stalled under full steps: the last STALL_WINDOW updates were all
    unrelaxed and r_n > 10^-STALL_ORDERS r_(n-STALL_WINDOW). Steps that are relaxed (a shock still
    walking to its place, A2 at exit Mach 1.1) never count: the state is still moving there."""
    if len(history) <= STALL_WINDOW or len(relaxations) < STALL_WINDOW:
        return False
    full = all(r == 1.0 for r in relaxations[-STALL_WINDOW:])
    return full and history[-1] > 10.0 ** -STALL_ORDERS * history[-1 - STALL_WINDOW]


CYCLE_WINDOW = 20
CYCLE_ORDERS = 2.0
CYCLE_BAND = 0.3
CYCLE_FULL = 5
"""The limiter is also frozen in a limit cycle whose relaxed steps hide it from ``_stalled``: once the
best residual so far is CYCLE_ORDERS below r0, the last CYCLE_WINDOW residuals, relaxed steps or
not, hold none 10^-STALL_ORDERS below the best before them, this one is within CYCLE_BAND orders of
that best, and CYCLE_FULL or more of the last CYCLE_WINDOW updates were full (see ``_cycling``). The Mark II fit of task MC (`bladegen fit cases/MARKII` on main d3e9aac, exit
Mach 1.04), medium: from iteration 15 the residual wandered between 1.6 and 2.7 orders for 185
iterations, 125 of its 199 steps relaxed (0.03-1), never more than 6 full steps in a row, so
``_stalled`` never saw a clean window; the limiter switched by more than 0.1 in 0-100 cells a
step (median 6, 95 % of them at x/b_x >= 0.9, the blunt base and the closure) and by more than
1e-3 in 330-870, and a cell at x/b_x 0.95-1.0 capped every relaxed step. Frozen by this rule at
iteration 55 (2.38 orders, best 2.53 at iteration 35) it converged: 71 iterations, 8.4 orders (its
fine level, frozen at 2.33 orders, did not until the Newton steps could begin after a freeze,
implicit.FROZEN_NEWTON_ORDERS: docs/euler.md, "The fit converges on fine"). Why these values
(checked on the recorded histories of the runs below): below 2 orders a shock still walks to its
place with relaxed steps and no new best for 22-30 steps (the file's Mark II coarse, iterations
23-45 at 1.1-1.5 orders; its medium ladder's start, 9-39), and with CYCLE_ORDERS 1.5 the rule
froze the file's Mark II earlier than ``_stalled`` does (coarse at iteration 44, medium at 27;
with 1.7 or 2.0, never). Windows of 10 / 15 / 20 / 25 / 30 / 40 steps froze the fit's medium at
iteration 29 / 53 / 55 / 85 / 97 / 101: 20, twice STALL_WINDOW, is not picked over 15 by any run
measured. The band keeps the freeze off the cycle's peaks: the fit on coarse froze at iteration
74 without it (1.05 orders, best 2.16) and took 180 iterations; with
0.3 at 87 (1.91 orders): 97 iterations, against 133 on the code before, where ``_stalled`` froze
it at iteration 121 (1.51 orders; surface Mach 3.1e-4 RMS, 3.2e-3 at most, from that answer).
The full steps tell a cycle from a shock on its way, which relaxes every step: A2 medium solved
directly at exit Mach 1.1 / 1.2 relaxed 28 / 27 steps in a row (iterations 13-40, 0.12-0.89) at
2.2-2.9 orders with no new best for 20 / 17 steps, and without CYCLE_FULL the rule froze the 1.2
solve at iteration 41 (its exit angle 0.0022 deg from the sequenced solve's, against 1e-3 allowed,
tests/solver/euler/test_sequencing.py); its windows held 2-3 full steps, the fit's cycles 6 or more
where they froze. A2 medium at exit Mach 0.8-1.2 (sequenced and, at 1.1 and 1.2, direct), A1 and
B1 at 0.8, the file's Mark II coarse and medium and the fit of before task MC on medium never
cycle: the same bits as before the rule."""


def _cycling(drop, history, relaxations) -> bool:
    """Whether the residual cycles: its best so far is CYCLE_ORDERS or more below r0 (``drop``: this
    residual's drop), the last CYCLE_WINDOW residuals hold none 10^-STALL_ORDERS below the best
    before them, this one is within CYCLE_BAND orders of that best, and CYCLE_FULL or more of the
    last CYCLE_WINDOW updates (``relaxations``) were full. Relaxed steps count in the window: in a
    cycle they are part of it, mixed with full ones; a shock on its way relaxes every step."""
    if len(history) <= CYCLE_WINDOW or sum(r == 1.0 for r in relaxations[-CYCLE_WINDOW:]) < CYCLE_FULL:
        return False
    before, window = min(history[:-CYCLE_WINDOW]), min(history[-CYCLE_WINDOW:])
    best_drop = drop + np.log10(history[-1] / min(before, window))
    return (best_drop >= CYCLE_ORDERS and window > 10.0 ** -STALL_ORDERS * before
            and drop >= best_drop - CYCLE_BAND)


def _freeze_limiter(drop, history, settings, relaxations=()) -> bool:
    """Whether to freeze the limiter now: once the drop reaches ``settings.limiter_freeze_orders``,
    once the residual rose at a drop of LIMITER_RISE_ORDERS or more (with shocks an unfrozen
    limiter stalls the residual at 3-4 orders: A2 medium at exit Mach 1.1 from the coarse solution
    stayed there for 120 iterations), or once it has stalled under full steps (``_stalled``;
    ``relaxations``: the relaxation of every update so far). The last is the Mark II vane at exit
    Mach 1.04 (validation/markii.py, coarse): from iteration 60 the Newton steps at CFL 1e6-1e8
    were full and the residual stayed at 1.78-1.81 orders for 140 iterations while the limiter
    switched in 90-190 cells a step (behind the closure's tip and at the suction shock), a limit
    cycle of the discrete problem, not of the solver: frozen there (iteration 65, 1.78 orders) it
    converged 8.5 orders in 67 iterations; frozen at 1.5 orders, while the shock was still
    walking, it did not (1.2 orders after 120). A cycle whose steps are relaxed too freezes it
    by ``_cycling`` (the Mark II fit of task MC on medium). The same rule on every path (a direct
    solve, a sequenced level): the frozen limiter fixes the discrete solution, so it is frozen where the
    state no longer moves it (see ``EulerSettings.limiter_freeze_orders``)."""
    rose = len(history) > 1 and history[-1] > history[-2]
    return (drop >= settings.limiter_freeze_orders or (rose and drop >= LIMITER_RISE_ORDERS)
            or _stalled(history, relaxations) or _cycling(drop, history, relaxations))


@dataclass(frozen=True)
class EulerResult:
    """Solution and derived quantities (SI units, per metre span, axial chord 1 m)."""

    converged: bool
    reason: str
    iterations: int
    residual_history: np.ndarray
    """Density residual L2 norm over its first value (or the solve's ``reference_residual``), one
    entry per residual evaluation."""
    residual_drop: float
    """-log10 of the last normalised residual [orders]."""
    wall_s: float
    cells: int
    cell_centres: np.ndarray
    cell_areas: np.ndarray
    """Cell areas [m^2] (axial chord 1 m)."""
    rho: np.ndarray
    u: np.ndarray
    v: np.ndarray
    p: np.ndarray
    wall: postprocess.WallFaces
    mass_flow_in: float
    """Mass flow into one passage [kg/(s m)]."""
    mass_flow_out: float
    mass_flow_error: float
    """(out - in) / in [-]."""
    exit_flow_angle_deg: float
    """Mass-averaged atan2(v, u) over the outlet faces [deg]."""
    exit_mach: float
    """Mass-averaged Mach number |V|/a over the outlet faces [-]."""
    mixed_out_mach: float
    mixed_out_angle_deg: float
    loss: float
    """Mixed-out total-pressure loss (p01 - p02_mixed)/(p01 - p2), p2 the imposed exit pressure;
    for inviscid shock-free flow, the numerical entropy error; with shocks it includes their loss [-]."""
    entropy: np.ndarray
    """s - s_inlet per cell [J/(kg K)]."""
    conditions: EulerFlowConditions
    factorisations: int
    linear_solves: int
    threads: int
    """Threads of the factorisations and kernels (``cores.py``; the answer's bits do not depend on it)."""


def _outputs(fm, evaluation, gamma):
    """Monitored outputs: mass flows, exit angle [rad], surface Mach numbers (one vector)."""
    m_in, m_out = postprocess.mass_flows(evaluation)
    angle, _ = postprocess.exit_averages(evaluation, gamma)
    wall_p = evaluation.boundary["blade"][1][:, 3]
    return np.concatenate([[m_in, m_out, np.radians(angle)], isentropic_mach(wall_p, gamma)])


def _relaxation(U, dU, gamma, cap=MAX_RELATIVE_CHANGE):
    """Scale in [0, 1] keeping the relative change of rho and p in every cell below ``cap``.

    Where the full update leaves a cell with rho or p <= 0, the scale comes from the changes
    linearised about U, d rho = dU_0, dp = (gamma - 1)(dU_3 - u dU_1 - v dU_2 + |V|^2 dU_0 / 2),
    halved until every cell stays positive (p is concave in U along the update, so its linearisation
    overestimates it). Such a step used to be rejected outright (scale 0), which cost its
    factorisation and cut the CFL number five-fold (A2 medium at exit Mach 1.1: 6 of 51
    iterations, with a cap of 0.5). 0 only for an update that is not finite."""
    if not np.all(np.isfinite(dU)):
        return 0.0
    q, q_new = to_primitive(U, gamma), to_primitive(U + dU, gamma)
    if np.all(q_new[:, [0, 3]] > 0) and np.all(np.isfinite(q_new)):
        worst = (np.abs(q_new[:, [0, 3]] - q[:, [0, 3]]) / q[:, [0, 3]]).max()
        return min(1.0, cap / worst) if worst > 0 else 1.0
    u, v = q[:, 1], q[:, 2]
    dp = (gamma - 1.0) * (dU[:, 3] - u * dU[:, 1] - v * dU[:, 2] + 0.5 * (u * u + v * v) * dU[:, 0])
    scale = min(1.0, cap / max(np.max(np.abs(dU[:, 0]) / q[:, 0]), np.max(np.abs(dp) / q[:, 3])))
    for _ in range(RELAXATION_HALVINGS):
        q_new = to_primitive(U + scale * dU, gamma)
        if np.all(q_new[:, [0, 3]] > 0):
            return scale
        scale *= 0.5
    return 0.0


ITERATION_CONTROLS = ("cfl_start", "cfl_max", "cfl_growth", "max_iterations", "limiter_freeze_orders",
                      "output_tolerance", "output_window", "progress")
"""The EulerSettings a Passage's face mesh, discretisation and stepper do not read (``Passage.adopt``;
the stepper reads ``tolerance_orders``: NewtonKrylov's last-step target)."""


class Passage:
    """What a solve builds from the mesh, the flow and the settings alone: the face mesh, the
    discretisation and the pseudo-time stepper with its LU factors. ``solve_passage(...,
    passage=p)`` solves on them again, for solves of one mesh in a row whose boundary conditions
    change a little (the coupled boundary layer's transpiration, solver.interaction.euler_coupling):
    each starts with the last one's factors (the stepper's ``restart``), which are renewed as the
    stepper renews them within a solve. The fixed point is the same (lagged factors only change
    the steps). A warm solve of A2 medium at exit Mach 0.8 (3 iterations, 2 orders) took 0.15 s
    CPU on a Passage against 0.76-0.84 s on new pieces, whose face mesh, discretisation and first
    factorisation it saves; the surface Mach numbers differ by 1.2e-6 RMS, the 2 orders'
    convergence (measured under load)."""

    def __init__(self, mesh, conditions: EulerFlowConditions, settings: EulerSettings):
        since = cores.snapshot()
        g = conditions.gamma
        self.mesh, self.conditions, self.settings = mesh, conditions, settings
        self.fm = build_face_mesh(mesh)
        alpha1 = np.radians(conditions.inlet_angle_deg)
        p_exit = 1.0 / float(total_to_static_pressure_ratio(conditions.exit_mach_is, g))
        self.data = BoundaryData(gamma=g, inlet_direction=np.array([np.cos(alpha1), np.sin(alpha1)]),
                                 exit_pressure=p_exit)
        self.disc = Discretisation(self.fm, settings, self.data)
        self.settings_bcs = dict(self.disc.bcs)
        self.stepper = STEPPERS.get(settings.stepper)(self.disc, JacobianAssembler(self.disc), settings)
        self.solves = 0
        self.threads = cores.threads_since(since)  # the cores left free while this single thread built the rest

    def adopt(self, settings: EulerSettings) -> None:
        """Solve with ``settings`` from now on, keeping the pieces and the LU factors: they may differ
        from the passage's own only in the controls of the iteration that no piece reads
        (ITERATION_CONTROLS; a coupled solve's warm start after the inviscid solve that built the
        passage, solver.euler.sequencing's ``keep_passage``). ValueError naming the fields otherwise."""
        built = [f.name for f in fields(EulerSettings) if f.name not in ITERATION_CONTROLS
                 and getattr(settings, f.name) != getattr(self.settings, f.name)]
        if built:
            raise ValueError(f"passage: settings {', '.join(built)} differ from the ones it was built with; only "
                             f"{', '.join(ITERATION_CONTROLS)} may change")
        self.settings = settings

    def begin(self, mesh, conditions: EulerFlowConditions, settings: EulerSettings, boundary_conditions: dict | None):
        """Set up the next solve (ValueError for another mesh, flow or settings than the passage's)."""
        if mesh is not self.mesh or conditions != self.conditions or settings != self.settings:
            raise ValueError("passage: it was made for another mesh, flow or settings than this solve's")
        self.disc.bcs = {**self.settings_bcs, **(boundary_conditions or {})}
        if self.solves:
            self.stepper.restart()
        self.solves += 1


def _iterate(U, passage: Passage, settings: EulerSettings, on_iteration, reference_residual, cfl_floor):
    """The pseudo-time iteration from U to the stopping test (``solve_passage``'s arguments): (U, its
    evaluation, converged, reason, iterations, residual history, the reference residual r0)."""
    floor = CFL_FLOOR * settings.cfl_start if cfl_floor is None else cfl_floor
    fm, disc, stepper, g = passage.fm, passage.disc, passage.stepper, passage.conditions.gamma
    history, outputs, phi, relaxations = [], [], None, []
    converged, reason = False, f"max_iterations = {settings.max_iterations} reached"
    if reference_residual is not None:
        stepper.measure_from(reference_residual * np.sqrt(fm.n_cells))
    bar = tqdm(total=settings.max_iterations, disable=not settings.progress, desc="euler", leave=False)
    iteration, cfl, relax = 0, settings.cfl_start, 1.0
    previous = None
    while True:
        evaluation = disc.evaluate(U, settings.second_order, phi)
        res = float(np.sqrt(np.mean((evaluation.residual[:, 0] / fm.areas) ** 2)))
        if not np.isfinite(res):
            if previous is None:
                raise FloatingPointError("the residual of the initial flow is not finite")
            reason = f"residual not finite at iteration {iteration}; returning iteration {iteration - 1}"
            U, evaluation = previous
            iteration -= 1
            break
        previous = (U, evaluation)
        history.append(res)
        if reference_residual is None:
            reference_residual = history[0]
        drop = np.log10(reference_residual / res) if res > 0 else np.inf
        outputs.append(_outputs(fm, evaluation, g))
        window = np.array(outputs[-settings.output_window - 1:])
        bar.set_postfix_str(f"res {res / reference_residual:.2e}")
        if on_iteration is not None:
            on_iteration(iteration, settings.max_iterations, res / reference_residual)
        if drop >= settings.tolerance_orders:
            converged, reason = True, f"residual dropped {drop:.2f} orders"
            break
        if len(window) > settings.output_window and np.abs(np.diff(window, axis=0)).max() < settings.output_tolerance:
            converged = True
            reason = f"outputs changed < {settings.output_tolerance:g} over {settings.output_window} iterations"
            break
        if iteration == settings.max_iterations:
            break
        if settings.second_order and phi is None and _freeze_limiter(drop, history, settings, relaxations):
            phi = evaluation.phi
            stepper.limiter_frozen()  # a smooth residual from here: Newton may begin earlier
        if iteration:
            trend = settings.cfl_growth * min(1.0, history[-2] / res) * max(relax, 0.1)
            cfl = float(np.clip(cfl * trend, floor, settings.cfl_max))
        residual_function = lambda V, phi=evaluation.phi: disc.evaluate(V, settings.second_order, phi).residual
        dU = stepper.step(U, evaluation.residual, cfl, residual_function)
        cap = START_RELATIVE_CHANGE if drop < START_ORDERS else MAX_RELATIVE_CHANGE
        relax = _relaxation(U, dU, g, cap)
        if _retake_on_fresh_factors(relax, drop, stepper):
            stepper.renew()
            dU = stepper.step(U, evaluation.residual, cfl, residual_function)
            relax = _relaxation(U, dU, g, cap)
        if relax == 0.0:  # update rejected: unchanged outputs must not count as stationary
            outputs.clear()
        U = U + relax * dU
        relaxations.append(relax)
        iteration += 1
        bar.update(1)
    bar.close()
    return U, evaluation, converged, reason, iteration, history, reference_residual


def solve_passage(mesh, conditions: EulerFlowConditions, settings: EulerSettings = EulerSettings(),
                  on_iteration: Callable[[int, int, float], None] | None = None, *,
                  initial: np.ndarray | None = None, boundary_conditions: dict | None = None,
                  passage: Passage | None = None, reference_residual: float | None = None,
                  tolerance_orders: float | None = None, cfl_floor: float | None = None) -> EulerResult:
    """Steady Euler solution of the periodic passage ``mesh`` (PassageMesh-like, duck-typed);
    ``on_iteration(iteration, max_iterations, r / r0)`` is called after each residual evaluation.
    ``initial``: a start (C, 4), non-dimensional conservative (``state_from_result`` of an earlier
    result); ``boundary_conditions``: conditions by boundary name that replace the settings' ones
    (callables as registered in ``bcs.BCS``, e.g. ``bcs.transpiration.TranspirationWall``);
    ``passage``: a Passage of this mesh, flow and settings to solve on (and keep) instead of new ones;
    ``reference_residual``: the density-residual RMS r0 that the drops (convergence, limiter freeze,
    the stepper's Newton entry and target) are measured from, instead of the first residual's (a
    sequenced solve passes the guessed start's on this mesh, ``sequencing.py``, so that its good
    start converges to the direct solve's criterion and freezes the limiter where it does, see
    ``_freeze_limiter``); ``tolerance_orders``: the drop this solve stops at
    instead of the settings' (a warm solve on a Passage, whose settings are fixed)."""
    start = time.perf_counter()
    g = conditions.gamma
    passage = passage or Passage(mesh, conditions, settings)
    passage.begin(mesh, conditions, settings, boundary_conditions)
    if tolerance_orders is not None:
        settings = replace(settings, tolerance_orders=tolerance_orders)
    fm, data, stepper = passage.fm, passage.data, passage.stepper
    if initial is None:
        U = guessed_state(mesh, fm.centres, conditions)
    elif np.shape(initial) != (fm.n_cells, 4):
        raise ValueError(f"initial has shape {np.shape(initial)}; the mesh needs {(fm.n_cells, 4)}")
    else:
        U = np.array(initial, dtype=float)

    with cores.using(passage.threads):
        U, evaluation, converged, reason, iteration, history, reference_residual = _iterate(
            U, passage, settings, on_iteration, reference_residual, cfl_floor)
    axial = postprocess.outlet_axial_mach(evaluation, g, fm.boundaries["outlet"].normal)
    if axial >= AXIAL_MACH_MAX:
        converged = False
        reason = (f"the outlet's axial Mach number is {axial:.3f} >= {AXIAL_MACH_MAX:g}: a supersonic axial outflow "
                  f"takes no outlet pressure, so this isentropic exit Mach number {conditions.exit_mach_is:g} "
                  f"has no answer here (lower exit_mach; {reason})")
    return _result(fm, U, evaluation, conditions, data, converged, reason, iteration, history, stepper,
                   time.perf_counter() - start, reference_residual, passage.threads)


def state_from_result(result: EulerResult) -> np.ndarray:
    """The non-dimensional conservative state (C, 4) of a result (the inverse of ``_result``'s scaling)."""
    c = result.conditions
    rho01, speed_ref = c.p01 / (c.gas_constant * c.T01), np.sqrt(c.gas_constant * c.T01)
    q = np.stack([result.rho / rho01, result.u / speed_ref, result.v / speed_ref, result.p / c.p01], axis=1)
    return to_conservative(q, c.gamma)


def _result(fm, U, evaluation, conditions, data, converged, reason, iteration, history, stepper, wall_s, reference,
            threads):
    g, p01, R = conditions.gamma, conditions.p01, conditions.gas_constant
    rho01 = p01 / (R * conditions.T01)
    speed_ref = np.sqrt(R * conditions.T01)
    q = to_primitive(U, g)
    m_in, m_out = postprocess.mass_flows(evaluation)
    angle, mach = postprocess.exit_averages(evaluation, g)
    mixed = postprocess.mixed_out(evaluation, fm.pitch, g)
    normalised = np.asarray(history) / reference
    return EulerResult(
        converged=converged, reason=reason, iterations=iteration, residual_history=normalised,
        residual_drop=float(-np.log10(normalised[-1])) if normalised[-1] > 0 else np.inf,
        wall_s=wall_s, cells=fm.n_cells, cell_centres=fm.centres, cell_areas=fm.areas,
        rho=q[:, 0] * rho01, u=q[:, 1] * speed_ref, v=q[:, 2] * speed_ref, p=q[:, 3] * p01,
        wall=postprocess.wall_faces(fm, evaluation, g, p01),
        mass_flow_in=m_in * rho01 * speed_ref, mass_flow_out=m_out * rho01 * speed_ref,
        mass_flow_error=(m_out - m_in) / m_in, exit_flow_angle_deg=angle, exit_mach=mach,
        mixed_out_mach=mixed.mach, mixed_out_angle_deg=mixed.angle_deg,
        loss=postprocess.loss_coefficient(mixed, data.exit_pressure),
        entropy=postprocess.entropy(q, g, R), conditions=conditions,
        factorisations=stepper.factorisations, linear_solves=stepper.solves, threads=threads,
    )
