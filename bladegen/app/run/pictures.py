"""Which pictures a command draws: all of them, the key ones of a run, or none.

Pictures cost more than tables (a figure is 0.1-0.3 s to draw; a mesh of 20k cells more), so a
run draws the ones a designer reads after every solve, and the secondary ones (the mesh, the
cubic-versus-quartic comparison) are drawn by their own commands (``bladegen mesh``,
``bladegen design``) or on request (``--all-plots``). Scripts and sweeps ask for none
(``--no-plots``).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

KEY_PLOTS = frozenset({"cascade.png", "curvature.png", "mach_surface.png", "mach_contours.png", "convergence.png",
                       "boundary_layer.png"})
MODES = ("all", "key", "none")


@dataclass(frozen=True)
class Plots:
    """A choice of pictures; ``plots(name)`` says whether ``name`` is drawn."""

    mode: str = "all"

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"plots mode {self.mode!r}: expected one of {MODES}")

    def __call__(self, name: str) -> bool:
        return self.mode == "all" or (self.mode == "key" and name in KEY_PLOTS)

    def select(self, names: Iterable[str]) -> tuple[str, ...]:
        return tuple(name for name in names if self(name))


ALL_PLOTS, KEY_PLOTS_ONLY, NO_PLOTS = Plots("all"), Plots("key"), Plots("none")
