"""The design logic behind the live page: a plain object, usable and tested without a browser.

A :class:`DesignSession` holds one case: its file as a tomlkit document (comments kept), the
current design (the TOML data, the validated case, the blade section) and the saved one, the
baseline every plot shows in grey. :meth:`~DesignSession.change` sets one value by key path;
the new data is validated by the case parser and the blade built before anything changes, so a
bad value leaves the session as it was and raises :class:`DesignError` with the reason for that
control. Changes are undone and redone; consecutive changes of one value within MERGE_SECONDS
(a slider being dragged) are one step. :meth:`~DesignSession.save` writes the case back in
place, :meth:`~DesignSession.save_as` into a new directory; nothing else is ever written. Euler
solves run in a warm background process (:mod:`.euler`), one design at a time, reused by design.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from bladegen.errors import CaseError
from bladegen.section import BladeSection
from bladegen.section_builder import build_section

from ..case import CASE_FILE, Case, parse_case, read_case_file
from ..key_paths import Key, format_key, parse_key
from bladegen.app.run.reuse import digest, input_file_digest
from .controls import Control, controls
from .document import CaseDocument, lookup, with_value
from .euler import LiveEulerAnswer, EulerRuns, EulerStatus
from .view import LiveView, PointsCache, design_figures, design_view

MERGE_SECONDS = 1.0
"""Changes of one value closer together than this are one undo step."""
ABSENT: Any = object()
"""The value of a key the case file does not hold."""


class DesignError(ValueError):
    """A change that was not made; ``key`` names the control, the message says why."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key


@dataclass(frozen=True, eq=False)
class Design:
    """One state of the case: its TOML data, validated, and its blade."""

    data: dict
    """The plain TOML data (not to be modified)."""
    case: Case
    section: BladeSection


@dataclass(frozen=True)
class Edit:
    """One undo step: the value at ``key`` before and after."""

    key: Key
    before: Any
    after: Any
    at: float
    """Clock time of the last change merged into this step [s]."""


def build_design(data: dict, source: str, directory: Path) -> Design:
    """Validate ``data`` and build its blade; raises the parser's or the geometry's ValueError."""
    case = parse_case(data, source, directory)
    return Design(data, case, build_section(case.blade, case.name, source))


def _reason(error: Exception, source: str) -> str:
    """The message of a parse or build error for the page (the file name left out)."""
    text = str(error).removeprefix(f"{source}: ")
    if isinstance(error, CaseError):
        return text
    return f"the blade cannot be built: {text}"


