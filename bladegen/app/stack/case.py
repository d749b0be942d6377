"""A stacked blade: ``stack.toml`` read and validated, and the inputs of a section at any span.

Schema (lengths in ``unit``; every key but those marked optional is required)::

    name = "A2_stacked"          # optional; default the directory's name
    description = "..."          # optional
    base = "../A2"               # optional: the case that [[section]] tables override
    unit = "mm"                  # optional: length unit of the lengths here and of the CAD files
    stacking = "centroid"        # optional: centroid | leading_edge | trailing_edge
    [linear]                     # a linear cascade (z = span), or [annulus]: exactly one
    span = 60.0                  #   blade height
    [annulus]
    hub_radius = 200.0           #   r_hub < r_tip
    tip_radius = 300.0
    blade_count = 34             #   pitch S = 2 pi r / N replaces each section's pitch or CL
    [[section]]                  # two or more, hub (span = 0) to tip (span = 1)
    span = 0.0                   #   span fraction (z / height, or (r - r_hub) / (r_tip - r_hub))
    axial_chord = 40.0           #   b
    sweep = 0.0                  #   optional: axial offset of the stacking point
    lean = 0.0                   #   optional: tangential offset (r theta in an annulus)
    case = "hub"                 #   optional: this section's case directory, instead of base and set
    [section.set]                #   optional: base-case numbers replaced, by key path
    "cascade.exit_angle" = -65.2

Interpolation: every number of the blade tables ([cascade], [leading_edge], [suction],
[pressure], list elements included) and the section's axial_chord, sweep and lean are
interpolated over the span fraction by a piecewise-cubic Hermite interpolant with Fritsch-Carlson
slopes (scipy PchipInterpolator; linear between two sections): C1, through every given section
exactly, and monotone between neighbours, so no input leaves the range its two neighbouring
sections give it (a spline could overshoot an angle or a thickness). So a section at a given span
is that section's case, exactly. The throat node and strings must be the same in every
section, and every section must have the same keys and list lengths. In an annulus the pitch is
the annulus's, S = 2 pi r / N, in the section's axial chords: it replaces the section's pitch or
lift coefficient (the Zweifel coefficient then follows from the blade count).
"""

from __future__ import annotations

import copy
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator

from bladegen.errors import CaseError
from bladegen.parse import SPLINE_TABLES, is_coordinate_case
from bladegen.stacking import STACKING_POINTS
from bladegen.tables import POSITIVE, Table
from meshing.cad import UNITS

from bladegen.app.case import CASE_FILE, Case, parse_case, read_case_file
from bladegen.app.studies.variables import assign, lookup, parse_key_path
from bladegen.app.key_paths import format_key

STACK_FILE = "stack.toml"
TOP_KEYS = ("name", "description", "base", "unit", "stacking", "linear", "annulus", "section")
SECTION_KEYS = ("span", "axial_chord", "sweep", "lean", "case", "set")
INTERPOLATED_TABLES = tuple(t for t in SPLINE_TABLES if t != "search")
PLACEMENT_KEYS = ("axial_chord", "sweep", "lean")
FIXED_KEYS = ("throat_node",)
"""Blade inputs that are integers: the same in every section."""


@dataclass(frozen=True)
class Annulus:
    """An annular row: sections on cylinders about the x axis."""

    hub_radius: float
    tip_radius: float
    blade_count: int

    def radius(self, span: float) -> float:
        return self.hub_radius + span * (self.tip_radius - self.hub_radius)

    def pitch(self, span: float) -> float:
        """S = 2 pi r / N [unit]."""
        return 2.0 * math.pi * self.radius(span) / self.blade_count


@dataclass(frozen=True, eq=False)
class GivenSection:
    """One [[section]] of the stack file, resolved to its case data."""

    span: float
    placement: Mapping[str, float]
    """axial_chord, sweep and lean [unit]."""
    data: Mapping[str, Any]
    """The case file's data with the overrides set (its blade tables are what is interpolated)."""
    directory: Path
    label: str
    """How messages name it: 'stack.toml [[section]] 2 (span 0.5)'."""


