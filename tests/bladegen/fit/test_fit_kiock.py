"""A real blade: the Kiock cascade (../shared/validation/kiock; skipped when absent), its
digitised points (4 decimals, hand-smoothed near the trailing edge) in the bladegen frame, its
rounded trailing edge cut where the rounding begins, fitted with the node count left to the fit.

The fit cannot meet 1e-4 b: the points carry digitising errors of several 1e-4 (one pressure
point, at x/C = 0.80, lies 3.7e-4 chords off its neighbours' parabola). The bounds below are
what the fit reaches, measured (6 / 7 nodes, RMS 2.2e-4 / 1.8e-4 b, largest 9.5e-4 / 7.3e-4 b,
suction / pressure), with a margin: regression guards, not a property of the method.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from fit_blades import KIOCK, kiock_points

from bladegen.app.case import parse_case
from bladegen.app.run.pipeline import case_section
from bladegen.fit import fit_blade
from bladegen.fit.interpolation import PointCurve
from bladegen.fit.model import slope_sign_changes

pytestmark = [pytest.mark.skipif(not KIOCK.is_dir(), reason=f"the Kiock data ({KIOCK}) are absent"),
              pytest.mark.slow]  # the Kiock fit: some 90 s on 2 cores


@pytest.fixture(scope="module")
def kiock():
    points = kiock_points()
    return points, fit_blade(points)


def test_fit_reaches_the_points_floor(kiock):
    points, result = kiock
    assert not result.tolerance_met
    for name, bound in (("suction", 3e-4), ("pressure", 2.5e-4)):
        quality = result.surface(name).quality
        assert quality.rms_deviation < bound and quality.max_deviation < 1.2e-3
        assert quality.reason.startswith("more nodes stop helping")
        assert any(np.allclose(quality.max_at[:2], p) for p in points.fitted(name))  # a point of the file


def test_trailing_edge_region_left_out(kiock):
    """The trailing edge's 7 points (a cut the digitiser smoothed by hand) lie 5.1e-4 b RMS from their
    circle, 3.6 times the points' scatter: no circle (bladegen.fit.trailing_edge.RoundingFit.not_a_circle),
    so the fit leaves it out at once. (Kept by the per-surface joined solve, as branch fit-a1te did, its
    pressure surface had 8 slope-of-curvature sign changes from P1 to the join against the wedge-ended
    fit's 4, three of them new waves at x = 0.75-0.86.)"""
    points, result = kiock
    assert result.rounding is None and "no circle" in result.rounding_note
    for name, start in zip(("suction", "pressure"), points.trailing_edge_start):
        surface = result.surface(name)
        assert np.array_equal(surface.nodes[-1], getattr(points, name)[start])
        assert surface.quality.excluded == getattr(points, name).shape[0] - 1 - start > 0


def test_fitted_case_builds_with_the_throat_kept(kiock, tmp_path):
    _, result = kiock
    case = parse_case(tomllib.loads(result.case_toml("Kiock_fit")), "Kiock_fit/case.toml", tmp_path)
    blade = case_section(case)
    if result.rounding is None:  # the rounding refused: the surfaces end where it begins
        assert blade.throat.radius == result.throat
        assert np.array_equal(blade.pressure.nodes[-1], result.pressure.nodes[-1])  # trailing_edge keys written
        assert np.array_equal(blade.suction.nodes[-1], result.suction.nodes[-1])
    else:  # the rounding kept as the case's [trailing_edge] circle, its tip the surfaces' trailing_edge keys
        assert blade.throat.radius == result.rounding_throat and blade.trailing_edge_ellipse is not None
        for spec in (case.blade.suction, case.blade.pressure):
            assert np.array_equal(np.asarray(spec.trailing_edge, dtype=float), result.rounding_tip)


def test_curvature_glitches_removed(kiock):
    """The interpolated points' slope of curvature changes sign at almost every point (the
    4-decimal digitising); the fitted blade's at most a quarter
    as often (measured: 58 -> 5 suction, 51 -> 11 pressure, small waves where the points have them)."""
    points, result = kiock
    for name in ("suction", "pressure"):
        data = PointCurve(points.fitted(name))
        slope_signs = np.sign(np.diff(data.curvature(np.linspace(0.0, data.t[-1], 8 * data.t.size))))
        data_changes = int(np.sum(slope_signs[1:] != slope_signs[:-1]))
        assert data_changes > 40 and slope_sign_changes(result.surfaces[name]) <= data_changes // 4
