"""The geometry outputs of a blade section, designed or read from coordinates."""

from __future__ import annotations

from pathlib import Path

from bladegen.geometry_report import GeometryReport
from bladegen.section import BladeSection

from bladegen.app.case import CadSpec
from bladegen.app.run.pictures import ALL_PLOTS, Plots
from bladegen.app.run.atomic import staged_outputs
from bladegen.app.run.writers import export_points, write_blade_csv, write_json, write_selig

GEOMETRY_TABLES = ("blade.csv", "blade.dat", "geometry.json", "blade.step", "blade.iges")
GEOMETRY_PLOTS = ("cascade.png", "curvature.png")
SPLINE_PLOTS = ("cubic_vs_quartic.png",)
"""Only a designed blade has spline nodes for the cubic-versus-quartic comparison."""


def geometry_outputs(section: BladeSection, plots: Plots = ALL_PLOTS) -> tuple[str, ...]:
    """The names of the files `write_geometry` writes for `section`."""
    designed = section.suction.spline_nodes is not None
    return GEOMETRY_TABLES + plots.select(GEOMETRY_PLOTS + (SPLINE_PLOTS if designed else ()))


def write_geometry(section: BladeSection, report: GeometryReport, out_dir: Path,
                   plots: Plots = ALL_PLOTS, cad: CadSpec | None = None) -> list[Path]:
    """Write the geometry outputs of `section` atomically into out_dir; return their paths. The
    CAD files hold the section's B-spline curves and the face they bound (meshing.cad)."""
    from meshing.cad import write_profile  # gmsh's OCC kernel, only when the files are written

    cad = CadSpec() if cad is None else cad
    names = geometry_outputs(section, plots)
    drawers = {}
    if plots.select(GEOMETRY_PLOTS + SPLINE_PLOTS):  # matplotlib only when a picture is drawn
        from bladegen.blade_pictures import plot_cascade, plot_cubic_vs_quartic, plot_curvature

        drawers = {"cascade.png": plot_cascade, "curvature.png": plot_curvature,
                   "cubic_vs_quartic.png": plot_cubic_vs_quartic}
    points = export_points(section)
    with staged_outputs(out_dir) as stage:
        write_blade_csv(points, stage / "blade.csv")
        write_selig(section, points, stage / "blade.dat")
        write_json(report, stage / "geometry.json")
        write_profile([c.curve for c in section.cad_curves()], [stage / "blade.step", stage / "blade.iges"],
                      cad.unit, cad.scale(section))
        for name in names:
            if name in drawers:
                drawers[name](section, stage / name)
    return [out_dir / name for name in names]
