"""Grid sequencing: ``solve_sequenced(meshes, conditions, settings) -> SequencedResult``.

The meshes (coarse to fine, one passage; the caller builds them, this package knows nothing of
meshing) are solved in turn: the first from the guessed start (``solve_passage``), every next one
from the last one's solution transferred to its cells (``transfer.py``: primitive variables,
nearest source cell plus its least-squares gradient, the source cell's value where that leaves
rho or p non-positive). Such a start is 2.8-3.6 orders below the guessed one's residual, so the
finer solve can start at a high CFL number (``SEQUENCED_CFL_START``), late in the ramp: a level
then takes 3-5 iterations and 1-2 factorisations where a direct solve takes 20-44 and 6-26 (A2
at exit Mach 0.8, medium to the 294,534-cell finest; see docs/euler.md, "Transonic exits"). Its error is
still smooth, though (the difference of two second-order discretisations), and ILU(0)-GMRES
removes it as slowly as the guessed start's, so the LU factors (PARDISO) stay the linear solver
that wins.

Convergence on every level after the first is the direct solve's: the drops are measured from
the residual of the guessed start on that level's mesh (``solve_passage(reference_residual=...)``,
one residual evaluation), so a sequenced level stops at the same 10^-tolerance_orders r0 as a
direct solve of its mesh, freezes the limiter by the same rule (``solve._freeze_limiter``: past
5 orders, where the state no longer moves it) and reaches the same discrete solution (A2, B1, A1,
B2 medium at exit Mach 0.8: surface Mach numbers 1.2-4.0e-8 RMS from the direct solve's). The
first level only seeds the next: the application solves it with ``seed_settings`` (2 orders,
the CFL number growing 4-fold), on a mesh coarser than any level a case
chooses (``meshing.sizing.START_LEVEL``), which makes medium's ladder cheaper than medium's direct
solve (A2 at exit Mach 0.8: 9 iterations, 4 factorisations on the 7,274-cell start, 6 / 1 on
medium, against 21 / 6 with 42 solves on medium alone).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from . import cores
from .conditions import EulerFlowConditions, EulerSettings
from .initial import guessed_state
from .solve import CFL_FLOOR, EulerResult, Passage, solve_passage, state_from_result
from .state import to_conservative, to_primitive
from .transfer import cell_transfer

SEQUENCED_CFL_START = 1e4
"""CFL number the transferred starts begin at (the direct solve's ramp reaches it after ~10 steps).
The CFL number may still fall to the direct solve's floor (``solve.CFL_FLOOR`` times the settings'
cfl_start, 0.1 by default), not to CFL_FLOOR times this start (100): the Mark II fit of 2026-12-22
(``bladegen fit cases/MARKII``, exit Mach 1.04, medium from the ladder's start) fell to CFL 100 at
iteration 10 and stayed there, every step relaxed to 0.0004-0.03 by the relative-change cap (a cell
0.02-0.03 b behind the blunt base), 200 iterations at 1.2-1.5 orders; with the direct floor it fell to
CFL 11 at iteration 11 and converged (51 iterations, 8.09 orders; 46 with the earlier Newton entry of a
frozen limiter, implicit.FROZEN_NEWTON_ORDERS; exit angle -72.0328 deg against the direct solve's
-72.034)."""
SEED_TOLERANCE_ORDERS = 2.0
"""The ladder's first level (``seed_settings``) is solved to this many orders below its r0, not
the settings' 8: the next level's start is set by the difference of the two meshes'
discretisations (its residual 1.5 orders below its guessed start's on A2 medium from the 7,274-cell
start, converged to 2, 4 or 8.7 orders alike). Start + medium (iterations / factorisations /
solves), the seed to 2 / 3 orders with SEED_CFL_GROWTH: at exit Mach 0.8 A2 9 / 4 / 9 + 6 / 1 / 22
against 12 / 5 / 13 + 5 / 1 / 22, B1 10 / 4 / 10 + 6 / 1 / 22 against 12 / 4 / 12 + 5 / 1 / 23, A1 8 / 4 / 8 +
6 / 1 / 23 against 11 / 5 / 12 + 5 / 1 / 24, B2 9 / 5 / 9 + 6 / 1 / 23 against 11 / 5 / 11 + 6 / 1 / 23; A2 at 1.0
15 / 7 / 17 + 9 / 2 / 22 against 19 / 8 / 22 + 9 / 2 / 23, 1.1 22 / 14 / 24 + 16 / 4 / 26 against 24 / 14 / 26 + 13
/ 4 / 25 (the one loss), 1.2 26 / 21 / 26 + 11 / 4 / 24 against 28 / 22 / 29 + 11 / 4 / 24; the answers the
same (surface Mach 1.2-4.0e-8 RMS from the direct solves at 0.8). 2.5 orders: A2 at 0.8 10 / 4 / 10 +
6 / 1 / 22. Before SEED_CFL_GROWTH, to 3 / 4 orders: 15 / 5 / 15 + 5 / 2 / 22 against 17 / 6 / 19 + 5 / 2 / 22
at 0.8, 27 / 14 / 27 + 14 / 4 / 25 against 30 / 15 / 31 + 18 / 4 / 28 at 1.1. The seed stops before its
limiter freezes (past 5 orders): to 3 orders it was frozen at 2, because unfrozen it stalled at
transonic exits on the 7,274-cell start (2.7 orders at exit Mach 1.0, 2.4 at 1.2, in 200
iterations); 2 orders it reaches unfrozen at 0.8-1.2."""
SEED_CFL_GROWTH = 4.0
"""The first level's CFL growth per iteration (``seed_settings``; the settings' own where they ask
for more): its ramp is the whole of its cost (the unfrozen limiter stalls it at 1.5-2 orders for 5-6
iterations at the settings' 2). A2 / B1 / A1 / B2 at exit Mach 0.8, start + medium (iterations /
factorisations / solves): 12 / 5 / 13 + 5 / 2 / 22, 12 / 4 / 12 + 5 / 2 / 23, 11 / 5 / 12 + 5 / 2 / 24,
11 / 5 / 11 + 5 / 2 / 24 against 15 / 5 / 15 + 5 / 2 / 22, 15 / 5 / 15 + 5 / 2 / 23, 14 / 5 / 14 + 5 / 2 /
23, 15 / 5 / 15 + 5 / 2 / 23; A2 at 1.0 / 1.1 / 1.2: 19 / 8 / 22 + 8 / 3 / 21, 24 / 14 / 26 + 16 / 4 / 25,
28 / 22 / 29 + 11 / 4 / 25 against 22 / 10 / 24 + 10 / 3 / 24, 27 / 14 / 27 + 14 / 4 / 25, 32 / 20 / 32 +
11 / 4 / 25. 3 grew it 13 / 6 / 13 on A2 at 0.8; a start at CFL 30-300 took 15-19 iterations."""
SEED_MAX_ITERATIONS = 60
"""The first level's iterations at most (``seed_settings``): a start that stalls costs no more;
the next level is then solved directly (see ``solve_sequenced``)."""


def seed_settings(settings: EulerSettings) -> EulerSettings:
    """``settings`` for a ladder's first level, a start for the next: SEED_TOLERANCE_ORDERS and
    SEED_MAX_ITERATIONS where the settings ask for more, SEED_CFL_GROWTH where they ask for less."""
    return dataclasses.replace(settings, tolerance_orders=min(settings.tolerance_orders, SEED_TOLERANCE_ORDERS),
                               max_iterations=min(settings.max_iterations, SEED_MAX_ITERATIONS),
                               cfl_growth=max(settings.cfl_growth, SEED_CFL_GROWTH))


@dataclass(frozen=True)
class SequencedResult:
    """The finest level's result and every level's (coarse to fine); ``wall_s`` the whole
    sequence's (the transfers and each level's set-up included)."""

    result: EulerResult
    levels: tuple[EulerResult, ...]
    wall_s: float
    passage: Passage | None = None
    """The last level's Passage with its LU factors, kept for solves of that mesh to follow
    (``keep_passage``; a coupled boundary layer's warm solves, solver.interaction.euler_coupling:
    its face mesh, discretisation and first factorisation saved); None when not asked for (freed)."""

    @property
    def converged(self) -> bool:
        """Whether the answer (the last level) converged: a level that did not converge starts no
        other (the next is solved directly), so the levels the answer climbed all did."""
        return self.result.converged


def transferred_state(source: Passage, U: np.ndarray, target: Passage) -> np.ndarray:
    """The conservative state U (non-dimensional) of ``source``'s cells on ``target``'s cells."""
    g = source.conditions.gamma
    transfer = cell_transfer(source.fm, target.fm.centres, target.fm.pitch)
    q_source = to_primitive(U, g)
    q = transfer(q_source)
    bad = ~np.all(q[:, [0, 3]] > 0.0, axis=1)
    q[bad] = transfer.nearest(q_source)[bad]
    return to_conservative(q, g)


def reference_residual(passage: Passage, settings: EulerSettings) -> float:
    """The density-residual RMS of the guessed start on ``passage``'s mesh (a direct solve's r0).
    ``solve_sequenced`` evaluates it on the level's threads (``cores.using(passage.threads)``, as
    its solve): outside that block the kernels ran on all of numba's, two at load 8-10 where the
    solve had chosen one, and took 57-65 ms CPU on A2 medium against 20-32 ms (three ladders of
    each in the same minutes); the kernels' bits do not depend on the count."""
    U0 = guessed_state(passage.mesh, passage.fm.centres, passage.conditions)
    residual = passage.disc.evaluate(U0, settings.second_order).residual
    return float(np.sqrt(np.mean((residual[:, 0] / passage.fm.areas) ** 2)))


