"""The case file: ``case.toml`` read and validated into a :class:`Case`.

A case is a blade source (:mod:`bladegen.spec`, read by :mod:`bladegen.parse`) plus what the
application does with it: the flow (``[flow]``), the passage mesh (``[mesh]``) and the flow
solver with its settings (``[solver]``, ``[solver.<name>]``), and the optional boundary-layer
analysis (``[viscous]``). Each limit is defined once by the package that owns it and imported
here: the flow conditions by ``solver.interface``, the mesh levels, element types and domain
lengths by ``meshing``, the solver names and their settings (with the registry names of fluxes,
limiters, ...) by ``solver.solvers``, the boundary-layer methods and ranges by
``solver.boundary_layer``. Every problem raises one :class:`bladegen.errors.CaseError` naming the
key path, the value and what is allowed.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

from bladegen.errors import CaseError
from bladegen.parse import blade_tables, parse_blade
from bladegen.points import MIN_CLUSTERED_POINTS
from bladegen.spec import BladeSpec
from bladegen.tables import MISSING, POSITIVE, Interval, Table, field_names, toml_repr
from meshing.cad import UNITS as CAD_UNITS
from meshing.passage import DOMAIN_LENGTHS
from meshing.sizing import ELEMENTS, LEVELS
from solver.boundary_layer import (
    LAMINAR,
    TRANSITION,
    TURBULENT,
    BoundaryLayerInputError,
    BoundaryLayerSettings,
    ViscousConditions,
)
from solver.boundary_layer.registry import load_all as load_boundary_layer_methods
from solver.interface import FlowConditions, FlowInputError
from solver.solvers import DEFAULT_SOLVER, SOLVERS

from bladegen.app.studies.spec import OptimiseSpec, SweepSpec, parse_optimise, parse_sweep

CASE_FILE = "case.toml"
APPLICATION_TABLES = ("name", "description", "flow", "mesh", "solver", "viscous", "optimise", "sweep", "cad")
MAX_SURFACE_POINTS = 4000
"""Largest [mesh] surface_points: 2 x 4000 points at the fine level already make a mesh of
millions of cells."""
MIN_SURFACE_POINTS = math.ceil(MIN_CLUSTERED_POINTS / min(s.points_factor for s in LEVELS.values()))
"""Smallest [mesh] surface_points: the coarsest level still gets bladegen.points.MIN_CLUSTERED_POINTS."""


@dataclass(frozen=True)
class MeshSpec:
    """Passage-mesh settings."""

    level: str = "medium"
    """Refinement level (meshing.sizing.LEVELS)."""
    elements: str = "tri"
    """Element type (meshing.sizing.ELEMENTS)."""
    upstream: float = 1.0
    """Inlet distance upstream of the leading edge [axial chords]."""
    downstream: float = 1.5
    """Outlet distance downstream of the trailing edge [axial chords]."""
    surface_points: int = 200
    """Points per blade surface at the medium level; the others scale by their points factor."""
    trailing_edge_refinement: float = 1.0
    """Cells of the fixed region behind the trailing edge (meshing.sizing.TrailingEdgeRegion) no
    larger than this fraction of the level's cap, 0 < f <= 1; 1: no region (transonic exits: 0.4)."""


@dataclass(frozen=True)
class CadSpec:
    """Length unit and size of the CAD files (blade.step, blade.iges; meshing.cad)."""

    unit: str = "mm"
    """Length unit of the CAD model (meshing.cad.UNITS)."""
    axial_chord: float | None = None
    """The axial chord in that unit; None: 1 for a designed blade (lengths in axial chords), the
    file's own axial chord for a coordinate blade (the file's numbers, leading edge at the origin)."""

    def scale(self, section) -> float:
        """CAD length per bladegen length (bladegen's are axial chords)."""
        if self.axial_chord is not None:
            return self.axial_chord
        frame = getattr(section, "frame", None)
        return 1.0 if frame is None else frame.axial_chord


