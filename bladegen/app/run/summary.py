"""summary.json, typed: the flow solution's summary and what a run adds to it.

A run writes the solver's :class:`solver.interface.FlowSummary` with the case name, the mesh
level, the trailing-edge closure of a coordinate blade and a hint for a flagged solution, then
(with [viscous]) the boundary layer's figures (bladegen.app.viscous.summary.ViscousSummary), or why
there are none (``boundary_layer_skipped``). ``to_json``
gives exactly that content, key order included; ``from_json`` reads a stored summary.json back.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from solver.interface import FlowSummary

from bladegen.app.viscous.summary import SKIPPED_KEY, ViscousSummary



@dataclass(frozen=True)
class ClosureNote:
    """The trailing-edge closure a solution was computed on (bladegen.closure.Closure)."""

    kind: str
    """"rounded" or "blunt"."""
    length_ratio: float
    """Wedge length over the trailing-edge thickness [-]."""
    thickness: float
    """Trailing-edge thickness where the flow leaves it [b]."""
    automatic: bool
    """True when the closure is the default, not the case's choice."""

    def to_json(self) -> dict:
        return {"kind": self.kind, "length_ratio": self.length_ratio, "thickness": self.thickness,
                "automatic": self.automatic}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ClosureNote:
        return cls(data["kind"], data["length_ratio"], data["thickness"], data["automatic"])


@dataclass(frozen=True)
class RunSummary:
    """One run's summary.json."""

    flow: FlowSummary
    case: str
    level: str
    """Mesh level of the run (also for the panel method, which reads its point count)."""
    trailing_edge_closure: ClosureNote | None = None
    hint: str | None = None
    """What to change when the solution is flagged (a rounded trailing edge), if known."""
    viscous: ViscousSummary | None = None
    """The boundary layers' figures; None without [viscous] or when none could be computed."""
    viscous_skipped: str | None = None
    """Why a run with [viscous] computed no boundary layers, if it did not."""

    @property
    def warnings(self) -> list[str]:
        """The flow solution's warnings, then the boundary layer's."""
        layers = [] if self.viscous is None else self.viscous.warnings
        return list(self.flow.warnings) + layers + ([self.viscous_skipped] if self.viscous_skipped else [])

    def to_json(self) -> dict:
        data = self.flow.to_json()
        data.update(case=self.case, level=self.level)
        if self.trailing_edge_closure is not None:
            data["trailing_edge_closure"] = self.trailing_edge_closure.to_json()
        if self.hint:
            data["hint"] = self.hint
        if self.viscous is not None:
            data.update(self.viscous.to_json())
        if self.viscous_skipped:
            data[SKIPPED_KEY] = self.viscous_skipped
        return data

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RunSummary:
        """The summary of a stored summary.json; KeyError when a field is missing."""
        closure = data.get("trailing_edge_closure")
        return cls(FlowSummary.from_json(data), data["case"], data["level"],
                   None if closure is None else ClosureNote.from_json(closure), data.get("hint"),
                   ViscousSummary.from_json(data) if "boundary_layer" in data else None, data.get(SKIPPED_KEY))
