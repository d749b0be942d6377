"""The geometry outputs of a blade, designed or imported from a coordinate file."""

from __future__ import annotations

from pathlib import Path

from .blade import Blade
from .plots import plot_cascade, plot_cubic_vs_quartic, plot_curvature
from .staging import staged_outputs
from .writers import write_blade_csv, write_json, write_selig

DESIGN_OUTPUTS = ("blade.csv", "blade.dat", "geometry.json", "cascade.png", "curvature.png", "cubic_vs_quartic.png")
IMPORTED_OUTPUTS = DESIGN_OUTPUTS[:-1]  # no spline nodes, so no cubic-versus-quartic comparison


def write_design(blade, report: dict, out_dir: Path) -> list[Path]:
    """Write every geometry output of `blade` atomically into out_dir; return their paths."""
    designed = isinstance(blade, Blade)
    with staged_outputs(out_dir) as stage:
        write_blade_csv(blade, stage / "blade.csv")
        write_selig(blade, stage / "blade.dat")
        write_json(report, stage / "geometry.json")
        plot_cascade(blade, stage / "cascade.png")
        plot_curvature(blade, stage / "curvature.png")
        if designed:
            plot_cubic_vs_quartic(blade, stage / "cubic_vs_quartic.png")
    return [out_dir / name for name in (DESIGN_OUTPUTS if designed else IMPORTED_OUTPUTS)]