class DesignSession:
    """One case being designed (see the module docstring)."""

    def __init__(self, case_dir: str | Path, clock: Callable[[], float] = time.monotonic):
        self._clock = clock
        self._open(Path(case_dir).resolve())
        self._points = PointsCache()
        self.euler = EulerRuns()

    def _open(self, directory: Path) -> None:
        path = directory / CASE_FILE
        read_case_file(path)  # the case parser's messages for a missing, undecodable or malformed file
        self._document = CaseDocument.read(path)
        self.directory, self.source = directory, str(path)
        self.design = build_design(self._document.data(), self.source, directory)
        self._saved(self.design)
        self._undo: list[Edit] = []
        self._redo: list[Edit] = []

    def _saved(self, design: Design) -> None:
        self.baseline = design
        self._baseline_view: LiveView | None = None
        self._baseline_figures: tuple[tuple[str, str], ...] | None = None

    # -------------------------------------------------------------------------------- state

    @property
    def kind(self) -> str:
        """"spline" or "coordinates"."""
        return self.design.case.kind

    @property
    def modified(self) -> bool:
        """True when the design differs from the saved case."""
        return self.design.data != self.baseline.data

    def controls(self) -> tuple[Control, ...]:
        """The controls of the current design."""
        return controls(self.design.data, self.design.case.blade)

    def value(self, key: str) -> Any:
        """The current value at ``key`` (None when the case file does not hold it)."""
        return lookup(self.design.data, parse_key(key))

    def text(self) -> str:
        """The case file as it would be saved now."""
        return self._document.text()

    # -------------------------------------------------------------------------------- changes

    def change(self, key: str, value: Any) -> None:
        """Set ``key`` to ``value``; raises DesignError (and changes nothing) when the case would not
        validate or the blade not build."""
        try:
            path = parse_key(key)
        except ValueError as error:
            raise DesignError(key, str(error)) from None
        before = lookup(self.design.data, path, ABSENT)
        if before is not ABSENT and before == value and type(before) is type(value):
            return
        self._apply(path, value, key)
        now = self._clock()
        last = self._undo[-1] if self._undo else None
        if last is not None and last.key == path and now - last.at < MERGE_SECONDS:
            self._undo[-1] = Edit(path, last.before, value, now)
        else:
            self._undo.append(Edit(path, before, value, now))
        self._redo.clear()

    def _apply(self, path: Key, value: Any, key: str) -> None:
        """Validate and build the design with ``value`` at ``path``; then write it to the document."""
        try:
            design = build_design(with_value(self.design.data, path, value), self.source, self.directory)
        except (ValueError, ArithmeticError) as error:  # parser messages; geometry that cannot be built
            raise DesignError(key, _reason(error, self.source)) from None
        self._document.set(path, value)
        self.design = design

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def undo(self) -> str | None:
        """Undo the last change; the key it changed, or None when there is nothing to undo."""
        if not self._undo:
            return None
        edit = self._undo.pop()
        self._restore(edit.key, edit.before)
        self._redo.append(edit)
        return format_key(edit.key)

    def redo(self) -> str | None:
        """Redo the last undone change; its key, or None."""
        if not self._redo:
            return None
        edit = self._redo.pop()
        self._restore(edit.key, edit.after)
        self._undo.append(Edit(edit.key, edit.before, edit.after, -float("inf")))
        return format_key(edit.key)

    def _restore(self, path: Key, value: Any) -> None:
        """Put back a value this session had (it validated then, so it does now)."""
        if value is ABSENT:
            self._document.delete(path)
        else:
            self._document.set(path, value)
        self.design = build_design(self._document.data(), self.source, self.directory)

    # -------------------------------------------------------------------------------- views

    def evaluate(self) -> LiveView:
        """The view of the current design (safe to call from a thread while changes are made: it
        reads one design; the points cache belongs to the one thread that evaluates)."""
        design = self.design
        return design_view(design.case, design.section, self._points)

    def figures(self) -> tuple[tuple[str, str], ...]:
        """The key numbers of the current design's geometry report."""
        return design_figures(self.design.section)

    def baseline_view(self) -> LiveView:
        """The view of the saved case (computed once per save)."""
        if self._baseline_view is None:
            self._baseline_view = design_view(self.baseline.case, self.baseline.section, self._points)
        return self._baseline_view

    def baseline_figures(self) -> tuple[tuple[str, str], ...]:
        if self._baseline_figures is None:
            self._baseline_figures = design_figures(self.baseline.section)
        return self._baseline_figures

    # -------------------------------------------------------------------------------- files

    def save(self) -> Path:
        """Write the case file back in place (comments and layout kept); the new baseline."""
        path = self._document.write(self.directory)
        self._saved(self.design)
        return path

    def save_as(self, directory: str | Path) -> Path:
        """Write the case into ``directory`` (new, or without a case file) and go on there.

        A coordinate case's file goes along when it lies inside the case directory; otherwise
        the saved case names it by its absolute path."""
        target = Path(directory).expanduser().resolve()
        if (target / CASE_FILE).exists():
            raise DesignError("save_as", f"{target / CASE_FILE} exists: choose a directory without a case file")
        if target.exists() and not target.is_dir():
            raise DesignError("save_as", f"{target} is a file, not a directory")
        if self.design.case.blade.input_file is not None:
            self._carry_coordinates(target)
        path = self._document.write(target)
        self.directory, self.source = target, str(path)
        self.design = build_design(self._document.data(), self.source, target)
        self._saved(self.design)
        return path

    def _carry_coordinates(self, target: Path) -> None:
        written = self.design.data["blade"]["coordinates"]
        copy = (target / written).resolve()
        if copy.is_relative_to(target):
            copy.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(self.design.case.blade.coordinates, copy)
        else:
            self._document.set(("blade", "coordinates"), str(self.design.case.blade.coordinates))

    # -------------------------------------------------------------------------------- Euler

    def design_digest(self, level: str) -> str:
        """The digest of the current design and an Euler mesh level (the key of its result)."""
        return digest("live-euler", self.design.data, level, input_file_digest(self.design.case.blade))

    def run_euler(self, level: str) -> EulerStatus:
        """Start the Euler solve of the current design at ``level`` (a finished one is reused)."""
        return self.euler.start(self.design_digest(level), self.design.data, self.source, self.directory, level)

    def euler_result(self, level: str) -> LiveEulerAnswer | None:
        """The Euler result of the current design at ``level``, if it has been solved."""
        return self.euler.result(self.design_digest(level))

    def close(self) -> None:
        """End the session's running Euler solve, if any, and its worker process."""
        self.euler.close()