@dataclass(frozen=True)
class SolverSpec:
    """The flow solver and the numerical settings of every solver (defaults where not given)."""

    name: str = DEFAULT_SOLVER
    """Solver name (solver.solvers.SOLVERS)."""
    settings: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """Solver name -> its validated settings object."""

    def settings_for(self, name: str):
        """The settings of solver ``name`` (its defaults when the case gives none)."""
        return self.settings.get(name) or SOLVERS.get(name).settings_type()


@dataclass(frozen=True)
class ViscousSpec:
    """The boundary-layer analysis on the inviscid solution (``[viscous]``)."""

    reynolds: float
    """Re = rho2 V2 b / mu2: axial chord b and the isentropic exit state 2 (the case's
    [flow] exit_mach from the inlet total state) [-]."""
    turbulence_intensity: float
    """Free-stream turbulence intensity Tu [%]."""
    settings: BoundaryLayerSettings = BoundaryLayerSettings()
    """Laminar method, transition criterion, turbulent closure and n_crit (registry names)."""
    base_pressure_coefficient: float = ViscousConditions.base_pressure_coefficient
    """Cpb = (pb - p2)/(p01 - p2) on a thick trailing edge's base [-] (Denton 1993)."""
    interaction: bool = True
    """The coupled viscous-inviscid solution (solver.interaction) where it applies (the panel
    method); False: the one-way march on the inviscid solution."""


VISCOUS_METHODS = {"laminar": LAMINAR, "transition": TRANSITION, "turbulent": TURBULENT}
VISCOUS_KEYS = ("reynolds", "turbulence_intensity", *VISCOUS_METHODS, "n_crit", "base_pressure_coefficient",
                "interaction")
N_CRIT_TRANSITION = "en"
"""The transition criterion that reads n_crit."""


@dataclass(frozen=True, eq=False)
class Case:
    """A validated case."""

    name: str
    """Case name; default the case directory's name."""
    description: str
    """Free text."""
    directory: Path
    """Absolute case directory."""
    source: str
    """The case file as named in messages."""
    blade: BladeSpec
    """The blade source: spline parameters or a coordinate file."""
    flow: FlowConditions
    """Flow conditions."""
    mesh: MeshSpec
    """Mesh settings."""
    solver: SolverSpec
    """Solver choice and settings."""
    viscous: ViscousSpec | None = None
    """The boundary-layer analysis; None without a [viscous] table."""
    optimise: OptimiseSpec | None = None
    """The [optimise] table (bladegen.app.studies.spec), if any."""
    sweep: SweepSpec | None = None
    """The [sweep] table (bladegen.app.studies.spec), if any."""
    cad: CadSpec = CadSpec()
    """Unit and size of the CAD files ([cad])."""

    @property
    def kind(self) -> str:
        """"spline" or "coordinates"."""
        return self.blade.kind


def _parse_flow(t: Table) -> FlowConditions:
    t.check_keys(field_names(FlowConditions))
    defaults = FlowConditions()
    values = {name: t.number(name, None, getattr(defaults, name)) for name in field_names(FlowConditions)}
    try:
        return FlowConditions(**values)
    except FlowInputError as error:
        t.fail(error.field, t.data[error.field], f"out of range; {error.allowed}")


def _parse_mesh(t: Table) -> MeshSpec:
    t.check_keys(field_names(MeshSpec))
    lengths = Interval(*DOMAIN_LENGTHS, lo_closed=True, hi_closed=True)
    return MeshSpec(level=t.choice("level", tuple(LEVELS), MeshSpec.level),
                    elements=t.choice("elements", ELEMENTS, MeshSpec.elements),
                    upstream=t.number("upstream", lengths, MeshSpec.upstream),
                    downstream=t.number("downstream", lengths, MeshSpec.downstream),
                    surface_points=t.integer("surface_points", MIN_SURFACE_POINTS, MAX_SURFACE_POINTS,
                                             default=MeshSpec.surface_points),
                    trailing_edge_refinement=t.number("trailing_edge_refinement", Interval(0.0, 1.0, hi_closed=True),
                                                      MeshSpec.trailing_edge_refinement))


