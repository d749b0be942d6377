"""The Mark II vane at exit Mach 1.04 against its measured surface pressures (issue 25).

NASA CR-168015 run 42 (validation/markii/README.md): the committed profile and taps are checked
against each other, then validation/markii.py's case is solved with the Euler solver on the
coarse mesh (9k cells) and held to the agreement measured there. The case leaves the table's
corner facet (point 31) to the base region (markii.without_corner_facet): kept, the spline rang
upstream of it and the flow followed (a bump to M 1.29 and a dip to 1.16 before the corner; the
suction shock at x/b_x 0.465, now 0.495). By default the solve converges (8.5 orders in 60
iterations): its residual stalls at 1.6 orders under full Newton steps while the limiter switches,
and the limiter is frozen there (solver/euler/solve.py, ``_stalled``, iteration 56). The frozen
limiter fixes the answer; freezing it 2 iterations later moved the surface Mach number by 8.2e-5
RMS (largest 9.6e-4); with the facet, freezing at 1.2 orders instead of 1.8 moved the tap figures
by at most 0.0008, so the margin on the bounds is FREEZE_SPREAD = 0.002 (RMS) and twice it
(largest). The medium mesh gives RMS 0.020 (pressure) and 0.054 (suction away from the shock and
the trailing edge), the shock at x/b_x 0.507 (coarse 0.495).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
from helpers import REPO

sys.path.insert(0, str(REPO / "validation"))
import markii
import markii_base

FREEZE_SPREAD = 0.002  # tap figures between limiter freeze points (measured at most 0.0008)


def test_the_taps_land_on_the_profile_at_their_printed_axial_positions():
    """Two tables of the report, checked against each other: each tap's s/S walked along the
    profile (Table II with its leading-edge circle) gives its printed x/b_x (Appendix A);
    measured 8.5e-4 (suction) and 1.3e-4 (pressure), bound 2e-3 (4 decimals printed, the
    polyline's chords)."""
    errors = markii.tap_position_errors(markii.surfaces(markii.read_profile()), markii.read_taps())
    assert max(errors.values()) <= markii.TAP_TOLERANCE
    taps = markii.read_taps()
    assert (len(taps["suction"].mach), len(taps["pressure"].mach)) == (15, 9)


def test_the_leading_edge_points_lie_on_the_stated_circle():
    """Points 1, 2 and 60 on the circle R_LE = 1.280 cm centred R_LE downstream of point 1 (measured
    2.2e-3 cm at point 2; bound 3e-3 cm, under 0.05 % of the axial chord)."""
    points = markii.read_profile()
    centre = points[0] + np.array([markii.R_LE, 0.0])
    for index in (0, 1, 59):
        assert abs(np.hypot(*(points[index] - centre)) - markii.R_LE) <= 3e-3
    side = markii.surfaces(points)
    radii = np.hypot(*(side["suction"][1:-30] - centre).T)  # the filled-in arc only
    assert np.all(np.abs(radii - markii.R_LE) <= 3e-3)


def test_the_isentropic_mach_number_of_the_sonic_pressure_ratio_is_one():
    g = markii.GAMMA
    sonic = (2.0 / (g + 1.0)) ** (g / (g - 1.0))
    taps = markii.Taps(np.array([0.5]), np.array([0.5]), np.array([sonic, 1.0]))
    assert taps.mach == pytest.approx([1.0, 0.0], abs=1e-12)


def test_the_committed_case_is_the_one_the_script_writes(tmp_path):
    markii.write_coordinate_case(tmp_path / "MARKII")
    for name in ("case.toml", "blade.dat"):
        assert (tmp_path / "MARKII" / name).read_text() == (markii.CASE / name).read_text()


def test_the_case_leaves_the_corner_facet_inside_the_closed_blade():
    """The case is the table's loop without point 31, closed from points 30 and 32: point 31 lies
    inside the closed blade, 6.8e-4 b_x from its wall (measured; bound 1e-3 b_x, the facet's depth
    is 9e-4), and the wedge's bisector is -72.13 deg (with the facet -76.05; the solved exit angle
    -72.10)."""
    from matplotlib.path import Path as Polygon

    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section

    table = markii.selig_loop(markii.surfaces(markii.read_profile()))
    assert np.array_equal(markii.without_corner_facet(table), table[1:])
    section = case_section(load_case(markii.CASE))
    closure = section.closure
    point_31 = (table[0] - np.array(section.frame.origin)) / section.frame.axial_chord
    assert Polygon(closure.points).contains_point(point_31)
    loop = section.suction.loop
    wall = loop.derivatives(np.linspace(0.0, loop.t[40], 20001), 0)[0]
    assert np.min(np.hypot(*(wall - point_31).T)) <= 1e-3
    assert closure.wake_angle_deg == pytest.approx(-72.13, abs=0.01)
    assert markii.chord_ratio() == pytest.approx(6.8483 / 6.8544, abs=1e-12)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    out = tmp_path_factory.mktemp("markii")
    summary, computed = markii.solve(markii.CASE, "coarse", out)
    taps = markii.read_taps()
    found = markii.shock(computed, taps["suction"])
    wall = markii_base.read_wall(out)
    base = markii_base.figures(wall, markii_base.corner_arc_length(wall, markii_base.corner()))
    return summary.flow, markii.agreement(computed, taps, found), found, base


@pytest.mark.slow  # an Euler solve at exit Mach 1.04: ~10 s CPU, meshing included
def test_mark_ii_coarse_converges_by_default_and_conserves_mass(coarse):
    """Measured on coarse (default settings): converged, the residual 8.5 orders down in 60
    iterations (the solver's 8-order test), mass error -7.2e-12, exit angle -72.098 deg (medium
    -72.101, fine -72.103; with the corner facet -72.198); before the stall freeze it stalled at 1.8
    orders (200 iterations, flagged). Bounds: the issue's 6 orders and mass error 1e-6; the exit
    angle within 0.01 deg (freeze points moved it 0.003 deg)."""
    s = coarse[0]
    assert s.converged, s.reason
    assert s.residual_drop >= 6.0
    assert abs(s.mass_flow_error) < 1e-6
    assert s.exit_flow_angle_deg == pytest.approx(-72.098, abs=0.01)


@pytest.mark.slow
def test_surface_mach_agrees_with_the_measurements_to_the_measured_rms(coarse):
    """Measured on coarse: pressure RMS 0.0205 (largest 0.0351; with the corner facet 0.0294 and
    0.0603), suction away from the shock and the trailing edge 0.0527 over 13 taps (largest 0.1281,
    the tap just after the shock; with the facet 0.0438 over 12, the model's shock then upstream of
    the tap at 0.4745, which is left out between the two shocks); each bound the measured figure
    plus FREEZE_SPREAD (RMS) or twice it (largest)."""
    found = coarse[1]
    assert found["pressure"].rms <= 0.0205 + FREEZE_SPREAD
    assert found["pressure"].largest <= 0.0351 + 2 * FREEZE_SPREAD
    assert found["suction"].away_taps == 13
    assert found["suction"].away_rms <= 0.0527 + FREEZE_SPREAD
    assert found["suction"].away_largest <= 0.1281 + 2 * FREEZE_SPREAD


@pytest.mark.slow
def test_the_inviscid_shock_stands_upstream_of_the_measured_recompression(coarse):
    """The model's steepest fall at x/b_x 0.495 (M 1.45 -> 0.87; with the corner facet 0.465), the
    data's between the taps at 0.514 and 0.552 (0.533 +- 0.019, M 1.29 -> 0.99): 0.038 upstream,
    bound 0.038 plus the data's half tap spacing."""
    shock = coarse[2]
    assert shock.data == pytest.approx(0.533, abs=1e-3)
    gap = shock.data - shock.model
    assert 0.0 < gap <= 0.038 + shock.data_half_width
    assert shock.model_jump[0] > 1.4 and shock.model_jump[1] < 1.0  # a captured near-normal shock


@pytest.mark.slow
def test_the_surface_mach_number_at_the_base_is_the_prandtl_meyer_answer_of_the_wall(coarse):
    """From x/b_x 0.93 (M 1.24) to the closure's shock the suction surface's Mach number follows
    the wall's turning by Prandtl-Meyer: measured within 0.31 deg over a turning of 10.1 deg (medium
    0.09 deg), bound 0.5 deg; the spike (M 1.67, the face before the closure shock) stands 0.046
    above Prandtl-Meyer (medium 0.048; with the facet 0.014-0.091 over four levels), bound 0.06.
    The dip before the corner is gone: M falls 0.000 below its running largest in x/b_x 0.94-0.985
    (medium 0.004; with the facet 0.121, M 1.285 -> 1.164), bound 0.01."""
    base = coarse[3]
    assert base.turning > 9.0
    assert base.largest_pm_difference <= 0.5
    assert 0.0 < base.peak_excess <= 0.06
    assert base.bump[1] - base.dip[1] <= 0.01
