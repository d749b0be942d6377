"""Design variables: numeric inputs of a case file named by key path, with bounds.

A key path names one number in the parsed TOML data of ``case.toml``: table keys joined by
dots, list elements by ``[i]``, e.g. ``suction.start_angle``, ``suction.nodes[0][1]``,
``leading_edge.suction.construction_point[1]``, ``flow.exit_mach``. A candidate design is the
case's data with the variables set to new values (:meth:`DesignSpace.apply`), validated again by
:func:`bladegen.app.case.parse_case`; the written result keeps the file's comments and layout
(:func:`write_values`, with tomlkit).

Validation, once, when a space is built (:func:`design_space`): the path must exist in the case
file and hold a number; lo < hi; both bounds must be accepted by the case parser itself (so each
key's own range, e.g. root_thickness in (0, 1), is defined once, by the parser); for a
``shape`` space (``bladegen optimise``) the key must be a blade-shape input that is not fixed:
the cascade (angles, CL or pitch, throat, stagger), the trailing-edge angles and points and the
throat node stay as they are, so the throat and the flow turning are kept by construction.
"""

from __future__ import annotations

import copy
import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bladegen.errors import CaseError
from bladegen.spec import throat_index
from bladegen.tables import toml_repr

from bladegen.app.case import parse_case
from bladegen.app.key_paths import Key, format_key, parse_key

SHAPE_TABLES = ("leading_edge", "suction", "pressure", "trailing_edge")
"""Tables whose numbers an optimisation may vary (the blade shape)."""
FIXED_KEYS = {
    ("suction", "end_angle"): "the suction-side trailing-edge angle beta_sr (the trailing-edge wedge)",
    ("pressure", "end_angle"): "the pressure-side trailing-edge angle beta_pr (the trailing-edge wedge)",
    ("suction", "trailing_edge"): "the suction-side trailing-edge point",
    ("pressure", "trailing_edge"): "the pressure-side trailing-edge point",
    ("suction", "throat_node"): "the throat node",
}
"""Blade-shape keys that an optimisation keeps, with what they are."""
WRITTEN_DIGITS = 6
"""Significant digits of the values written into a case file (and evaluated: a candidate is
rounded before it is built, so the written case is exactly the design that was evaluated)."""


def parse_key_path(path: str, source: str = "") -> Key:
    """``"suction.nodes[0][1]"`` -> ``("suction", "nodes", 0, 1)`` (bladegen.app.key_paths);
    CaseError naming the design variable if malformed."""
    try:
        return parse_key(path)
    except ValueError as error:
        raise CaseError(f"{source}: design variable {path!r}: {error}") from None


def lookup(data: Any, parts: Sequence[str | int], source: str, path: str) -> Any:
    """The value at ``parts`` in ``data``; CaseError naming the first part that does not resolve."""
    node = data
    for depth, part in enumerate(parts):
        where = format_key(parts[:depth]) or "the top level"
        if isinstance(part, int):
            if not isinstance(node, list) or part >= len(node):
                size = f"a list of {len(node)}" if isinstance(node, list) else "not a list"
                raise CaseError(f"{source}: design variable {path!r}: {where} is {size}; index [{part}] "
                                f"does not exist")
        elif not isinstance(node, Mapping) or part not in node:
            keys = list(node) if isinstance(node, Mapping) else []
            close = difflib.get_close_matches(part, keys, n=1)
            hint = f'; did you mean "{format_key([*parts[:depth], close[0]])}"?' if close else ""
            raise CaseError(f"{source}: design variable {path!r}: no key {part!r} in {where} of the case "
                            f"file{hint} (a variable must name a number written in the case file)")
        node = node[part]
    return node


def assign(data: Any, parts: Sequence[str | int], value: Any) -> None:
    """Set the value at ``parts`` (which must resolve) in place."""
    node = data
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value


def rounded(value: float) -> float:
    """``value`` to WRITTEN_DIGITS significant digits."""
    return float(f"{value:.{WRITTEN_DIGITS}g}")