def _parse_cad(t: Table) -> CadSpec:
    t.check_keys(field_names(CadSpec))
    return CadSpec(unit=t.choice("unit", tuple(CAD_UNITS), CadSpec.unit),
                   axial_chord=t.number("axial_chord", POSITIVE, None))


def _setting(t: Table, key: str, default: Any, choices: tuple[str, ...] | None) -> Any:
    """One solver setting, typed like its default (bool, int, float, str or None -> float)."""
    if choices is not None:
        return t.choice(key, choices, default)
    value = t.data[key]
    if isinstance(default, bool):
        if not isinstance(value, bool):
            t.fail(key, value, "expected true or false")
        return value
    if isinstance(default, int):
        return t.integer(key, 1)
    if isinstance(default, str):
        return t.string(key)
    return t.number(key, POSITIVE)


def _parse_solver_settings(t: Table, name: str):
    solver = SOLVERS.get(name)
    t.check_keys(solver.settings_keys)
    defaults = solver.settings_type()
    values = {key: _setting(t, key, getattr(defaults, key), solver.settings_choices.get(key))
              for key in solver.settings_keys if key in t.data}
    try:
        return solver.settings_type(**values)
    except ValueError as error:  # the settings' own range checks (e.g. cfl_max >= cfl_start)
        key = next((k for k in values if str(error).startswith(k)), next(iter(values)))
        t.fail(key, t.data[key], f"not allowed: {error}")


def _parse_solver(t: Table) -> SolverSpec:
    names = tuple(SOLVERS.names())
    t.check_keys(("name",) + names)
    settings = {name: _parse_solver_settings(t.table(name), name) for name in names if name in t.data}
    return SolverSpec(name=t.choice("name", names, DEFAULT_SOLVER), settings=MappingProxyType(settings))


def _parse_viscous(t: Table, flow: FlowConditions) -> ViscousSpec:
    """[viscous]: the types here, the ranges by solver.boundary_layer's own validated inputs (the
    limits live there). The settings are built as they will be used; the conditions are tried
    with the case's keys and [flow], and neutral values of the fields the flow solution supplies
    later (pitch, exit angle), which cannot fail."""
    t.check_keys(VISCOUS_KEYS)
    load_boundary_layer_methods()
    defaults = BoundaryLayerSettings()
    methods = {key: t.choice(key, tuple(registry.names()), getattr(defaults, key))
               for key, registry in VISCOUS_METHODS.items()}
    n_crit = t.number("n_crit", None, None)
    if n_crit is not None and methods["transition"] != N_CRIT_TRANSITION:
        t.fail("n_crit", t.data["n_crit"], f'only the e^N criterion reads it: set transition = "{N_CRIT_TRANSITION}" '
                                           f'or remove n_crit (transition = "{methods["transition"]}")')
    numbers = {key: t.number(key, None, default) for key, default in (
        ("reynolds", MISSING), ("turbulence_intensity", MISSING),
        ("base_pressure_coefficient", ViscousSpec.base_pressure_coefficient))}
    try:
        settings = BoundaryLayerSettings(**methods, n_crit=n_crit)
        ViscousConditions(**numbers, exit_mach=flow.exit_mach, pitch=1.0, exit_angle=0.0, gamma=flow.gamma,
                          total_temperature=flow.total_temperature)
    except BoundaryLayerInputError as error:
        given = {**numbers, "n_crit": n_crit}
        key = next((k for k in given if str(error).startswith(f"{k}=")), None)
        if key is None:  # a [flow] value outside the boundary layer's range (total_temperature < 1 K)
            raise CaseError(f"{t.source}: [flow] {error}, which the boundary layer ([viscous]) needs") from None
        t.fail(key, t.data[key], str(error).removeprefix(f"{key}={given[key]!r} "))
    interaction = t.data.get("interaction", ViscousSpec.interaction)
    if not isinstance(interaction, bool):
        t.fail("interaction", interaction, "expected true (the coupled viscous-inviscid solution) or false (the "
                                           "one-way march)")
    return ViscousSpec(numbers["reynolds"], numbers["turbulence_intensity"], settings,
                       numbers["base_pressure_coefficient"], interaction)


