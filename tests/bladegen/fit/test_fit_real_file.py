"""A real file: B2 as a drawing office would publish it (tests/helpers/real_blade.py: a circular
rounded trailing edge of radius 0.01 b grafted on, 404 points in millimetres, axial chord 50 mm,
rounded to 0.01 mm), fitted by `bladegen fit` with the node count left to the fit.

The points' rounding scatters them by q / sqrt(12) normal to the surface, q = 0.01 mm / 50 mm =
2e-4 b, so their largest deviation from any smooth blade exceeds the tolerance 1e-4: the fit must
reach that floor (RMS within 25 % of it; measured 6.9e-5 and 6.1e-5 against 5.8e-5), keep the
file's rounded trailing edge as the fitted circle, both surfaces fitted ending G2 on it (bladegen.fit
.engine.joined_fit), report the slope-of-curvature sign changes of the points, of the least-squares
fit and of the fair fit and the paper's checks, and be fairer than the least-squares fit without
leaving the points by more than their scatter.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers.real_blade import write_real_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_OK, main
from bladegen.analysis import surface_report
from bladegen.app.run.pipeline import case_section
from bladegen.fit.engine import paper_sign_changes

pytestmark = pytest.mark.slow  # every test fits the whole 404-point B2 file (5-13 s on an idle 2-core machine)

ROUNDING = 0.01 / 50.0 / np.sqrt(12.0)  # [b] RMS normal scatter of coordinates rounded to 0.01 mm
CHECKS = {"suction_convex", "pressure_at_most_one_inflection", "suction_slope_of_curvature_at_most_one_sign_change",
          "pressure_slope_of_curvature_at_most_one_sign_change", "flow_width_monotonic_decreasing",
          "surfaces_do_not_cross", "positive_thickness"}


def _fitted_file(name: str, paper_cases, paper_blades, tmp_path_factory):
    """(file's case, fitted case, fit.json) of the real file of paper blade ``name``, fitted by `bladegen fit`."""
    root = tmp_path_factory.mktemp("real")
    source = write_real_case(root / f"{name}_real", paper_blades[name], paper_cases[name].blade.cascade)
    out = root / f"{name}_fitted"
    assert main(["--quiet", "fit", str(source), "--out", str(out)]) == EXIT_OK
    return source, out, json.loads((out / "fit" / "fit.json").read_text())


@pytest.fixture(scope="module")
def b2_real(paper_cases, paper_blades, tmp_path_factory):
    return _fitted_file("B2", paper_cases, paper_blades, tmp_path_factory)


def test_the_file_is_a_real_one(b2_real):
    source, _, _ = b2_real
    lines = (source / "blade.dat").read_text().splitlines()[1:]
    assert len(lines) == 404 and all(len(word.split(".")[1]) == 2 for line in lines for word in line.split())


def _fitted_points(source) -> dict[str, np.ndarray]:
    """The file's points that the fit fits, per surface (the rounding's own points left out) [b]."""
    from bladegen.app.fitting import blade_points

    points = blade_points(load_case(source))
    return {name: points.fitted(name) for name in ("suction", "pressure")}


def _fitted_distances(source, out, name: str) -> np.ndarray:
    """|distance| [b] of the fitted points of surface ``name`` from the written case's designed surface, its
    trailing-edge arc included (what bladegen.app.fitting.rounding_that_keeps_the_fit measures)."""
    from bladegen.fit.projection import project

    surface = case_section(load_case(out)).designed_surface(name)
    return np.abs(project(surface, _fitted_points(source)[name]).distance)


def test_fit_reaches_the_rounding_floor(b2_real):
    """Every point within 4 scatters of the written blade but the suction side's last, the rounding's start:
    it lies 2.4e-4 b inside the fitted circle, and the spline joins that circle tangentially, so its
    deviation is its distance from the circle (to 2e-5 b: the arc is the surface there)."""
    source, out, report = b2_real
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        assert ROUNDING < surface["rms_deviation"] < 1.25 * ROUNDING
        assert surface["points_excluded_trailing_edge"] > 0  # the rounding's points are the circle's
        distance = _fitted_distances(source, out, name)
        assert np.max(distance[:-1]) < 4.0 * ROUNDING
        assert np.max(distance) == pytest.approx(surface["max_deviation"], rel=1e-6)  # the fit's are the written blade's
        assert not surface["tolerance_met"] and "more nodes stop helping" in surface["reason"]
    te = report["trailing_edge"]
    last = _fitted_points(source)["suction"][-1]
    inside = abs(np.linalg.norm(last - np.array(te["centre"])) - 0.5 * te["thickness"])
    assert _fitted_distances(source, out, "suction")[-1] == pytest.approx(inside, abs=2e-5)


def test_fair_and_within_the_scatter(b2_real):
    _, out, report = b2_real
    fitted = case_section(load_case(out))
    assert report["trailing_edge"]["kept"] is True  # the written blade is the fitted one (test below)
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        signs, fairing = surface["slope_of_curvature_sign_changes"], surface["fairing"]
        assert signs["points"] > 50  # the points' curvature is the rounding's
        # the plain fit ends in the wedge; the fit in the arc, the pressure side through a curvature ramp whose
        # start B (a node) turns the concave surface to the convex arc: dC/ds changes sign there (G2, not G3)
        designed = fitted.designed_surface(name)
        ramp_start = designed.nodes[-2, 0] if designed.spline.a.shape[1] == 6 else np.inf
        upstream = [c for c in surface_report(designed, {}).slope_of_curvature_sign_changes if c.x < ramp_start - 1e-9]
        assert len(upstream) <= signs["plain_fit"] and signs["fit"] <= len(upstream) + 1
        assert signs["fit"] == paper_sign_changes(getattr(fitted, name))  # the written case is the fair blade
        assert signs["paper_check_at_most_one"] == (signs["fit"] <= 1)
        assert fairing["weight"] > 0.0 and fairing["rms_after"] <= fairing["rms_bound"]
        assert fairing["unfairness_after"] < fairing["unfairness_before"]
    assert set(report["checks"]) == CHECKS
    assert report["checks"]["suction_slope_of_curvature_at_most_one_sign_change"] == (
        report["surfaces"]["suction"]["slope_of_curvature_sign_changes"]["fit"] <= 1)
    assert (out / "fit" / "fit.png").stat().st_size > 20_000


def test_the_rounding_is_kept_as_fitted(b2_real):
    """The fit writes the file's rounding as the fitted circle: the written blade (its designed surfaces,
    arcs included) is within the bound of bladegen.app.fitting.rounding_that_keeps_the_fit (the larger of
    the tolerance and the fit's own largest deviation, to 1e-9 b: the fit measured this very blade), the
    throat is the data's from the blade above's circle (the placed node at o from its arc, to 1e-12) and
    each spline meets the arc G2 (position 1e-12 b, direction 1e-9 rad, curvature 1e-6 relative).
    Measured before the fit solved the joined blade: the written suction surface 2.1e-3 b off."""
    _assert_rounding_kept(*b2_real)


def test_the_real_a1_file_keeps_its_rounding(paper_cases, paper_blades, tmp_path_factory):
    """The real A1 file (8 / 4 nodes): its rounding kept as for B2 (test above), each surface's RMS distance
    within JOINED_RMS_RATIO of the wedge-ended fair fit's. Measured before the joined fit fell back to
    solving the surfaces one by one (bladegen.fit.engine._solved_per_surface): refused at 2.36 / 6.6 times;
    after: 1.042 / 1.008, RMS 6.17e-5 / 5.85e-5 b."""
    source, out, report = _fitted_file("A1", paper_cases, paper_blades, tmp_path_factory)
    _assert_rounding_kept(source, out, report)
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        assert surface["rms_deviation"] < 1.25 * ROUNDING  # the file's scatter, as B2 (measured 1.07 / 1.01)
        assert surface["fairing"]["rms_after"] <= surface["fairing"]["rms_bound"]
        # no less fair than the wedge-ended fit but for the last segment's climb to the arc's curvature
        # (bladegen.fit.engine._unfairer; measured 5 / 3 against the least-squares 4 / 3, the suction's fifth
        # at x = 0.968 in its last segment)
        signs = surface["slope_of_curvature_sign_changes"]
        assert signs["fit"] <= signs["plain_fit"] + 1


def _assert_rounding_kept(source, out, report) -> None:
    """The checks of test_the_rounding_is_kept_as_fitted on one fitted file."""
    te = report["trailing_edge"]
    fitted = case_section(load_case(out))
    for name in ("suction", "pressure"):
        bound = max(1e-4, report["surfaces"][name]["max_deviation"])
        assert np.max(_fitted_distances(source, out, name)) <= bound + 1e-9
        surface = fitted.designed_surface(name)
        arc = surface.trailing_edge
        assert arc is not None and arc.join_curvature == pytest.approx((-1.0 if name == "suction" else 1.0)
                                                                       / (0.5 * te["thickness"]), rel=1e-12)
        end = surface.spline.geometry(np.array([float(surface.spline.segments)]))
        start = arc.derivatives(np.array([0.0]), 2)
        tangent = start[1][0] / np.linalg.norm(start[1][0])
        assert np.linalg.norm(end["point"][0] - arc.join) < 1e-12
        assert np.linalg.norm(end["tangent"][0] - tangent) < 1e-9
        assert end["curvature"][0] == pytest.approx(arc.join_curvature, rel=1e-6)
    throat = fitted.throat
    assert throat.radius == pytest.approx(te["throat"], abs=1e-12)
    assert np.linalg.norm(throat.point - throat.centre) == pytest.approx(te["throat"], abs=1e-12)
    above = np.array(te["centre"]) + np.array([0.0, fitted.pitch])
    assert np.linalg.norm(throat.point - above) - 0.5 * te["thickness"] == pytest.approx(te["throat"], abs=1e-12)
    assert te["kept"] is True  # `fit` ran rounding_that_keeps_the_fit and it kept the rounding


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