@dataclass(frozen=True, eq=False)
class StackSpec:
    """A validated stack file."""

    name: str
    description: str
    directory: Path
    source: str
    unit: str
    stacking: str
    height: float | None
    """Blade height of a linear cascade [unit]; None for an annulus."""
    annulus: Annulus | None
    sections: tuple[GivenSection, ...]

    @property
    def spans(self) -> np.ndarray:
        return np.array([s.span for s in self.sections])

    def position(self, span: float) -> float:
        """z of a linear cascade's section, or the radius of an annular one [unit]."""
        return self.annulus.radius(span) if self.annulus else span * self.height


def _leaves(data: Any, path: tuple = ()) -> dict[tuple, Any]:
    """Every value that is not a table or a list, by key path."""
    if isinstance(data, Mapping):
        return {k: v for key, value in data.items() for k, v in _leaves(value, path + (key,)).items()}
    if isinstance(data, list):
        return {k: v for i, value in enumerate(data) for k, v in _leaves(value, path + (i,)).items()}
    return {path: data}


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


class Interpolator:
    """The blade inputs and the placement of a section at any span fraction (module docstring)."""

    def __init__(self, spec: StackSpec):
        self.spec = spec
        first = spec.sections[0]
        tables = [{t: s.data[t] for t in INTERPOLATED_TABLES if t in s.data} for s in spec.sections]
        leaves = [_leaves(t) for t in tables]
        for section, mine in zip(spec.sections[1:], leaves[1:]):
            missing = set(leaves[0]) ^ set(mine)
            if missing:
                key = format_key(min(missing, key=str))
                raise CaseError(f"{section.label}: its blade inputs differ in structure from {first.label}'s at "
                                f"{key!r} (every section needs the same keys and list lengths to be interpolated)")
        self.template = tables[0]
        self.curves: dict[tuple, PchipInterpolator] = {}
        spans = spec.spans
        for path, value in leaves[0].items():
            values = [leaf[path] for leaf in leaves]
            if all(v == value and type(v) is type(value) for v in values):
                continue
            if not all(_is_number(v) for v in values) or path[-1] in FIXED_KEYS:
                i = next(i for i, v in enumerate(values) if v != value)
                raise CaseError(f"{spec.sections[i].label}: {format_key(path)} = {values[i]!r} differs from "
                                f"{first.label}'s {value!r}; only real numbers are interpolated over the span (the "
                                f"throat node and strings must be the same in every section)")
            self.curves[path] = PchipInterpolator(spans, np.array(values, dtype=float))
        self.placement = {key: PchipInterpolator(spans, [s.placement[key] for s in spec.sections])
                          for key in PLACEMENT_KEYS}

    def blade_data(self, span: float) -> dict[str, Any]:
        """The blade tables at ``span`` (the given section's own values at a given span)."""
        data = copy.deepcopy(self.template)
        given = np.nonzero(np.isclose(self.spec.spans, span, rtol=0.0, atol=1e-12))[0]
        for path, curve in self.curves.items():
            value = lookup(self.spec.sections[given[0]].data, path, "", "") if given.size else float(curve(span))
            assign(data, path, value)
        if self.spec.annulus is not None:  # the pitch of the annulus, in this section's axial chords
            cascade = data["cascade"]
            cascade.pop("lift_coefficient", None)
            cascade["pitch"] = self.spec.annulus.pitch(span) / self.placement_at(span)["axial_chord"]
        return data

    def placement_at(self, span: float) -> dict[str, float]:
        given = np.nonzero(np.isclose(self.spec.spans, span, rtol=0.0, atol=1e-12))[0]
        if given.size:
            return dict(self.spec.sections[given[0]].placement)
        return {key: float(curve(span)) for key, curve in self.placement.items()}

    def case(self, span: float, label: str) -> Case:
        """The section at ``span`` as a validated case (its blade tables; the defaults elsewhere)."""
        return parse_case({"name": label, **self.blade_data(span)}, label, self.spec.directory)