def parse_case(data: Mapping[str, Any], source: str, directory: Path) -> Case:
    """Validate the parsed TOML ``data`` of a case whose file is ``source`` in ``directory``."""
    top = Table(data, (), source)
    directory = Path(directory).resolve()
    tables, misplaced = blade_tables(data)
    top.check_keys(APPLICATION_TABLES + tables, misplaced)
    flow = _parse_flow(top.table("flow", required=False))
    viscous = _parse_viscous(top.table("viscous"), flow) if "viscous" in data else None
    optimise = parse_optimise(top.table("optimise", required=False))
    if optimise is not None and "loss" in optimise.objective and viscous is None:
        top.table("optimise").table("objective").fail(
            "loss", optimise.objective["loss"], "the loss term needs the boundary layers: add a [viscous] table "
                                                "(reynolds, turbulence_intensity)")
    sweep = parse_sweep(top.table("sweep", required=False))
    case = Case(name=top.string("name", directory.name), description=top.string("description", "", empty=True),
                directory=directory, source=source, blade=parse_blade(top, directory), flow=flow,
                mesh=_parse_mesh(top.table("mesh", required=False)),
                solver=_parse_solver(top.table("solver", required=False)),
                viscous=viscous, optimise=optimise, sweep=sweep, cad=_parse_cad(top.table("cad", required=False)))
    _check_key_paths(data, [*(optimise.variables if optimise else ()), *(sweep.vary if sweep else ())], source)
    return case


def _check_key_paths(data: Mapping[str, Any], paths: list[str], source: str) -> None:
    """Every key path of [optimise.variables] and [sweep.vary] names a number of the case file, for
    every command (a typo was seen only by `bladegen optimise`); their bounds are tried by the
    study itself (bladegen.app.studies.variables)."""
    from bladegen.app.studies.variables import lookup, parse_key_path

    for path in paths:
        lookup(data, parse_key_path(path, source), source, path)


def read_case_file(path: Path) -> dict:
    """The TOML data of a case file (a UTF-8 byte-order mark is allowed); raises CaseError."""
    source = str(path)
    if path.is_dir():
        raise CaseError(f"{source}: a directory, not a case file; {CASE_FILE} must be a TOML file")
    try:
        raw = path.read_bytes()
    except (FileNotFoundError, NotADirectoryError, IsADirectoryError):
        raise CaseError(f"{source}: case file not found (expected a case directory containing "
                        f"{CASE_FILE})") from None
    except OSError as error:
        raise CaseError(f"{source}: cannot read the case file ({error.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CaseError(f"{source}: not UTF-8 text ({exc})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{source}: TOML syntax error: {exc}") from None


def load_case(case_dir: str | Path) -> Case:
    """Read and validate ``case_dir/case.toml``."""
    directory = Path(case_dir)
    if directory.is_file():
        raise CaseError(f"{directory}: a file; give the case directory that holds {CASE_FILE} "
                        f"({directory.parent if directory.name == CASE_FILE else 'its folder'})")
    path = directory / CASE_FILE
    return parse_case(read_case_file(path), str(path), directory)


__all__ = ["CASE_FILE", "CadSpec", "Case", "CaseError", "MeshSpec", "SolverSpec", "ViscousSpec", "load_case", "parse_case",
           "toml_repr"]
