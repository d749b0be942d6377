"""The one interface through which the application reaches a flow solver.

A flow solver is an object registered by name in ``solver.solvers.SOLVERS`` with

- ``needs_mesh``: whether it solves on a passage mesh (the Euler solver) or on the surface
  points alone (the panel method);
- ``resolves_trailing_edge``: whether its speed at a sharp trailing edge is the flow's (the
  Euler solver) or the singular speed of its Kutta point (the panel method: ue/u2 = 2-3 on the
  paper's blades), on which no boundary layer can be marched;
- ``settings_type``: the frozen dataclass of its numerical settings, validated at construction;
  ``settings_choices`` names, for the settings chosen from a registry, the allowed names; the
  case file's ``[solver.<name>]`` table sets the fields listed in ``settings_keys``;
- ``solve(problem, settings, mesh=None, progress=False) -> FlowSolution``; ``progress`` True
  shows the solver's progress bar, a callable is given a :class:`SolveProgress` per iteration
  (an iterative solver's; a direct one calls it never);
- ``outputs`` and ``plot_outputs``: the data files and the pictures its
  ``write(solution, directory, plots)`` makes (the pictures only where ``plots(name)`` is true)
  besides the ones every solver gets from the application (``surface.csv``, ``summary.json``,
  ``mach_surface.png``).

The problem is plain arrays and numbers: surface points from the leading edge to the trailing
edge with their arc lengths, the pitch, the flow angles and the flow conditions. Lengths are
in the blade's unit of length (axial chords for the paper's blades), angles in degrees from the
axial direction, counter-clockwise positive.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from solver.gas import EXIT_MACH_MAX, GAMMA_MAX, GAMMA_MIN

SURFACE_NAMES = ("suction", "pressure")


class FlowInputError(ValueError):
    """A flow condition out of its range; ``field`` names it, the message says what is allowed."""

    def __init__(self, field_name: str, value, allowed: str):
        super().__init__(f"{field_name} = {value!r}: {allowed}")
        self.field, self.value, self.allowed = field_name, value, allowed


@dataclass(frozen=True)
class FlowConditions:
    """The flow through the cascade (perfect gas), validated at construction."""

    exit_mach: float = 0.8
    """Isentropic exit Mach number M2is, 0 < M2is <= 1.3 (``solver.gas.EXIT_MACH_MAX``; the panel
    method and the boundary layer below 1) [-]."""
    gamma: float = 1.4
    """Ratio of specific heats, 1 < gamma <= 5/3 [-]."""
    total_pressure: float = 100000.0
    """Inlet total pressure p01 [Pa]."""
    total_temperature: float = 300.0
    """Inlet total temperature T01 [K]."""
    gas_constant: float = 287.0
    """Specific gas constant R [J/(kg K)]."""

    def __post_init__(self):
        checks = (
            ("exit_mach", 0.0 < self.exit_mach <= EXIT_MACH_MAX,
             f"expected 0 < exit_mach <= {EXIT_MACH_MAX:g} (transonic exits with a subsonic axial outflow; "
             f"the panel method and the boundary layer take exit_mach < 1 only)"),
            ("gamma", GAMMA_MIN < self.gamma <= GAMMA_MAX,
             f"expected {GAMMA_MIN:g} < gamma <= {GAMMA_MAX:.6g} (perfect gas: monatomic at most)"),
            ("total_pressure", self.total_pressure > 0.0, "expected a pressure > 0 [Pa]"),
            ("total_temperature", self.total_temperature > 0.0, "expected a temperature > 0 [K]"),
            ("gas_constant", self.gas_constant > 0.0, "expected R > 0 [J/(kg K)]"),
        )
        for name, ok, allowed in checks:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and ok):
                raise FlowInputError(name, value, allowed)


@dataclass(frozen=True, eq=False)
class SurfaceInput:
    """Points of one blade surface from the leading edge to the trailing edge."""

    xy: np.ndarray
    """(N, 2) coordinates."""
    s: np.ndarray
    """(N,) arc length from the leading edge along the exact surface."""


@dataclass(frozen=True, eq=False)
class FlowProblem:
    """What a flow solver is asked: a cascade of blades and the flow through it."""

    suction: SurfaceInput
    pressure: SurfaceInput
    pitch: float
    """Blade spacing S (same unit as the points)."""
    inlet_angle: float
    """Inlet flow angle alpha1 [deg]."""
    exit_angle: float
    """Exit flow angle alpha2 [deg] of the design (or an estimate): a starting guess only."""
    conditions: FlowConditions

    def surfaces(self) -> dict[str, SurfaceInput]:
        return {"suction": self.suction, "pressure": self.pressure}


@dataclass(frozen=True, eq=False)
class SurfaceFlow:
    """The flow along one surface, leading edge to trailing edge."""

    x: np.ndarray
    y: np.ndarray
    s: np.ndarray
    """Arc length from the leading edge."""
    p_over_p01: np.ndarray
    """Static over inlet total pressure [-]."""
    mach_is: np.ndarray
    """Isentropic Mach number from p/p01 [-]."""
    extra: Mapping[str, np.ndarray] = field(default_factory=dict)
    """Further columns of this solver (the panel method's v_over_v1, v_over_v2, cp)."""

    def columns(self) -> dict[str, np.ndarray]:
        """Every column by name, the common ones first."""
        return {"x": self.x, "y": self.y, "s": self.s, "p_over_p01": self.p_over_p01, "mach_is": self.mach_is,
                **self.extra}


@dataclass(frozen=True)
class FlowSummary:
    """The figures of one flow solution a designer reads first."""

    solver: str
    converged: bool
    reason: str
    """Why the solver stopped."""
    iterations: int
    residual_drop: float | None
    """Orders of magnitude the residual fell (None for a direct solve)."""
    wall_s: float
    """Wall-clock time of the solve [s]."""
    cells: int
    """Cells of the mesh, or panels."""
    exit_flow_angle_deg: float
    exit_mach: float | None
    """Exit Mach number (mass-averaged at the outlet; None without a compressible estimate)."""
    mass_flow_error: float
    """(out - in) / in [-]."""
    loss: float
    """Mixed-out total-pressure loss coefficient (p01 - p02) / (p01 - p2) [-]."""
    within_range: bool = True
    """False when part of the answer is outside the method's range (see warnings)."""
    warnings: tuple[str, ...] = ()
    details: Mapping[str, Any] = field(default_factory=dict)
    """Solver-specific figures (factorisations, circulation, ...)."""

    def to_json(self) -> dict:
        data = asdict(self)
        data["warnings"] = list(self.warnings)
        data["details"] = dict(self.details)
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> FlowSummary:
        """The summary in ``data`` (summary.json, whose further keys are ignored); KeyError when a
        field is missing."""
        values = {f.name: data[f.name] for f in fields(cls)}
        return cls(**{**values, "warnings": tuple(values["warnings"]), "details": dict(values["details"])})


@dataclass(frozen=True, eq=False)
class FlowSolution:
    """A solved flow: its summary, the surface distributions and the solver's own result."""

    summary: FlowSummary
    surfaces: Mapping[str, SurfaceFlow]
    """"suction" and "pressure"."""
    result: Any
    """The solver's own result object (EulerResult, PanelResult), for its writers."""
    mesh: Any = None
    """The mesh it was solved on, if any."""
    passage: Any = None
    """The Euler solver's Passage of that mesh with its LU factors, when kept for the coupled boundary
    layer's warm solves (bladegen.app.run.sequencing.solve_ladder's ``keep_passage``); else None."""


@dataclass(frozen=True)
class SolveProgress:
    """Where an iterative solve stands, after one iteration."""

    iteration: int
    max_iterations: int
    """The solver's iteration cap."""
    residual: float
    """Residual relative to the first iteration's [-]."""


Progress = bool | Callable[[SolveProgress], None]
"""A solver's progress argument: show a progress bar (True), nothing (False), or call this."""


class FlowSolver(Protocol):
    """What the application needs of a flow solver (see the module docstring)."""

    needs_mesh: bool
    resolves_trailing_edge: bool
    settings_type: type
    settings_keys: tuple[str, ...]
    settings_choices: Mapping[str, tuple[str, ...]]
    outputs: tuple[str, ...]
    plot_outputs: tuple[str, ...]

    def solve(self, problem: FlowProblem, settings, mesh=None, progress: Progress = False) -> FlowSolution: ...

    def write(self, solution: FlowSolution, directory: Path, plots=lambda name: True) -> None: ...
