"""A real file: B2 as a drawing office would publish it (tests/helpers/real_blade.py: a circular
rounded trailing edge of radius 0.01 b grafted on, 404 points in millimetres, axial chord 50 mm,
rounded to 0.01 mm), fitted by `bladegen fit` with the node count left to the fit.

The points' rounding scatters them by q / sqrt(12) normal to the surface, q = 0.01 mm / 50 mm =
2e-4 b, so their largest deviation from any smooth blade exceeds the tolerance 1e-4: the fit must
reach that floor (RMS within 25 % of it; measured 6.4e-5 and 5.9e-5 against 5.8e-5), keep the
file's rounded trailing edge out of the fit, report the slope-of-curvature sign changes of the
points, of the least-squares fit and of the fair fit and the paper's checks, and be fairer than
the least-squares fit without leaving the points by more than their scatter.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers.real_blade import write_real_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_OK, main
from bladegen.app.run.pipeline import case_section
from bladegen.fit.engine import paper_sign_changes

pytestmark = pytest.mark.slow  # every test fits the whole 404-point B2 file (5-13 s on an idle 2-core machine)

ROUNDING = 0.01 / 50.0 / np.sqrt(12.0)  # [b] RMS normal scatter of coordinates rounded to 0.01 mm
CHECKS = {"suction_convex", "pressure_at_most_one_inflection", "suction_slope_of_curvature_at_most_one_sign_change",
          "pressure_slope_of_curvature_at_most_one_sign_change", "flow_width_monotonic_decreasing",
          "surfaces_do_not_cross", "positive_thickness"}


@pytest.fixture(scope="module")
def b2_real(paper_cases, paper_blades, tmp_path_factory):
    root = tmp_path_factory.mktemp("real")
    source = write_real_case(root / "B2_real", paper_blades["B2"], paper_cases["B2"].blade.cascade)
    out = root / "B2_fitted"
    assert main(["--quiet", "fit", str(source), "--out", str(out)]) == EXIT_OK
    return source, out, json.loads((out / "fit" / "fit.json").read_text())


def test_the_file_is_a_real_one(b2_real):
    source, _, _ = b2_real
    lines = (source / "blade.dat").read_text().splitlines()[1:]
    assert len(lines) == 404 and all(len(word.split(".")[1]) == 2 for line in lines for word in line.split())


def test_fit_reaches_the_rounding_floor(b2_real):
    _, _, report = b2_real
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        assert ROUNDING < surface["rms_deviation"] < 1.25 * ROUNDING
        assert surface["max_deviation"] < 4.0 * ROUNDING
        assert surface["points_excluded_trailing_edge"] > 0  # the rounding is left out
        assert not surface["tolerance_met"] and "more nodes stop helping" in surface["reason"]


def test_fair_and_within_the_scatter(b2_real):
    _, out, report = b2_real
    fitted = case_section(load_case(out))
    # both surfaces could end G2 on the fitted circle (the pressure side through a curvature ramp), but that
    # would move the written suction surface 2.1e-3 b from the points (bladegen.app.fitting.
    # rounding_that_keeps_the_fit): the rounding is left out, and the note says so
    assert report["trailing_edge"]["kept"] is False and "from the fitted points" in report["trailing_edge"]["note"]
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        signs, fairing = surface["slope_of_curvature_sign_changes"], surface["fairing"]
        assert signs["fit"] <= signs["plain_fit"] and signs["points"] > 50  # the points' curvature is the rounding's
        assert signs["fit"] == paper_sign_changes(getattr(fitted, name))  # the written case is the fair blade
        assert signs["paper_check_at_most_one"] == (signs["fit"] <= 1)
        assert fairing["weight"] > 0.0 and fairing["rms_after"] <= fairing["rms_bound"]
        assert fairing["unfairness_after"] < fairing["unfairness_before"]
    assert set(report["checks"]) == CHECKS
    assert report["checks"]["suction_slope_of_curvature_at_most_one_sign_change"] == (
        report["surfaces"]["suction"]["slope_of_curvature_sign_changes"]["fit"] <= 1)
    assert (out / "fit" / "fit.png").stat().st_size > 20_000


def test_noise_floor_stop_keeps_the_fit(paper_cases, paper_blades, tmp_path, monkeypatch):
    """The refinement tries no node on a surface at the points' scatter (bladegen.fit.refine.at_floor):
    on this file that skips the suction side's sixth node and the pressure side's fifth; the fit
    is the one that trying every node gives (the skipped nodes were rejected there), to round-off
    (same nodes, same deviations; measured identical)."""
    import bladegen.fit.refine as refine
    from bladegen.app.fitting import blade_points
    from bladegen.fit import fit_blade

    points = blade_points(load_case(write_real_case(tmp_path / "B2_real", paper_blades["B2"],
                                                    paper_cases["B2"].blade.cascade)))
    stopped = fit_blade(points)
    monkeypatch.setattr(refine, "at_floor", lambda *args: False)
    every = fit_blade(points)
    for name in ("suction", "pressure"):
        mine, theirs = stopped.surface(name), every.surface(name)
        assert mine.nodes.shape == theirs.nodes.shape
        assert np.max(np.abs(mine.nodes - theirs.nodes)) < 1e-12
        assert abs(mine.quality.max_deviation - theirs.quality.max_deviation) < 1e-12
        assert len(mine.quality.attempts) == len(theirs.quality.attempts) - 1  # the rejected node not tried
        assert "points' own scatter" in mine.quality.reason
