"""A nose too large for the start's nose fit: the Mark II vane of NASA CR-168015 (cases/MARKII, issue 24).

Its nose is a circle of R_LE = 1.280 cm on an axial chord of 6.85 cm (0.187 b), its trailing edge blunt
(the surfaces end 0.375 cm apart, at Table II's points 30 and 32, cut obliquely). The start's nose fit put P1 at x = 6.57 b, beyond the
throat point at x = 0.435 b, and `bladegen fit` refused it; the start now holds the nose to the points'
nose circle (bladegen.fit.start, `_big_nose`), so every solve keeps the nose curvature 1 / R.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from helpers import CASES

from bladegen.app.case import load_case
from bladegen.app.fitting import blade_points
from bladegen.fit import fit_blade
from bladegen.fit.model import SURFACES
from bladegen.fit.model import irregularity
from bladegen.fit.start import BIG_NOSE_E2_BOUND, BIG_NOSE_SPEED_RATIO, ROOM_SHARE, start_parameters
from bladegen.fit.throat import measure_throat
from bladegen.parse import CONSTRUCTION_Y_RANGE

R_LE = 1.280 / 6.8483  # [b] Table II's leading-edge radius over the case's axial chord (to point 30: the
# corner facet, point 31, is left to the base; validation/markii.py without_corner_facet)


@pytest.fixture(scope="module")
def markii():
    return blade_points(load_case(CASES / "MARKII"))


@pytest.fixture(scope="module")
def markii_fit(markii):
    return fit_blade(markii)


def _nose_curvature(leading_edge) -> float:
    """2 / (delta^2 cos beta_c) [1/b] (bladegen.leading_edge)."""
    return 2.0 / (leading_edge.root_thickness**2 * math.cos(math.radians(leading_edge.construction_angle)))


def test_a_big_nose_starts_held_to_the_points_circle(markii):
    """The start takes the points' nose circle: its radius that of Table II's heading to 0.5 % (measured
    +0.22 %: validation/markii.py lays the filled-in arc with the radius going linearly between the
    table's points, which lie on the circle to 2.2e-3 cm), the nose curvature 1 / R of that circle to
    round-off, and P1 at most ROOM_SHARE of the way to the throat point on both sides."""
    throat = measure_throat(markii.suction, markii.pressure[-1] + np.array([0.0, markii.pitch]))
    start = start_parameters(markii.suction, markii.pressure, (4, 4), throat.index, markii.inlet_angle)
    radius, angle = start.leading_edge.held_nose
    assert radius == pytest.approx(R_LE, rel=5e-3)
    assert abs(angle) < 0.1  # axial inlet, the centre R downstream of the leading-edge point: measured 0.037 deg
    assert _nose_curvature(start.leading_edge) == pytest.approx(1.0 / radius, rel=1e-12)
    room = markii.suction[throat.index, 0]
    assert room == pytest.approx(0.435, abs=1e-3)
    for name in SURFACES:
        assert 0.0 < start.spline(name).nodes[0, 0] <= ROOM_SHARE * room + 0.05  # the data point nearest ROOM_SHARE room


@pytest.mark.slow  # one fit, 25-30 s CPU at load 5-8
def test_the_mark_ii_fit_keeps_its_nose_and_blunt_trailing_edge(markii, markii_fit):
    """The fit of the Mark II points within the deviations measured (docs/fitting.md, "A big nose"): with the
    construction parabolas bounded (bladegen.fit.start.BIG_NOSE_E2_BOUND) and a short last segment held to half
    its chord's speed (BIG_NOSE_SPEED_RATIO) 1.46e-4 b (suction, 7 nodes) and 3.35e-4 b (pressure, 5 nodes), the
    same in four runs (one BLAS thread); with the held nose's beta_c and delta out of every solve (task MB: their
    Jacobian columns were round-off) 1.462e-4 / 3.458e-4 b, the same in five runs. Bound 1.5e-4 / 3.5e-4 b: the
    tolerance 1e-4 b is NOT met. The nose
    curvature the circle's, 1 / R_LE to 0.5 % (measured +0.22 %); the blunt trailing edge kept: each surface
    ends at its own corner of the file, no rounding, no [trailing_edge]; the slope-of-curvature sign changes
    reported."""
    result = markii_fit
    assert result.suction.quality.max_deviation <= 1.5e-4
    assert result.pressure.quality.max_deviation <= 3.5e-4
    assert not result.suction.quality.tolerance_met
    assert result.held_nose is not None
    curvature = 2.0 / (result.root_thickness**2 * math.cos(math.radians(result.construction_angle)))
    assert curvature == pytest.approx(1.0 / R_LE, rel=5e-3)
    assert result.rounding is None
    for name, points in zip(SURFACES, (markii.suction, markii.pressure)):
        fitted = getattr(result, name)
        assert np.array_equal(fitted.nodes[-1], points[-1])
        assert set(fitted.quality.slope_sign_changes) == {"points", "plain_fit", "fit"}
    case = tomllib.loads(result.case_toml("MARKII_fitted"))
    assert "trailing_edge" not in case  # no [trailing_edge] table: neither a rounding nor a designed wedge thickness
    for name, points in zip(SURFACES, (markii.suction, markii.pressure)):
        assert np.allclose(case[name]["trailing_edge"], points[-1], rtol=0.0, atol=1e-12)  # written to 12 decimals


@pytest.mark.slow  # two fits (one shared), 22-27 s CPU each at load 1-3
def test_the_mark_ii_construction_parabolas_are_bounded_and_the_fit_repeats(markii, markii_fit, tmp_path):
    """Issue 24: the suction parabola ran away to e2 = -7.7e39 (a construction point y of -3e38 b in the case)
    and the fit differed from run to run. Now |e2| <= BIG_NOSE_E2_BOUND on both sides (measured: -6.98 and
    +1.83 1/b), the construction points within the case key's range, the written case loads, and a second fit
    of the same points gives the same parameters and case text, bit for bit."""
    e1 = math.tan(math.radians(markii_fit.construction_angle))
    for name in SURFACES:
        x, y = getattr(markii_fit, name).construction_point
        assert np.isfinite(y) and y in CONSTRUCTION_Y_RANGE
        assert abs((y - e1 * x) / x**2) <= BIG_NOSE_E2_BOUND
    (tmp_path / "MARKII_fitted").mkdir()
    (tmp_path / "MARKII_fitted" / "case.toml").write_text(markii_fit.case_toml("MARKII_fitted"))
    loaded = load_case(tmp_path / "MARKII_fitted")
    assert loaded.blade.leading_edge.suction.construction_point == markii_fit.suction.construction_point
    again = fit_blade(markii)
    assert again.case_toml("MARKII_fitted") == markii_fit.case_toml("MARKII_fitted")
    for name in SURFACES:
        assert np.array_equal(getattr(again, name).nodes, getattr(markii_fit, name).nodes)
        assert getattr(again, name).construction_point == getattr(markii_fit, name).construction_point


@pytest.mark.slow  # the shared fit
def test_the_mark_ii_pressure_side_has_no_curvature_spike_at_its_trailing_edge(markii_fit):
    """Issue 24: the pressure side's last segment (0.13 b after one of 0.48 b, its node 0.05 b from the corner)
    slowed to 0.25 of its chord, and its |dC/ds| reached 508 1/b^2 within 0.02 b of the corner, which the points
    (0.06 b apart, their curvature -0.34 to -0.08 1/b there) do not have. With a short last segment held to half
    its chord's speed the last two segments' largest |dC/ds| is 1.04 1/b^2 (measured, exact dC/ds on 4001
    samples a segment; bound 1.1), and no surface's last segment, where shorter than the one before, slows below
    half its chord."""
    surface = markii_fit.surfaces["pressure"]
    slopes = [np.max(np.abs(surface.geometry(np.linspace(k, k + 1, 4001))["dcurvature_ds"]))
              for k in range(surface.parts - 2, surface.parts)]
    assert max(slopes) <= 1.1
    for name in SURFACES:
        assert irregularity(markii_fit.surfaces[name].spline.a, short_ratio=BIG_NOSE_SPEED_RATIO) is None
