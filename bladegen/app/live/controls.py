"""The controls of the page: one per design input of the case, grouped as in ``case.toml``.

A designed blade gets every input of Table 1 of the paper: the cascade (flow angles, CL or
pitch, o/S or o, stagger), the leading edge (construction angle, construction points, root
thicknesses), x and y of each listed node of both surfaces, their end angles and the curvature
at P1, and the suction surface's throat node; a coordinate blade gets its cascade and smoothing
inputs only. Both get the isentropic exit Mach number of ``[flow]``.

Each control carries a slider window: a neighbourhood of the value (``SPANS``) cut to the limits
the case's validation imports (the axial angle limit, the subsonic exit Mach, the smoothing and
closure ranges) and to the order of the nodes. Numeric entry is not bounded: a value outside
every limit goes to the parser, whose message the page shows next to the control.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from bladegen.parse import CLOSURE_LENGTHS, SMOOTHING, is_coordinate_case
from bladegen.spec import BladeSpec
from bladegen.tables import AXIAL, POSITIVE, Interval
from solver.gas import SUBSONIC_EXIT_MACH_MAX
from solver.interface import FlowConditions

from ..key_paths import Key, format_key
from .document import lookup


@dataclass(frozen=True)
class Span:
    """How far a slider reaches either side of a value, and its step."""

    half_width: float
    """Fixed half-width of the window (in the value's unit)."""
    relative: float
    """...or this fraction of |value|, whichever is larger."""
    step: float
    """Slider and spinner step."""
    allowed: Interval | None
    """The validation's own range of the value, when it can be imported."""


SPANS = {
    "angle": Span(10.0, 0.0, 0.1, AXIAL),
    "length": Span(0.1, 0.0, 0.001, None),
    "positive": Span(0.0, 0.5, 0.001, POSITIVE),
    "curvature": Span(1.0, 0.5, 0.01, None),
    "exit_mach": Span(0.2, 0.0, 0.01, Interval(0.0, SUBSONIC_EXIT_MACH_MAX)),  # the live panel view is subsonic
    "smoothing": Span(SMOOTHING.hi, 0.0, SMOOTHING.hi / 100, SMOOTHING),
    "closure": Span(CLOSURE_LENGTHS.hi, 0.0, 0.1, CLOSURE_LENGTHS),
}
"""Slider windows by kind of input (a UI choice; the limits themselves are the validation's)."""

_SPLINE_KEYS = {
    "cascade": {"inlet_angle": "angle", "exit_angle": "angle", "lift_coefficient": "positive",
                "pitch": "positive", "throat_ratio": "positive", "throat": "positive", "stagger": "angle"},
    "leading_edge": {"construction_angle": "angle"},
    "leading_edge.suction": {"construction_point": "point", "root_thickness": "positive"},
    "leading_edge.pressure": {"construction_point": "point", "root_thickness": "positive"},
    "suction": {"nodes": "nodes", "start_angle": "angle", "end_angle": "angle", "start_curvature": "curvature",
                "throat_node": "throat_node", "trailing_edge": "point"},
    "pressure": {"nodes": "nodes", "start_angle": "angle", "end_angle": "angle", "start_curvature": "curvature",
                 "trailing_edge": "point"},
    "flow": {"exit_mach": "exit_mach"},
}
_COORDINATE_KEYS = {
    "blade": {"smoothing": "smoothing", "trailing_edge_closure": "closure"},
    "cascade": {"inlet_angle": "angle", "exit_angle": "angle", "pitch": "positive"},
    "flow": {"exit_mach": "exit_mach"},
}
ALWAYS = {("flow", "exit_mach"): FlowConditions.exit_mach, ("blade", "smoothing"): 0.0}
"""Inputs shown even when the case leaves them at their defaults (then this value)."""


@dataclass(frozen=True)
class Control:
    """One numeric input of the page."""

    key: str
    """Key path in the case file, e.g. ``suction.nodes[1][0]``."""
    group: str
    """The table it belongs to, e.g. ``leading_edge.suction``."""
    label: str
    value: float
    start: float
    """Slider window [start, end] (numeric entry may go beyond it)."""
    end: float
    step: float
    integer: bool = False


def _window(value: float, span: Span, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, float]:
    """The slider window about ``value``, inside (lo, hi) and the span's allowed range (by a step)."""
    reach = max(span.half_width, span.relative * abs(value))
    if span.allowed is not None:
        lo, hi = max(lo, span.allowed.lo), min(hi, span.allowed.hi)
    start = max(value - reach, lo + span.step) if math.isfinite(lo) else value - reach
    end = min(value + reach, hi - span.step) if math.isfinite(hi) else value + reach
    start = _tidy(math.ceil(start / span.step - 1e-9) * span.step)
    end = _tidy(math.floor(end / span.step + 1e-9) * span.step)
    return min(start, value), max(end, value)


def _tidy(x: float) -> float:
    """``x`` to 12 significant digits: a whole number of steps without the float noise."""
    return float(f"{x:.12g}")


def _number(key: Key, group: str, label: str, value: float, kind: str, lo: float = -math.inf,
            hi: float = math.inf) -> Control:
    span = SPANS[kind]
    return Control(format_key(key), group, label, float(value), *_window(float(value), span, lo, hi), span.step)


def _point(key: Key, group: str, name: str, point: list,
           x_range: tuple[float, float] | None = None) -> Iterator[Control]:
    lo, hi = x_range or (-math.inf, math.inf)
    yield _number(key + (0,), group, f"{name} x", point[0], "length", lo, hi)
    yield _number(key + (1,), group, f"{name} y", point[1], "length")


def _nodes(key: Key, group: str, nodes: list, trailing_edge_x: float) -> Iterator[Control]:
    """x and y of each listed node P1..P(n-1); x stays between its neighbours (half-way)."""
    xs = [0.0] + [float(p[0]) for p in nodes] + [trailing_edge_x]
    for i, node in enumerate(nodes):
        x = xs[i + 1]
        yield from _point(key + (i,), group, f"P{i + 1}", node, (0.5 * (xs[i] + x), 0.5 * (x + xs[i + 2])))


def _inputs(data: Mapping[str, Any], blade: BladeSpec, table: str, key: str, kind: str) -> Iterator[Control]:
    path = tuple(table.split(".")) + (key,)
    value = lookup(data, path, ALWAYS.get((table, key)))
    if value is None or isinstance(value, bool):
        return
    if kind == "nodes":
        yield from _nodes(path, table, value, blade.surface(table).trailing_edge[0])
    elif kind == "point":
        yield from _point(path, table, key, value)
    elif kind == "throat_node":
        count = len(lookup(data, (table, "nodes"), []))
        yield Control(format_key(path), table, key, int(value), 0, count, 1, integer=True)
    else:
        yield _number(path, table, key, value, kind)


def controls(data: Mapping[str, Any], blade: BladeSpec) -> tuple[Control, ...]:
    """The controls of a case's TOML ``data`` (validated as ``blade``), tables in file order
    (``[flow]`` last when the case leaves it out)."""
    schema = _COORDINATE_KEYS if is_coordinate_case(data) else _SPLINE_KEYS
    tables = [t for t in _table_order(data) if t in schema] + [t for t in schema if t not in _table_order(data)]
    found = []
    for table in tables:
        given = lookup(data, tuple(table.split(".")), {})
        keys = [k for k in given if k in schema[table]] + [k for k in schema[table]
                                                           if k not in given and (table, k) in ALWAYS]
        for key in keys:
            found.extend(_inputs(data, blade, table, key, schema[table][key]))
    return tuple(found)


def _table_order(data: Mapping[str, Any], prefix: str = "") -> list[str]:
    """Dotted names of every table of ``data`` in file order (a table before its sub-tables)."""
    names = []
    for key, value in data.items():
        if isinstance(value, Mapping):
            names.append(prefix + key)
            names.extend(_table_order(value, prefix + key + "."))
    return names
