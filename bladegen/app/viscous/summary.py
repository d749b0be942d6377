"""The boundary layers' part of summary.json, typed (RunSummary.viscous).

Per-surface figures are ``{"suction": ..., "pressure": ...}`` (None where there is none), x in
axial chords from the leading edge, theta and delta* in axial chords; ``boundary_layer`` is the
block of conditions, methods, loss terms, separations, warnings and the coupling's convergence
(``interaction``, None for the one-way march) as bladegen.app.viscous.inputs.ViscousResult.summary
writes it. ``to_json`` gives the keys in the order of SUMMARY_KEYS; ``from_json`` reads them back.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

SKIPPED_KEY = "boundary_layer_skipped"
"""summary.json's key for why a run computed no boundary layers (the solution has no edge velocity
where they need one: bladegen.app.viscous.inputs.EdgeVelocityUndefined)."""
PER_SURFACE = ("transition_x", "transition_kind", "transition_criterion", "separation_x", "theta_te",
               "delta_star_te")
"""The per-surface keys, in the file's order, before profile_loss and boundary_layer."""


@dataclass(frozen=True)
class ViscousSummary:
    """The boundary-layer figures of one run (module docstring)."""

    transition_x: Mapping[str, float | None]
    """Axial position of transition [b]."""
    transition_kind: Mapping[str, str | None]
    """"natural" or "separation-induced"."""
    transition_criterion: Mapping[str, str | None]
    separation_x: Mapping[str, float | None]
    """First separation upstream of the trailing-edge region [b]."""
    theta_te: Mapping[str, float]
    """Momentum thickness at the trailing edge [b]."""
    delta_star_te: Mapping[str, float]
    """Displacement thickness at the trailing edge [b]."""
    profile_loss: float
    """Mixed-out total-pressure loss coefficient Y = (p01 - p02)/(p01 - p2) [-]."""
    boundary_layer: Mapping[str, Any]
    """Conditions, methods, loss terms, separations, warnings, convergence and the coupling."""

    @property
    def reynolds(self) -> float:
        return self.boundary_layer["reynolds"]

    @property
    def turbulence_intensity(self) -> float:
        """Tu [%]."""
        return self.boundary_layer["turbulence_intensity"]

    @property
    def method(self) -> str:
        """"coupled (panel)" or "one-way march"."""
        return self.boundary_layer["interaction_method"]

    @property
    def converged(self) -> bool:
        """False when the march flagged a station or the coupling did not converge."""
        return self.boundary_layer["converged"]

    @property
    def interaction(self) -> Mapping[str, Any] | None:
        """The coupling's convergence, iterations, residual, drag and bubbles; None for the march."""
        return self.boundary_layer.get("interaction")

    @property
    def warnings(self) -> list[str]:
        return list(self.boundary_layer.get("warnings", []))

    def to_json(self) -> dict:
        return {**{key: dict(getattr(self, key)) for key in PER_SURFACE}, "profile_loss": self.profile_loss,
                "boundary_layer": dict(self.boundary_layer)}

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ViscousSummary:
        """The figures of a stored summary.json; KeyError when one is missing."""
        return cls(*(data[key] for key in PER_SURFACE), data["profile_loss"], data["boundary_layer"])
