"""Inputs of the Euler solver: flow conditions and numerical settings (validated at construction)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bladegen.angles import AXIAL_LIMIT
from solver.gas import EXIT_MACH_MAX, GAMMA_MAX, GAMMA_MIN

from . import pardiso
from .errors import EulerInputError
from .factors import MKL_MISSING, linear_solver_names


def _check(name, value, ok, allowed):
    if not ok:
        raise EulerInputError(f"{name} = {value!r} is not allowed; {allowed}")


@dataclass(frozen=True)
class EulerFlowConditions:
    """Cascade flow conditions."""

    inlet_angle_deg: float
    """Inlet flow angle alpha1 from the x axis, ccw positive [deg]."""
    exit_mach_is: float
    """Isentropic exit Mach number M2is, 0 < M2is <= EXIT_MACH_MAX; sets p2 = p01 / (p0/p)(M2is) [-]."""
    p01: float = 1e5
    """Inlet total pressure [Pa]."""
    T01: float = 300.0
    """Inlet total temperature [K]."""
    gamma: float = 1.4
    """Ratio of specific heats [-]."""
    gas_constant: float = 287.0
    """Specific gas constant R [J/(kg K)]."""
    exit_angle_guess_deg: float | None = None
    """Exit flow angle used only to initialise the flow [deg]; None: from the blade's trailing
    edge direction (or the inlet angle if the mesh has no blade)."""

    def __post_init__(self):
        _check("inlet_angle_deg", self.inlet_angle_deg,
               np.isfinite(self.inlet_angle_deg) and abs(self.inlet_angle_deg) < AXIAL_LIMIT,
               f"use |angle| < {AXIAL_LIMIT:g} deg (the flow enters through the inlet)")
        _check("exit_mach_is", self.exit_mach_is, 0.0 < self.exit_mach_is <= EXIT_MACH_MAX,
               f"use 0 < M2is <= {EXIT_MACH_MAX:g} (transonic exits whose outlet axial Mach number stays below 1)")
        _check("p01", self.p01, self.p01 > 0, "use a positive total pressure [Pa]")
        _check("T01", self.T01, self.T01 > 0, "use a positive total temperature [K]")
        _check("gamma", self.gamma, GAMMA_MIN < self.gamma <= GAMMA_MAX, f"use {GAMMA_MIN:g} < gamma <= 5/3")
        _check("gas_constant", self.gas_constant, self.gas_constant > 0, "use R > 0 [J/(kg K)]")
        if self.exit_angle_guess_deg is not None:
            _check("exit_angle_guess_deg", self.exit_angle_guess_deg,
                   abs(self.exit_angle_guess_deg) < AXIAL_LIMIT, f"use |angle| < {AXIAL_LIMIT:g} deg or None")


@dataclass(frozen=True)
class EulerSettings:
    """Numerical settings; pieces are chosen by registry name."""

    flux: str = "roe"
    """Numerical flux: 'roe' or 'hllc'."""
    limiter: str = "venkatakrishnan"
    """Slope limiter: 'venkatakrishnan', 'barth_jespersen' or 'none'."""
    limiter_k: float = 5.0
    """Venkatakrishnan constant K in eps^2 = (K L)^3 [-]."""
    limiter_length: float | None = 0.02
    """Length L in eps^2 = (K L)^3 [axial chords]; None: the local cell size sqrt(area). A fixed
    L keeps the limiter off at the smooth extrema near the leading edge, where cells are ~1e-4
    (A2 coarse, exit M 0.5: limited cells 135 with local size, 50 with L = 0.02, min phi 0.82)."""
    limiter_freeze_orders: float = 5.0
    """Freeze the limiter once the residual has dropped this many orders (or at a rise of the
    residual past ``solve.LIMITER_RISE_ORDERS``, or once it has stalled under full steps,
    ``solve._stalled``, or cycles, ``solve._cycling``) [-]. The frozen limiter fixes the discrete
    solution, so it must be frozen where the state has stopped moving it: frozen at 3 orders (the
    default before issue 25's sequencing) the answer depended on the path to 3 orders (A2 medium
    at exit Mach 0.8: the direct solve frozen at 3.09 orders and the sequenced level at 4.16 differ
    by 1.0e-6 RMS in surface Mach number, the direct solve at 3.09 and at 5.25 by 1.4e-6); frozen
    at 5 or more, a direct solve (at 5.25 orders) and a sequenced one (at 6.36) agree to 3.8e-8,
    the direct solve frozen at 5 and 6 to 1e-8 (B1 1.9e-8, A1 4.0e-8), for the same iterations,
    factorisations and solves (A1 one solve more)."""
    gradient: str = "least_squares"
    """Gradient reconstruction scheme ('least_squares')."""
    second_order: bool = True
    """Reconstruct face states (second order); False: first order."""
    stepper: str = "newton_krylov"
    """Pseudo-time stepper: 'newton_krylov' (lagged LU, then Newton-GMRES), 'backward_euler'
    (lagged LU throughout) or 'backward_euler_direct' (see ``implicit.py``)."""
    linear_solver: str = "auto"
    """Linear solver of V/dt + J1: 'auto' (MKL PARDISO where installed, else SuperLU),
    'pardiso' or 'superlu' (sparse LU, see ``factors.py``), 'ilu0' (block ILU(0)-GMRES, compiled
    by numba, see ``incomplete.py``) or 'multigrid' (agglomeration-multigrid-GMRES, MKL, see
    ``multigrid.py``): these two are linear in cells per operation, slower end to end on these meshes;
    or 'schwarz' (restricted additive Schwarz on METIS subdomains, each LU-factorised, see
    ``schwarz.py``: slower than 'pardiso' and little less memory on A2); the converged solution is
    the same with any."""
    factorisation_precision: str = "single"
    """Precision of the sparse LU factors of V/dt + J1: 'single' or 'double' (see ``factors.py``;
    the residual, the updates and the converged solution are double precision either way)."""
    boundary_conditions: dict = field(
        default_factory=lambda: {"inlet": "subsonic_inlet", "outlet": "subsonic_outlet", "blade": "slip_wall"}
    )
    """Boundary condition name for each physical boundary tag."""
    cfl_start: float = 10.0
    """Initial CFL number of the local pseudo-time step [-]."""
    cfl_max: float = 1e8
    """Largest CFL number [-]."""
    cfl_growth: float = 2.0
    """CFL growth factor per iteration while the residual falls (see ``solve.py``) [-]."""
    max_iterations: int = 200
    """Iteration cap; a run that reaches it is returned with converged=False."""
    tolerance_orders: float = 8.0
    """Converged when the density residual (L2) has dropped this many orders [-]."""
    output_tolerance: float = 1e-6
    """...or when the inlet and outlet mass flows (non-dimensional, rho01 sqrt(R T01) b, ~0.5),
    the exit angle [rad] and every surface Mach number change by less than this (absolute)..."""
    output_window: int = 5
    """...over this many consecutive iterations."""
    progress: bool = True
    """Show a tqdm progress bar with the residual."""

    def __post_init__(self):
        _check("cfl_start", self.cfl_start, self.cfl_start > 0, "use a positive CFL number")
        _check("cfl_max", self.cfl_max, self.cfl_max >= self.cfl_start, "use cfl_max >= cfl_start")
        _check("cfl_growth", self.cfl_growth, self.cfl_growth >= 1.0, "use a growth factor >= 1")
        _check("max_iterations", self.max_iterations,
               isinstance(self.max_iterations, int) and self.max_iterations >= 1, "use an integer >= 1")
        _check("tolerance_orders", self.tolerance_orders, self.tolerance_orders > 0, "use > 0 orders")
        _check("output_tolerance", self.output_tolerance, self.output_tolerance > 0, "use > 0")
        _check("output_window", self.output_window, self.output_window >= 1, "use >= 1 iterations")
        _check("limiter_k", self.limiter_k, self.limiter_k > 0, "use K > 0")
        if self.limiter_length is not None:
            _check("limiter_length", self.limiter_length, self.limiter_length > 0, "use L > 0 or None")
        _check("linear_solver", self.linear_solver, self.linear_solver in linear_solver_names(),
               f"use one of {linear_solver_names()}")
        needs_mkl = self.linear_solver in ("pardiso", "multigrid")
        _check("linear_solver", self.linear_solver, not needs_mkl or pardiso.available(), MKL_MISSING)
        _check("factorisation_precision", self.factorisation_precision,
               self.factorisation_precision in ("single", "double"), "use 'single' or 'double'")
        _check("boundary_conditions", self.boundary_conditions,
               set(self.boundary_conditions) == {"inlet", "outlet", "blade"},
               "give a condition name for exactly the tags inlet, outlet, blade")
