"""Real blades with round noses: B2 with a circular nose of radius 0.008 b and a 2:1 elliptic one
(semi-axes 0.032 b along the nose direction, 0.016 b across it) grafted on
(tests/helpers/real_blade.py), a rounded trailing edge of radius 0.01 b, 404 points in mm given
to 1e-5 mm (2e-7 b: far below the tolerance, so the nose shape and not the rounding decides),
fitted by `bladegen fit` to the default tolerance 1e-4 b with the node count left to the fit.

The paper's leading edge misses both (measured: 2.5e-4 b at the circle's nose, above 1e-4 at the
ellipse's; a slimmer 2:1 ellipse of semi-minor axis 0.012 b it meets, 9.3e-5); the fit must then
free the thickness term nu w^(3/2) (bladegen.leading_edge) and meet the tolerance on both
surfaces, and the case it writes must carry nu and build the fitted blade again.

A1 with the same circle is not fitted within the tolerance (strict xfails, A_NOSE_MISSES; README
"Fitting an existing blade", round noses).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers.real_blade import write_real_case

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_OK, main
from bladegen.app.fitting import blade_points
from bladegen.app.run.pipeline import case_section
from bladegen.fit.projection import project

pytestmark = pytest.mark.slow  # three fits of 404 points: B2's 6-8 s CPU each, A1's 15 s (load 3-8)

TOLERANCE = 1e-4  # [b] the fit's default
NOSES = {"circle": {"le_radius": 0.008}, "ellipse": {"le_radius": 0.016, "le_aspect": 2.0}}
NOSE_RADIUS = 0.008
"""[b] the radius of curvature of both noses at the front: the circle's r, and the ellipse's
b^2 / a = 0.016^2 / 0.032 at the end of its major axis. The fit's unit is the file's own axial chord
(bladegen.coordinate_blade.normalise), shorter than b by the grafted nose and the trailing-edge
rounding (the circle file's 0.960 b), so the nose radius in it is NOSE_RADIUS / 0.960 (`fit_unit_radius`)."""
NOSE_CURVATURE_WITHIN = 0.10
"""The fitted nose curvature 2 / (delta^2 cos beta_c) is within this fraction of 1 / r, r the nose
radius in the fit's unit. Measured (validation/fit_nose_curvature.py): 131.8 for the circle against
120.0 (+9.8 %; +5.4 % against 1 / NOSE_RADIUS, the comparison this test made first), 121.2 for
the ellipse against 120.0 (+1.0 %; the file's axial chord 0.960 b too). The points fix
the curvature only through positions within the tolerance: 1e-4 b on a nose of radius 0.008 b
lets the curvature at the very front (u = 0 of the leading-edge curve, which nu leaves alone)
differ by a few per cent; 10 % was chosen as twice the first comparison's +5.4 %, and the circle's
+9.8 % against the right radius leaves it little margin; it is still far below
what a nose the fit does not follow gives (the paper's leading edge fitted to the circle file,
nu not freed, 4 nodes: 184.6 1/b, +48 %; B2's own nose: 261 1/b)."""


@pytest.fixture(scope="module", params=sorted(NOSES))
def fitted(request, paper_cases, paper_blades, tmp_path_factory):
    root = tmp_path_factory.mktemp(request.param)
    source = write_real_case(root / "B2_nose", paper_blades["B2"], paper_cases["B2"].blade.cascade, decimals=5,
                             **NOSES[request.param])
    out = root / "B2_fitted"
    assert main(["--quiet", "fit", str(source), "--out", str(out)]) == EXIT_OK
    return request.param, source, out, json.loads((out / "fit" / "fit.json").read_text())


def test_round_nose_fitted_within_the_tolerance(fitted):
    kind, _, _, report = fitted  # kind: "circle" or "ellipse"
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        assert surface["tolerance_met"] and surface["max_deviation"] <= TOLERANCE, (kind, name, surface["max_deviation"])
        assert surface["points_excluded_trailing_edge"] > 0  # the rounded trailing edge is left out
    # the fit with 4 suction nodes cannot end on the fitted circle: one Gauss-Newton step from the joined
    # solve's start predicts a suction RMS far above the wedge-ended fit's (measured on the circle file 3.4e-4
    # b, 19 times 1.8e-5 solved surface by surface; the joint solve, 6.7 times predicted, had ended at 12 times:
    # bladegen.fit.engine.JOINED_PREDICTED_RATIO), so the rounding is refused without a joined solve and the
    # note says why
    te = report["trailing_edge"]
    assert te["kept"] is False and "wedge-ended" in te["note"] and "suction" in te["note"]
    assert te["note"].count("one Gauss-Newton step predicts") == 2  # neither joined solve was run
    # the paper's thickness cannot follow these noses: nu is fitted
    assert all(report["surfaces"][name]["three_halves_thickness"] is not None for name in ("suction", "pressure"))


def test_written_case_is_the_fitted_blade(fitted):
    """The case's own blade, built from its keys (three_halves_thickness among them when fitted),
    lies within the tolerance of the file's points (the trailing-edge rounding left out)."""
    _, source, out, report = fitted
    case = load_case(out)
    for name in ("suction", "pressure"):
        side = getattr(case.blade.leading_edge, name)
        nu = report["surfaces"][name]["three_halves_thickness"]
        assert side.three_halves_thickness == (0.0 if nu is None else nu)
    blade = case_section(case)
    points = blade_points(load_case(source))
    for name in ("suction", "pressure"):
        fitted_points = points.fitted(name)
        assert fitted_points.shape[0] == report["surfaces"][name]["points_fitted"]
        distance = project(getattr(blade, name), fitted_points).distance
        assert np.max(np.abs(distance)) <= TOLERANCE


def test_nose_curvature_is_the_nose_radius(fitted):
    """The written case's leading edge, at the front (the origin), has the curvature of the
    file's nose: both surfaces (one curvature, continuous at the nose), within
    NOSE_CURVATURE_WITHIN of 1 / NOSE_RADIUS."""
    kind, source, out, _ = fitted
    blade = case_section(load_case(out))
    front = [float(getattr(blade, name).geometry(np.array([0.0]))["curvature"][0]) for name in ("suction", "pressure")]
    assert front[0] == pytest.approx(-front[1], rel=1e-12)  # the shared delta and beta_c: one nose curvature
    assert abs(abs(front[1]) * fit_unit_radius(source) - 1.0) <= NOSE_CURVATURE_WITHIN, (kind, front)


def fit_unit_radius(source) -> float:
    """NOSE_RADIUS in the fit's unit, the axial chord of the file in `source` (written at 50 mm per b)."""
    return NOSE_RADIUS * 50.0 / case_section(load_case(source)).frame.axial_chord


A_NOSE_MISSES = ("the paper's construction (and nu w^(3/2), and a tried w^(5/2) term) cannot follow the file's "
                 "curvature jumps where the circle leaves A's surfaces, 118 -> 26 1/b (suction, 3e-4 b after the "
                 "front) and 118 -> 43 (pressure); measured 3.8e-4 / 3.3e-4 b at the nose, nose curvature -18 % "
                 "(validation/fit_nose_curvature.py)")


@pytest.fixture(scope="module")
def a1_fitted(paper_cases, paper_blades, tmp_path_factory):
    root = tmp_path_factory.mktemp("A1_circle")
    source = write_real_case(root / "A1_nose", paper_blades["A1"], paper_cases["A1"].blade.cascade, decimals=5,
                             **NOSES["circle"])
    out = root / "A1_fitted"
    assert main(["--quiet", "fit", str(source), "--out", str(out)]) == EXIT_OK
    return source, out, json.loads((out / "fit" / "fit.json").read_text())


@pytest.mark.xfail(strict=True, reason=A_NOSE_MISSES)
def test_a1_circular_nose_fitted_within_the_tolerance(a1_fitted):
    """A1 with the 0.008 b circle (the fit writes its case, the tolerance missed at the nose)."""
    report = a1_fitted[2]
    deviations = {name: report["surfaces"][name]["max_deviation"] for name in ("suction", "pressure")}
    assert all(value <= TOLERANCE for value in deviations.values()), deviations


@pytest.mark.xfail(strict=True, reason=A_NOSE_MISSES)
def test_a1_nose_curvature_is_the_nose_radius(a1_fitted):
    source, out, _ = a1_fitted
    nose = abs(float(case_section(load_case(out)).pressure.geometry(np.array([0.0]))["curvature"][0]))
    assert abs(nose * fit_unit_radius(source) - 1.0) <= NOSE_CURVATURE_WITHIN, nose
