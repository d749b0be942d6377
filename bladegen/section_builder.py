"""The one place that turns a blade source into a blade section."""

from __future__ import annotations

from .blade import build_spline_blade
from .section import BladeSection
from .spec import BladeSpec, CoordinateBladeSpec, SplineBladeSpec


def build_section(spec: BladeSpec, name: str, source: str = "case.toml") -> BladeSection:
    """The blade section of ``spec`` named ``name``; raises CaseError, ThroatError or LeadingEdgeError."""
    match spec:
        case SplineBladeSpec():
            return build_spline_blade(spec, name, source)
        case CoordinateBladeSpec():
            from .coordinate_blade import build_coordinate_blade  # scipy.interpolate: only for coordinate files

            return build_coordinate_blade(spec, name, source)
    raise TypeError(f"not a blade source: {spec!r}")