def solve_sequenced(meshes, conditions: EulerFlowConditions, settings: EulerSettings = EulerSettings(), *,
                    first_settings: EulerSettings | None = None, cfl_start: float = SEQUENCED_CFL_START,
                    on_level=None, keep_passage: bool = False) -> SequencedResult:
    """Solve ``meshes`` (coarse to fine) in turn, each from the last one's solution (see the module).
    ``first_settings``: the first (coarsest) level's settings (default ``settings``; a ladder's
    start: ``seed_settings``); the others take ``settings`` with ``cfl_start``. ``on_level(index,
    result)`` is called after each level. A level after one that did not converge is solved
    directly (from the guessed start, with ``settings``: the direct solve's path and answer), and so
    is a level whose solve from the transferred start did not converge (its entry in ``levels`` is
    the direct solve's; the wall time counts both). The Mark II fit of 2026-12-22 (``bladegen fit
    cases/MARKII``, exit Mach 1.04, medium): from the start level's 2.0 orders its transferred start
    stalled under relaxations of 0.001-0.05 for 200 iterations (1.3 orders, flagged); solved directly
    it converges (8.13 orders, exit angle -72.034 deg);
    ``SequencedResult.converged`` says whether the last level did. ``keep_passage``: hand back the
    last level's Passage (``SequencedResult.passage``), else freed with its factors."""
    if not meshes:
        raise ValueError("solve_sequenced: give at least one mesh (coarse to fine)")
    start = time.perf_counter()
    later = dataclasses.replace(settings, cfl_start=max(cfl_start, settings.cfl_start),
                                cfl_max=max(settings.cfl_max, cfl_start))
    results, previous, U = [], None, None
    for index, mesh in enumerate(meshes):
        direct = previous is None or not results[-1].converged
        if direct:
            previous = U = None
        level_settings = (first_settings or settings) if index == 0 else settings if direct else later
        passage = Passage(mesh, conditions, level_settings)
        if direct:
            result = solve_passage(mesh, conditions, level_settings, passage=passage)
        else:
            initial = transferred_state(previous, U, passage)
            previous = U = None  # the coarser level's face mesh and discretisation: freed before this solve
            with cores.using(passage.threads):  # r0 on the solve's threads (see reference_residual)
                r0 = reference_residual(passage, level_settings)
            result = solve_passage(mesh, conditions, level_settings, passage=passage, initial=initial,
                                   reference_residual=r0, cfl_floor=CFL_FLOOR * settings.cfl_start)
            if not result.converged:  # the transferred start did not lead there: the level solved directly
                passage = None  # its face mesh and factors freed before the direct solve's
                passage = Passage(mesh, conditions, settings)
                result = solve_passage(mesh, conditions, settings, passage=passage)
        results.append(result)
        if on_level is not None:
            on_level(index, result)
        if index == len(meshes) - 1:
            break
        U = state_from_result(result)
        passage.stepper = None  # the factors are not needed for the transfer: free them first
        previous = passage
    return SequencedResult(result=results[-1], levels=tuple(results), wall_s=time.perf_counter() - start,
                           passage=passage if keep_passage else None)