@dataclass(frozen=True)
class Variable:
    """One design variable: a number of the case file and its range."""

    path: str
    """Key path as written, e.g. ``suction.nodes[0][1]``."""
    parts: tuple[str | int, ...]
    lower: float
    upper: float
    initial: float
    """The value in the case file."""
    integer: bool = False
    """True for a key the case parser accepts only as an integer (e.g. mesh.surface_points)."""

    def value(self, x: float) -> int | float:
        """The number written for ``x``: rounded to an integer, or to WRITTEN_DIGITS digits."""
        return int(round(x)) if self.integer else rounded(float(x))


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """Variables over a case's parsed TOML data."""

    variables: tuple[Variable, ...]
    data: Mapping[str, Any]
    """The case file's parsed TOML data (never modified)."""
    source: str
    directory: Path

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(v.path for v in self.variables)

    @property
    def lower(self) -> np.ndarray:
        return np.array([v.lower for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        return np.array([v.upper for v in self.variables])

    @property
    def initial(self) -> np.ndarray:
        return np.array([v.initial for v in self.variables])

    def values(self, x: Sequence[float]) -> dict[str, int | float]:
        """Key path -> the number written for each variable of the vector ``x``."""
        return {v.path: v.value(xi) for v, xi in zip(self.variables, x)}

    def apply(self, x: Sequence[float]) -> dict:
        """A copy of the case data with the variables set to ``x`` (rounded as written)."""
        data = copy.deepcopy(dict(self.data))
        for v, xi in zip(self.variables, x):
            assign(data, v.parts, v.value(xi))
        return data


def _rejection(data: Mapping, variable_parts, value, source: str, directory: Path) -> str | None:
    """The case parser's message when ``value`` at the variable is not allowed, else None."""
    trial = copy.deepcopy(dict(data))
    assign(trial, variable_parts, value)
    try:
        parse_case(trial, source, directory)
    except CaseError as error:
        return str(error).removeprefix(f"{source}: ")
    return None


def _fixed_reason(parts: tuple, data: Mapping) -> str | None:
    """Why the blade-shape key ``parts`` may not vary, or None when it may."""
    if parts[0] not in SHAPE_TABLES:
        return (f"[{parts[0]}] is not a blade-shape table; an optimisation varies numbers of "
                f"[{'], ['.join(SHAPE_TABLES)}] (the cascade's angles, CL or pitch, throat and stagger stay fixed)")
    if parts[:2] in FIXED_KEYS:
        return f"{FIXED_KEYS[parts[:2]]} is a fixed input: the trailing edge, the throat and the turning stay as designed"
    throat_node = data.get("suction", {}).get("throat_node", len(data.get("suction", {}).get("nodes", [])))
    if parts[:2] == ("suction", "nodes") and len(parts) > 2 and parts[2] == throat_index(throat_node):
        return (f"suction node P{throat_node} is placed on the throat circle by the throat solver (throat_node = "
                f"{throat_node}); its value in the file is only the starting guess, and the throat is fixed")
    return None


def design_space(data: Mapping[str, Any], bounds: Mapping[str, Sequence[float]], source: str, directory: Path,
                 shape_only: bool) -> DesignSpace:
    """The validated space of ``bounds`` (key path -> (lo, hi)) over the case ``data``.

    ``shape_only``: the variables of an optimisation (blade-shape keys that are not fixed,
    real-valued); otherwise any number of the case file (a sweep).
    """
    if not bounds:
        raise CaseError(f"{source}: no design variables: name at least one key path with its bounds")
    variables = []
    for path, (lo, hi) in bounds.items():
        parts = parse_key_path(path, source)
        label = f"design variable {path!r}"
        value = lookup(data, parts, source, path)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CaseError(f"{source}: {label}: the case file has {toml_repr(value)} there; a design variable "
                            f"must name a single number (for a point, name its element, e.g. {path}[1])")
        if shape_only:
            reason = _fixed_reason(parts, data)
            if reason:
                raise CaseError(f"{source}: {label}: not allowed: {reason}")
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise CaseError(f"{source}: {label}: bounds [{lo:g}, {hi:g}]: expected two finite numbers lo < hi")
        whole = isinstance(value, int)  # an integer in the file: whole bounds are tried as integers (a bound
        for bound in (lo, hi):          # of 0.0 for throat_node was "outside 0..3")
            trial = int(bound) if whole and float(bound).is_integer() else bound
            message = _rejection(data, parts, trial, source, directory)
            if message:
                raise CaseError(f"{source}: {label}: bound {bound:g} is outside the key's own range: {message}")
        integer = (whole and _rejection(data, parts, math.floor(lo) + 0.5, source, directory)
                   is not None and _rejection(data, parts, int(math.floor(lo)), source, directory) is None)
        if integer and shape_only:
            raise CaseError(f"{source}: {label}: an integer key; an optimisation varies real numbers")
        variables.append(Variable(path, parts, float(lo), float(hi), float(value), integer))
    return DesignSpace(tuple(variables), data, source, Path(directory))


def write_values(text: str, values: Mapping[str, int | float]) -> str:
    """The case file ``text`` with the numbers at the key paths of ``values`` replaced; its
    comments and layout are kept (tomlkit)."""
    import tomlkit

    document = tomlkit.parse(text)
    for path, value in values.items():
        assign(document, parse_key_path(path), value)
    return tomlkit.dumps(document)
