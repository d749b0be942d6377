"""A small library for validating TOML tables: every problem is one message naming the key.

:class:`Table` wraps one parsed TOML table with its key path and the file it came from; its
readers (``number``, ``angle``, ``integer``, ``point``, ``string``, ``choice``, ...) return
validated Python values or raise :class:`bladegen.errors.CaseError` with the key path, the value
as written in TOML and what is allowed (with a did-you-mean suggestion for unknown keys). The
geometry tables (:mod:`bladegen.parse`) and the application's tables (``bladegen.app.case``) are
both read through it.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np

from bladegen.angles import AXIAL_LIMIT, normalise_angle
from bladegen.errors import CaseError

MISSING: Any = object()
ANGLE_EXPECTED = "a number (degrees, on -180..180 or 0..360)"


def toml_value(value: Any):
    """A Python or NumPy value as a tomlkit item: a mapping as an inline table, a list or tuple
    as an array (at any depth, NumPy arrays too), a NumPy scalar as its Python value. Floats are written by repr,
    which reads back to the same float. Raises tomlkit's ConvertError for what TOML cannot hold
    (None, other objects)."""
    import tomlkit  # imported when a message or a file needs it, not with the case parser

    if isinstance(value, Mapping):
        table = tomlkit.inline_table()
        for key, item in value.items():
            table.append(str(key), toml_value(item))
        return table
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        array = tomlkit.array()
        for item in value:
            array.append(toml_value(item))
        return array
    return tomlkit.item(value.item() if isinstance(value, np.generic) else value)


def toml_repr(value: Any) -> str:
    """A value as it would be written in TOML (keys quoted where TOML needs it); a value TOML
    cannot hold as its str."""
    from tomlkit.exceptions import ConvertError

    try:
        return toml_value(value).as_string()
    except ConvertError:
        return str(value)


@dataclass(frozen=True)
class Interval:
    """An interval of allowed numbers."""

    lo: float
    hi: float = math.inf
    lo_closed: bool = False
    hi_closed: bool = False

    def __contains__(self, x: float) -> bool:
        above = x >= self.lo if self.lo_closed else x > self.lo
        below = x <= self.hi if self.hi_closed else x < self.hi
        return above and below

    def __str__(self) -> str:
        if self.hi == math.inf:
            return f"{'>=' if self.lo_closed else '>'} {self.lo:g}"
        left, right = "[" if self.lo_closed else "(", "]" if self.hi_closed else ")"
        return f"in {left}{self.lo:g}, {self.hi:g}{right}"


POSITIVE = Interval(0.0)
AXIAL = Interval(-AXIAL_LIMIT, AXIAL_LIMIT)


class Table:
    """One TOML table under validation: its contents, its key path and the file it came from."""

    def __init__(self, data: Mapping[str, Any], path: tuple[str, ...], source: str):
        self.data, self.path, self.source = data, path, source

    def fail(self, key: str, value: Any, message: str, table: bool = False) -> NoReturn:
        """Raise the CaseError for ``key`` (a key, ``key[i]`` or, if ``table``, a sub-table)."""
        table = table or isinstance(value, dict)
        head = f"[{'.'.join(self.path + (key,))}]" if table else self._label(key)
        if value is MISSING:
            raise CaseError(f"{self.source}: {head} is missing: {message}")
        if table:
            raise CaseError(f"{self.source}: {head}: {message}")
        raise CaseError(f"{self.source}: {head} = {toml_repr(value)}: {message}")

    def _label(self, key: str) -> str:
        return f"[{'.'.join(self.path)}] {key}" if self.path else key

    def reject(self, key: str, allowed: Iterable[str], hint: str = "") -> NoReturn:
        """Raise the unknown-key error for ``key``, suggesting the closest allowed key."""
        allowed = list(allowed)
        close = difflib.get_close_matches(key, allowed, n=1)
        suggestion = f'; did you mean "{close[0]}"?' if close else ""
        what = "table" if isinstance(self.data[key], dict) else "key"
        listed = f"allowed here: {', '.join(allowed)}" if allowed else "this table takes no keys"
        self.fail(key, self.data[key], hint or f"unknown {what}{suggestion} ({listed})")

    def check_keys(self, allowed: Iterable[str], misplaced: Mapping[str, str] | None = None) -> None:
        """Reject every key not in ``allowed``; ``misplaced`` maps known-but-forbidden keys to why."""
        allowed = tuple(allowed)
        for key in self.data:
            if key not in allowed:
                self.reject(key, allowed, (misplaced or {}).get(key, ""))

    def table(self, key: str, required: bool = True) -> Table:
        """Sub-table ``key``; an empty one when it is optional and absent."""
        value = self.data.get(key, MISSING)
        if value is MISSING:
            if required:
                self.fail(key, MISSING, "this table is required", table=True)
            value = {}
        if not isinstance(value, dict):
            self.fail(key, value, "expected a table")
        return Table(value, self.path + (key,), self.source)

    def absent(self, key: str, default: Any, expected: str) -> Any:
        """``default`` for an absent key; an error if the key is required (no default)."""
        if default is MISSING:
            self.fail(key, MISSING, f"expected {expected}")
        return default

    # values -------------------------------------------------------------------------------

    def as_number(self, label: str, value: Any, interval: Interval | None = None,
                  expected: str | None = None) -> float:
        """A finite real number in ``interval`` (bool and strings are not numbers)."""
        expected = expected or ("a number" + (f" {interval}" if interval else ""))
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(label, value, f"expected {expected}")
        try:
            x = float(value)
        except OverflowError:
            x = math.inf
        if not math.isfinite(x):
            self.fail(label, value, f"not finite; expected {expected}")
        if interval is not None and x not in interval:
            self.fail(label, value, f"out of range; expected {expected}")
        return x

    def as_angle(self, label: str, value: Any) -> float:
        """An angle [deg] normalised to (-180, 180] (bladegen.angles), strictly within (-90, 90)."""
        angle = normalise_angle(self.as_number(label, value, Interval(-180.0, 360.0, True, True), ANGLE_EXPECTED))
        if angle not in AXIAL:
            self.fail(label, value, f"normalised to {angle:g} deg, but angles of an axial machine must "
                                    f"lie strictly within (-{AXIAL_LIMIT:g}, {AXIAL_LIMIT:g}) "
                                    f"(on 0..360: below 90 or above 270)")
        return angle

    def as_integer(self, label: str, value: Any, lo: int, hi: int | None = None) -> int:
        """An integer in lo..hi (hi None: no upper bound)."""
        expected = f"an integer >= {lo}" if hi is None else f"an integer in {lo}..{hi}"
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(label, value, f"expected {expected}")
        if value < lo or (hi is not None and value > hi):
            self.fail(label, value, f"out of range; expected {expected}")
        return value

    def as_point(self, label: str, value: Any, x_interval: Interval | None = None,
                 y_interval: Interval | None = None) -> tuple[float, float]:
        """A pair [x, y] of finite numbers [b], x in ``x_interval`` and y in ``y_interval``."""
        expected = "a point [x, y] of two finite numbers"
        if not isinstance(value, list) or len(value) != 2:
            self.fail(label, value, f"expected {expected}")
        if any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v)
               for v in value):
            self.fail(label, value, f"expected {expected}")
        x, y = float(value[0]), float(value[1])
        if x_interval is not None and x not in x_interval:
            self.fail(label, value, f"point x out of range; expected x {x_interval}")
        if y_interval is not None and y not in y_interval:
            self.fail(label, value, f"point y out of range; expected y {y_interval}")
        return (x, y)

    # keys -----------------------------------------------------------------------------------

    def number(self, key: str, interval: Interval | None = None, default: Any = MISSING) -> float:
        """Number ``key`` (see :meth:`as_number`), or ``default`` when absent."""
        if key in self.data:
            return self.as_number(key, self.data[key], interval)
        return self.absent(key, default, "a number" + (f" {interval}" if interval else ""))

    def angle(self, key: str, default: Any = MISSING) -> float:
        """Angle ``key`` (see :meth:`as_angle`), or ``default`` when absent."""
        if key in self.data:
            return self.as_angle(key, self.data[key])
        return self.absent(key, default, ANGLE_EXPECTED)

    def integer(self, key: str, lo: int, hi: int | None = None, default: Any = MISSING) -> int:
        """Integer ``key`` in lo..hi, or ``default`` when absent."""
        if key in self.data:
            return self.as_integer(key, self.data[key], lo, hi)
        return self.absent(key, default, f"an integer >= {lo}")

    def point(self, key: str, x_interval: Interval | None = None,
              default: Any = MISSING, y_interval: Interval | None = None) -> tuple[float, float]:
        """Point ``key`` [x, y], or ``default`` when absent."""
        if key in self.data:
            return self.as_point(key, self.data[key], x_interval, y_interval)
        return self.absent(key, default, "a point [x, y]")

    def string(self, key: str, default: Any = MISSING, empty: bool = False) -> str:
        """String ``key`` (non-empty unless ``empty``), or ``default`` when absent."""
        if key not in self.data:
            return self.absent(key, default, "a string")
        value = self.data[key]
        if not isinstance(value, str) or not (empty or value.strip()):
            self.fail(key, value, f"expected a {'' if empty else 'non-empty '}string")
        return value

    def choice(self, key: str, choices: tuple[str, ...], default: str) -> str:
        """String ``key`` from ``choices``, or ``default`` when absent."""
        value = self.data.get(key, default)
        if value not in choices or not isinstance(value, str):
            close = difflib.get_close_matches(value, choices, n=1) if isinstance(value, str) else []
            suggestion = f'; did you mean "{close[0]}"?' if close else ""
            self.fail(key, value, f"expected one of {', '.join(map(toml_repr, choices))}{suggestion}")
        return value

    def positive_list(self, key: str, length: int, what: str) -> tuple[float, ...]:
        """List ``key`` of ``length`` positive numbers; all ones when absent."""
        value = self.data.get(key, [1.0] * length)
        if not isinstance(value, list) or len(value) != length:
            self.fail(key, value, f"expected a list of {length} numbers > 0 ({what})")
        return tuple(self.as_number(f"{key}[{i}]", v, POSITIVE) for i, v in enumerate(value))

    def exactly_one(self, a: str, b: str, what: str) -> str:
        """Which of keys ``a`` and ``b`` is given; exactly one must be."""
        given = [k for k in (a, b) if k in self.data]
        if len(given) == 2:
            raise CaseError(f"{self.source}: {self._label(a)} = {toml_repr(self.data[a])} and {b} = "
                            f"{toml_repr(self.data[b])}: give exactly one of {a} or {b} ({what}), not both")
        if not given:
            raise CaseError(f"{self.source}: {self._label(a)} / {b} is missing: "
                            f"give exactly one of {a} or {b} ({what})")
        return given[0]


def readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=np.float64)
    array.setflags(write=False)
    return array


def field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls))
