"""Pseudo-time steppers, chosen by name: ``STEPPERS.get(name)(disc, assembler, settings)`` returns
an object with ``step(U, residual, cfl, residual_function) -> dU`` and counters
``factorisations``, ``solves`` (preconditioner or direct solves); ``residual_function(U)``
evaluates the residual with the same (possibly frozen) limiter; ``settings`` (EulerSettings)
gives the LU's precision (see ``factors.py``) and the convergence tolerance.

Backward Euler in local pseudo-time, linearised with the first-order Jacobian J1:
  (V_i/dt_i I + J1) dU = -R(U),   dt_i = CFL V_i / sum_faces (|un| + a) |face|.
As CFL -> infinity this becomes a defect-correction (approximate Newton) iteration; the residual
R stays second order. Linear solves: sparse LU factors (MKL PARDISO or SuperLU, ``factors.py``),
or the inexact ILU(0)-GMRES solves of ``incomplete.py`` in their place (GMRES: ``krylov.py``).
"direct" factorises every step. "backward_euler" lags the factorisation: the last LU factors
of (V/dt + J1) are reused (each reuse costs one triangular solve, ~1/25 of a factorisation).
While the factorised CFL number is below NEWTON_CFL (V/dt still matters) they are renewed when
the CFL number has grown REFACTOR_CFL_GROWTH times or the residual fell by less than the factor
REFACTOR_RATE in the last step (0.85; 0.7 renewed them 8 times on A2 medium at exit Mach 0.8,
0.85 6 times for the same iterations; 0.9 and above let the ramp stall: 8 renewals and 25-29
iterations); above it (matrix ~ J1, whose mismatch with the second-order residual sets a rate
of ~0.5-0.7 that refactoring cannot improve) only when the residual rose. Always when the CFL
number fell REFACTOR_CFL_GROWTH times below the factorised one (a lagged matrix must not take a
much longer pseudo-time step than asked for). A lagged step is a backward-Euler step with a
slightly older matrix: the fixed point R(U) = 0 is the same. ``lag`` is the number of steps
taken on the last backward-Euler step's factors before it (None after a Newton step); ``renew()``
makes the next step factorise whatever the rules say (the solve retakes a step on old factors
whose update had to be relaxed, see ``solve._retake_on_fresh_factors``).

"newton_krylov" (the default) takes the lagged backward-Euler steps while the CFL number ramps
up, and Newton steps once the factorised CFL number has reached NEWTON_CFL: the last LU factors
then precondition GMRES on the second-order Jacobian (see ``NewtonKrylov``). Measured on A2
medium at exit Mach 0.8: the defect correction gains ~0.15 orders per iteration at large CFL
(21 iterations from 3 to 6.2 orders); the Newton steps go from 3.0 to 8.1 orders in 3 steps and
24 preconditioned products on one factorisation.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .factors import PRECISIONS, lu_factors
from .krylov import gmres, norm as two_norm
from .registry import Registry
from .state import to_primitive

STEPPERS = Registry("time stepper")
REFACTOR_CFL_GROWTH = 10.0
NEWTON_CFL = 1e4
REFACTOR_RATE = 0.85
KRYLOV_RTOL = 0.1
KRYLOV_RTOL_MIN = 1e-3
KRYLOV_RTOL_LAST = 0.5
KRYLOV_MAX = 30
DIRECTIONS_CELLS = 50_000
"""Below this many cells the Newton GMRES keeps its preconditioned directions even with fixed LU
factors (krylov.gmres flexible): they cost 4 x 4 x KRYLOV_MAX bytes a cell (0.47 kB, float32) and save
one solve a Newton step. Measured on A2 medium at exit Mach 0.8 (23,548 cells, idle, medians of 5):
the ladder 1.12-1.20 s wall in four sets with them (one more at 1.36-1.45) against 1.17-1.26 s in four
without (22 against 25 solves), for 11 MB;
on finer (84,624 cells) and up the memory matters more (39 MB on finer, 135 MB on finest)."""
FD_STEP = 1e-7
NEWTON_ORDERS = 2.75
NEWTON_DISSIPATION = 0.75
FROZEN_NEWTON_ORDERS = 2.0
FROZEN_NEWTON_CFL = 300.0
"""Once the solve has frozen the limiter (``NewtonKrylov.limiter_frozen``) Newton steps may begin at
this drop and factorised CFL number instead of NEWTON_ORDERS and NEWTON_CFL: the residual is then a
smooth function of the state, and the defect correction on J1 may not reach the usual entry. The
Mark II fit of 2026-12-22 (``bladegen fit cases/MARKII``, exit Mach 1.04) on fine, from medium's
solution: frozen at iteration 39-59 (2.3-2.5 orders), the defect-correction steps went unstable
whenever the CFL number passed 200-7,000 (the residual rose under full steps, then a step relaxed to
0.001-0.07 cut it to 5-50) and the residual stayed at 1.9-3.0 orders up to iteration 200, below the
usual entry. With these values from the level's first step (a scratch run) Newton took over at
iteration 42 (2.3 orders, CFL 310) and the level converged at iteration 48 (8.29 orders); from the
freeze, as here: 89 iterations, 8.26 orders. A2 medium at exit Mach 0.8-1.2, A2 fine at 0.8, A1 and B1
medium at 0.8 take no step differently: the same bits; the file's Mark II coarse and medium converge 1-5 iterations
sooner to the same answer (surface Mach numbers within 9e-9)."""


def spectral_sum(disc, U):
    """sum over a cell's faces of (|un| + a) |face|, with face states the mean of both sides
    (``kernels.spectral_sum``; compiled, 1.4 -> 0.2 ms on A2 medium)."""
    from .kernels import spectral_sum as sums  # numba: not loaded by a case's settings check

    fm = disc.fm
    boundaries = list(fm.boundaries.values())
    total = np.empty(fm.n_cells)
    sums(to_primitive(U, disc.gamma), fm.face_owner, fm.face_neighbour, fm.face_normal, fm.face_length, float(disc.gamma),
         np.concatenate([b.owner for b in boundaries]), np.concatenate([b.normal for b in boundaries]),
         np.concatenate([b.length for b in boundaries]), np.cumsum([0] + [len(b.owner) for b in boundaries]), total)
    return total


class BackwardEuler:
    """Linearised backward-Euler step; ``lagged``: reuse the LU factors while they serve."""

    def __init__(self, disc, assembler, settings, lagged=True):
        self.disc, self.assembler, self.lagged = disc, assembler, lagged
        self.factors = lu_factors(settings.linear_solver, settings.factorisation_precision)
        self.cfl_factorised, self.last_norm = None, None
        self.factorisations = 0
        self.steps_on_factors = 0  # steps taken with the current factors
        self.lag = None  # a backward-Euler step's: steps taken on its factors before it (0: made for it)
        self.solves = 0
        self.dissipation = 1.0  # the upwind dissipation of the next factors' J1 (NewtonKrylov.measure_from)
        self.factors_dissipation = None  # the upwind dissipation of the current factors' J1

    def restart(self):
        """Begin another solve (solve.Passage) with these factors: the residual history and the
        counters start again, the factors stay until stale; factors of J1 with less than the full
        upwind dissipation (NEWTON_DISSIPATION: the Newton phase's, or a transferred level's from
        its first step, ``measure_from``) are renewed at the first step, since the next solve
        begins with defect-correction steps, which they served badly (measured: the coupled Euler
        solution's warm solves on the inviscid solve's Passage, A2 medium at exit Mach 0.8, took
        54 Euler iterations and a polish of 16 on the medium level's one factorisation, 27 and no
        polish with it renewed)."""
        self.last_norm = None
        self.factorisations = self.solves = 0
        if self.factors_dissipation is not None and self.factors_dissipation != 1.0:
            self.renew()

    def _stale(self, norm, cfl):
        if not self.lagged or self.cfl_factorised is None:
            return True
        if cfl * REFACTOR_CFL_GROWTH < self.cfl_factorised:
            return True
        if self.last_norm is None:   # the first step of a restarted solve: the factors serve
            return False
        rate = norm / self.last_norm
        if self.cfl_factorised >= NEWTON_CFL:  # J1 alone: renew only if the residual rose
            return rate > 1.0
        return cfl > REFACTOR_CFL_GROWTH * self.cfl_factorised or rate > REFACTOR_RATE

    def _factorise(self, U, cfl, dissipation=None):
        dissipation = self.dissipation if dissipation is None else dissipation
        matrix_dtype = getattr(self.factors, "matrix_dtype", np.float64)  # float32 for single-precision LU factors
        self.factors.factorise(self.assembler.matrix(U, spectral_sum(self.disc, U) / cfl, dissipation, matrix_dtype))
        self.factors_dissipation = dissipation
        self.cfl_factorised = cfl
        self.factorisations += 1
        self.steps_on_factors = 0

    def _solve(self, b):
        self.solves += 1
        return self.factors.solve(b)

    def step(self, U, residual, cfl, residual_function):
        norm = two_norm(residual[:, 0] / self.disc.fm.areas)
        if self._stale(norm, cfl):
            self._factorise(U, cfl)
        self.last_norm = norm
        self.steps_on_factors += 1
        self.lag = self.steps_on_factors - 1
        return self._solve(-residual.ravel()).reshape(U.shape)

    def renew(self):
        """Make the next step factorise (at its state and CFL number) whatever the rules say."""
        self.cfl_factorised = None

    def measure_from(self, norm):
        """Measure from the density-residual 2-norm ``norm`` instead of the first step's (a start
        better than the guess, ``solve_passage(reference_residual=...)``); these steps measure nothing."""

    def limiter_frozen(self):
        """The solve has frozen the limiter (``solve._freeze_limiter``); these steps take no notice."""


class NewtonKrylov(BackwardEuler):
    """Lagged backward-Euler steps (as "backward_euler") until the factorised CFL number has
    reached NEWTON_CFL and the density residual has fallen NEWTON_ORDERS below its first value;
    then Newton steps with the second-order Jacobian, Jacobian-free.

    Entry: earlier Newton steps are outside the basin (A2 fine: from 2.0 orders 6 steps and 78
    products, from 2.5 orders 4 steps and 51). On A2 finer 2.75 orders gave 53 linear solves
    against 65 from 2.5, 52 from 3.0 (one more iteration) and 56 from 3.5 (26 iterations), while
    fine took one more iteration and solve and coarse, medium and the 13 runs of
    ``validation/euler_robustness.py`` were unchanged.

    Newton step: (V/dt + dR/dU) dU = -R solved by right-preconditioned GMRES (at most KRYLOV_MAX
    iterations) with products dR/dU v = (R(U + e v) - R(U)) / e, e = FD_STEP (1 + |U|) / |v|,
    preconditioned by the lagged LU factors of V/dt + J1. The relative tolerance follows
    Eisenstat & Walker (SIAM J. Sci. Comput. 17, 1996, choice 2): eta_n = 0.9 (|R_n| / |R_n-1|)^2,
    clipped to [KRYLOV_RTOL_MIN, KRYLOV_RTOL], |R| the 2-norm of the whole residual, so that the
    steps are solved loosely while the residual falls slowly and tightly once Newton converges
    quadratically; and never below 0.5 r_target / r_n, up to KRYLOV_RTOL_LAST (the safeguard of
    Eisenstat & Walker against oversolving the last step; capped at KRYLOV_RTOL the last step on
    A2 finer took 13 GMRES iterations instead of 11), r the density-residual norm and r_target
    its value at the convergence tolerance (``tolerance_orders`` below the first).

    Factors: renewed when GMRES missed its tolerance or the residual rose, and at the first
    Newton step unless they were made at the step before (or for a transferred start, see
    ``measure_from``), so that the preconditioner is J1 at
    the state Newton starts from (A2 at exit Mach 0.8: on the finer level, 84,632 cells, whose
    factors were two steps old, 67 instead of 128 preconditioned solves and 29.6 instead of
    38.9 s; on fine 59 instead of 74 solves for one more factorisation, the same time; coarse and
    medium enter Newton with one-step-old factors and are unchanged). Factors made in the Newton
    phase are of J1 with its upwind dissipation scaled by NEWTON_DISSIPATION (``jacobian.py``),
    closer to the second-order operator: A2 at exit Mach 0.8, fine 37 -> 26 GMRES iterations
    (59 -> 48 solves), finer 62 -> 49 (84 -> 71), the same iterations and factorisations,
    surface Mach RMS change 4e-8; 0.6 gave 25 and 47; coarse and medium make no factors in the
    Newton phase. Scaling it in the CFL ramp too made the defect correction stall (0.5: 128
    instead of 21 iterations on medium).

    Unlike the defect correction this converges quadratically at the end, where J1 and dR/dU
    differ most (stagnation regions with tiny cells); in the CFL ramp the plain lagged steps are
    cheaper and at least as robust (GMRES steps on dR/dU from CFL 10 took 18 iterations but 193
    products on A2 medium).
    """

    def __init__(self, disc, assembler, settings):
        super().__init__(disc, assembler, settings, lagged=True)
        self.failed = False
        self.krylov_iterations = 0
        self.last_full_norm = None
        self.tolerance = 10.0 ** -settings.tolerance_orders
        self.first_norm = None
        self.target = None  # density-residual norm at convergence, from the first step's
        self.basis_dtype = PRECISIONS[settings.factorisation_precision]  # GMRES's basis: the factors' precision
        self.transferred = False  # measured from a better start than the guess (measure_from)
        self.entry_orders, self.entry_cfl = NEWTON_ORDERS, NEWTON_CFL  # the Newton entry (limiter_frozen)

    def restart(self):
        super().restart()
        self.failed, self.krylov_iterations, self.last_full_norm = False, 0, None
        self.first_norm = self.target = None
        self.dissipation, self.transferred = 1.0, False
        self.entry_orders, self.entry_cfl = NEWTON_ORDERS, NEWTON_CFL

    def limiter_frozen(self):
        """The solve has frozen the limiter: Newton steps may begin from FROZEN_NEWTON_ORDERS and
        FROZEN_NEWTON_CFL (where NEWTON_ORDERS and NEWTON_CFL ask for more), until ``restart``."""
        self.entry_orders = min(self.entry_orders, FROZEN_NEWTON_ORDERS)
        self.entry_cfl = min(self.entry_cfl, FROZEN_NEWTON_CFL)

    def _measure(self, norm):
        self.first_norm, self.target = norm, self.tolerance * norm

    def measure_from(self, norm):
        """The Newton entry (NEWTON_ORDERS) and the last step's target measured from ``norm``, for a
        start better than the guess (a transferred solution, ``sequencing.py``): its backward-Euler
        steps are few, at a CFL number past NEWTON_CFL, so its factors are made as the Newton phase's
        (NEWTON_DISSIPATION) from the first and the Newton entry keeps them (A2 medium at exit Mach
        0.8 from the ladder's start: 5 iterations, 1 factorisation, 22 solves against 5 / 2 / 22,
        surface Mach numbers 4.0e-8 RMS from before)."""
        self._measure(norm)
        self.dissipation, self.transferred = NEWTON_DISSIPATION, True

    def _factorise(self, U, cfl, dissipation=None):
        """As BackwardEuler's; factors renewed after a transferred start's first ones end its
        exception (``measure_from``): J1 with the full dissipation in the ramp, the Newton entry's
        rule (with NEWTON_DISSIPATION kept through the ramp A2 medium at exit Mach 1.2 stalled at
        2.5 orders, 200 iterations)."""
        if self.transferred and self.factorisations:
            self.dissipation, self.transferred = 1.0, False
        super()._factorise(U, cfl, dissipation)

    def step(self, U, residual, cfl, residual_function):
        norm = two_norm(residual[:, 0] / self.disc.fm.areas)
        if self.first_norm is None:
            self._measure(norm)
        if (self.cfl_factorised is None or self.cfl_factorised < self.entry_cfl or cfl < self.entry_cfl
                or norm > self.first_norm * 10.0 ** -self.entry_orders):
            self.last_full_norm = None
            return super().step(U, residual, cfl, residual_function)
        self.lag = None  # a Newton step
        full_norm = two_norm(residual)
        entering = self.last_full_norm is None
        stale_at_entry = entering and self.steps_on_factors > 1 and not self.transferred
        if self.failed or norm > self.last_norm or stale_at_entry:
            self._factorise(U, cfl, NEWTON_DISSIPATION)
        rtol = KRYLOV_RTOL
        if self.last_full_norm is not None:
            rtol = float(np.clip(0.9 * (full_norm / self.last_full_norm) ** 2, KRYLOV_RTOL_MIN, KRYLOV_RTOL))
        rtol = max(rtol, min(0.5 * self.target / norm, KRYLOV_RTOL_LAST))
        self.last_norm, self.last_full_norm = norm, full_norm
        diagonal = np.repeat(spectral_sum(self.disc, U) / cfl, 4)
        u_flat, r_flat = U.ravel(), residual.ravel()
        u_norm = two_norm(u_flat)

        def product(v):
            e = FD_STEP * (1.0 + u_norm) / two_norm(v)
            shifted = residual_function((u_flat + e * v).reshape(U.shape)).ravel()
            return diagonal * v + (shifted - r_flat) / e

        dU, iterations, relative = gmres(product, self._solve, -r_flat, rtol, KRYLOV_MAX, basis_dtype=self.basis_dtype,
                                         flexible=not getattr(self.factors, "fixed", False) or U.shape[0] < DIRECTIONS_CELLS)
        self.steps_on_factors += 1
        self.krylov_iterations += iterations
        self.failed = relative > rtol
        return dU.reshape(U.shape)


STEPPERS.register("backward_euler")(BackwardEuler)
STEPPERS.register("backward_euler_direct")(partial(BackwardEuler, lagged=False))
STEPPERS.register("newton_krylov")(NewtonKrylov)
