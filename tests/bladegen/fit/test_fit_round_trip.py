"""Round trip: each Table-1 blade exported by `bladegen design` (blade.dat, 400 points per
surface, 10 decimals) and fitted back with its own node count (three listed nodes and the
trailing edge per surface) recovers its parameters and the blade.

What is identifiable is compared: the nodes as the blade uses them (the throat node P3s where
the throat solver places it, not as printed), the angles, C(P1), the root thickness delta and
the construction parabola through its coefficient e2, i.e. Yc at the printed Xc = 0.2 (the fit
reports the construction point at Xc = 0.2). Tolerances from the issue: nodes 1e-6, angles
1e-4 deg, C(P1) 1e-4 relative, blade 1e-7; the data's 10 decimals leave 5e-11.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from fit_blades import exported
from helpers import PAPER_BLADES

from bladegen.app.case import parse_case
from bladegen.app.run.pipeline import case_section
from bladegen.fit import BladePoints, fit_blade
from bladegen.fit.projection import project

pytestmark = pytest.mark.slow  # four fits of the paper blades


@pytest.fixture(scope="module")
def round_trips(paper_cases, tmp_path_factory):
    """{name: (case, FitResult, blade built from the fitted case.toml)}."""
    out = {}
    for name in PAPER_BLADES:
        case = paper_cases[name]
        suction, pressure = exported(name, tmp_path_factory.mktemp(name))
        points = BladePoints(suction, pressure, case.blade.cascade.resolved_pitch, case.blade.cascade.inlet_angle,
                             case.blade.cascade.exit_angle)
        result = fit_blade(points, nodes=4)
        text = result.case_toml(f"{name}_fit")
        fitted = case_section(parse_case(tomllib.loads(text), f"{name}_fit/case.toml", tmp_path_factory.mktemp("fit")))
        out[name] = (case, result, fitted)
    return out


@pytest.mark.parametrize("name", PAPER_BLADES)
def test_parameters_recovered(round_trips, paper_blades, name):
    case, result, _ = round_trips[name]
    blade = paper_blades[name]
    le = case.blade.leading_edge
    assert result.construction_angle == pytest.approx(le.construction_angle, abs=1e-4)
    for surface in ("suction", "pressure"):
        spec, fitted, built = case.blade.surface(surface), result.surface(surface), getattr(blade, surface)
        assert fitted.nodes.shape == built.nodes.shape == (4, 2)
        assert np.max(np.abs(fitted.nodes - built.nodes)) < 1e-6
        assert fitted.start_angle == pytest.approx(spec.start_angle, abs=1e-4)
        assert fitted.end_angle == pytest.approx(spec.end_angle, abs=1e-4)
        assert fitted.start_curvature == pytest.approx(spec.start_curvature, rel=1e-4)
        side = getattr(le, surface)
        assert side.construction_point[0] == fitted.construction_point[0] == 0.2
        assert fitted.construction_point[1] == pytest.approx(side.construction_point[1], abs=1e-6)
        assert result.root_thickness == pytest.approx(side.root_thickness, rel=1e-6)
    assert result.suction.throat_node == case.blade.suction.throat_node == 3


@pytest.mark.parametrize("name", PAPER_BLADES)
def test_blade_recovered(round_trips, paper_blades, name):
    """The blade of the fitted case.toml lies within 1e-7 of the Table-1 blade, which lies
    within 1e-9 of the exported points (their 10 decimals: 5e-11)."""
    _, result, fitted = round_trips[name]
    for surface in ("suction", "pressure"):
        true = getattr(paper_blades[name], surface)
        samples = true.point(true.sample_parameters(100))
        assert np.max(np.abs(project(getattr(fitted, surface), samples).distance)) < 1e-7
        quality = result.surface(surface).quality
        assert quality.max_deviation < 1e-9 and quality.tolerance_met
        assert quality.points == 400 and quality.excluded == 0


@pytest.mark.parametrize("name", PAPER_BLADES)
def test_throat_kept(round_trips, name):
    """The fitted case keeps the throat measured on the points: the blade it builds has it."""
    case, result, fitted = round_trips[name]
    assert result.throat == pytest.approx(case.blade.cascade.resolved_throat, abs=1e-9)
    assert fitted.throat.radius == result.throat
    assert np.allclose(fitted.throat.centre, result.throat_centre, atol=1e-15)
    assert fitted.pitch == case.blade.cascade.resolved_pitch
    assert (fitted.inlet_angle, fitted.exit_angle) == (case.blade.cascade.inlet_angle, case.blade.cascade.exit_angle)


@pytest.mark.parametrize("name", PAPER_BLADES)
def test_case_text_builds_the_fitted_surfaces(round_trips, name):
    """The case.toml holds the fit to round-off: its blade is the fitted surfaces."""
    _, result, fitted = round_trips[name]
    for surface in ("suction", "pressure"):
        mine = result.surfaces[surface]
        tau = mine.sample_parameters(50)
        assert np.max(np.abs(getattr(fitted, surface).point(tau) - mine.point(tau))) < 1e-12