def _section_data(t: Table, base: Mapping | None, base_dir: Path | None, directory: Path, label: str) -> tuple[dict, Path]:
    if "case" in t.data:
        if "set" in t.data:
            t.fail("set", t.data["set"], "not allowed with case: a section is either its own case directory or "
                                         "the base case with numbers set")
        case_dir = (directory / t.string("case")).resolve()
        data = read_case_file(case_dir / CASE_FILE)
    else:
        if base is None:
            t.fail("case", None, 'missing: give the section a case directory (case = "...") or the stack file a '
                                 'base case (base = "...") whose numbers [section.set] replaces')
        data, case_dir = copy.deepcopy(dict(base)), base_dir
        overrides = t.table("set", required=False)
        for key, value in overrides.data.items():
            try:
                parts = parse_key_path(key, f"{label} [section.set]")
                old = lookup(data, parts, f"{label} [section.set]", key)
            except CaseError as error:  # design_space's messages name a "design variable": here it is a key
                raise CaseError(str(error).replace("design variable", "key")) from None
            if not _is_number(value) or not _is_number(old):
                overrides.fail(key, value, f"only numbers of the base case are set here (the base has {old!r})")
            assign(data, parts, value)
    if is_coordinate_case(data):
        raise CaseError(f"{label}: its case reads the blade from a coordinate file; a stack interpolates the "
                        f"inputs of designed blades ([cascade], [leading_edge], [suction], [pressure])")
    return data, case_dir


def parse_stack(data: Mapping[str, Any], source: str, directory: Path) -> StackSpec:
    """Validate the TOML ``data`` of a stack file ``source`` in ``directory``."""
    top = Table(data, (), source)
    directory = Path(directory).resolve()
    top.check_keys(TOP_KEYS)
    unit = top.choice("unit", tuple(UNITS), "mm")
    stacking = top.choice("stacking", STACKING_POINTS, "centroid")
    kind = top.exactly_one("linear", "annulus", "the blade row ([linear] span, or [annulus] radii and blade count)")
    height, annulus = None, None
    row = top.table(kind)
    if kind == "linear":
        row.check_keys(("span",))
        height = row.number("span", POSITIVE)
    else:
        row.check_keys(("hub_radius", "tip_radius", "blade_count"))
        hub, tip = row.number("hub_radius", POSITIVE), row.number("tip_radius", POSITIVE)
        if not hub < tip:
            row.fail("tip_radius", tip, f"must exceed hub_radius = {hub:g} (the tip is outside the hub)")
        annulus = Annulus(hub, tip, row.integer("blade_count", 1))
    base, base_dir = None, None
    if "base" in data:
        base_dir = (directory / top.string("base")).resolve()
        base = read_case_file(base_dir / CASE_FILE)
    entries = data.get("section")
    if not isinstance(entries, list) or len(entries) < 2:
        top.fail("section", entries, "expected two or more [[section]] tables, hub (span = 0) to tip (span = 1)")
    sections = []
    for i, entry in enumerate(entries, start=1):
        t = Table(entry, ("section",), f"{source} [[section]] {i}")
        t.check_keys(SECTION_KEYS)
        span = t.number("span", None)
        label = f"{source} [[section]] {i} (span {span:g})"
        placement = {"axial_chord": t.number("axial_chord", POSITIVE), "sweep": t.number("sweep", None, 0.0),
                     "lean": t.number("lean", None, 0.0)}
        case_data, case_dir = _section_data(t, base, base_dir, directory, label)
        sections.append(GivenSection(span, placement, case_data, case_dir, label))
    spans = [s.span for s in sections]
    if spans[0] != 0.0 or spans[-1] != 1.0 or any(b <= a for a, b in pairwise(spans)):
        raise CaseError(f"{source}: [[section]] spans {spans}: they must rise strictly from 0 (hub) to 1 (tip), "
                        f"in the order of the tables")
    return StackSpec(top.string("name", directory.name), top.string("description", "", empty=True), directory,
                     source, unit, stacking, height, annulus, tuple(sections))


def load_stack(stack_dir: str | Path) -> StackSpec:
    """Read and validate ``stack_dir/stack.toml``."""
    directory = Path(stack_dir)
    path = directory / STACK_FILE
    source = str(path)
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except FileNotFoundError:
        raise CaseError(f"{source}: stack file not found (expected a directory containing {STACK_FILE})") from None
    except (OSError, UnicodeDecodeError) as error:
        raise CaseError(f"{source}: cannot read the stack file ({error})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError(f"{source}: TOML syntax error: {error}") from None
    return parse_stack(data, source, directory)
