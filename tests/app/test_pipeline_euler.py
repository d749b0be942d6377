"""End to end with the Euler solver on the coarse meshes: A1 and A2 (the paper's iteration), and
the coordinate-file round trip.

The paper (exit Mach 0.80, UNSFLO) finds a rise and fall of A1's suction-surface Mach number
near x = 0.10 that A2 removes. The metric is bladegen.metrics.suction_bump over 0.02 < x < 0.30.
Our A1 does show a rise and fall there; but A2 built from Table 1 as printed (method.md's
resolutions applied) has a stronger bump of its own near x = 0.2, where its suction curvature
peaks at -5.6 (A1: -3.75), because beta_s1 = 12.705 deg turns the surface 8 deg more between P1s
and P2s. The incompressible panel method ranks the two the same way, so this is the geometry as
printed, not the solver or the mesh. The paper's statement is kept as the expected result and
marked as a known, strict failure.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import run_coarse

from bladegen.app.cli import EXIT_OK
from bladegen.app.review.compare import read_columns
from bladegen.app.run.metrics import suction_bump

pytestmark = pytest.mark.slow  # two runs of two cases with Euler


@pytest.fixture(scope="module")
def euler_run(tmp_path_factory):
    return run_coarse(tmp_path_factory.mktemp("euler"), "euler", "A1", "A2")


def test_run_converges_and_writes_every_output(euler_run):
    status, out = euler_run
    assert status == EXIT_OK
    for name in ("A1", "A2"):
        for f in ("surface.csv", "summary.json", "flow.vtu", "mach_surface.png", "mach_contours.png",
                  "convergence.png", "mesh.msh", "mesh.su2", "mesh.vtu", "mesh_quality.json", "blade.csv"):
            assert (out / name / f).exists(), f
        summary = json.loads((out / name / "summary.json").read_text())
        assert summary["solver"] == "euler" and summary["converged"] is True
        assert abs(summary["mass_flow_error"]) < 1e-6
        assert abs(summary["exit_mach"] - 0.8) < 0.02
        assert -63.0 < summary["exit_flow_angle_deg"] < -58.0
        assert summary["loss"] < 0.01  # inviscid: numerical entropy only
        surface = read_columns(out / name / "surface.csv")
        for side in ("suction", "pressure"):
            assert np.all(np.diff(surface[side]["s"]) > 0)
            assert np.all((surface[side]["mach_is"] >= 0) & (surface[side]["mach_is"] < 1.6))


def test_a1_has_a_leading_edge_rise_and_fall(euler_run):
    _, out = euler_run
    s = read_columns(out / "A1" / "surface.csv")["suction"]
    bump = suction_bump(s["x"], s["mach_is"])
    assert bump["depth"] > 0.01
    assert 0.02 < bump["x_max"] < 0.15


@pytest.mark.xfail(strict=True, reason="Table-1 A2 as printed has a stronger suction bump near x = 0.2 "
                   "than A1 (geometry: beta_s1 = 12.705 deg); see the module docstring")
def test_a2_removes_the_suction_bump_of_a1(euler_run):
    _, out = euler_run
    bumps = {}
    for name in ("A1", "A2"):
        s = read_columns(out / name / "surface.csv")["suction"]
        bumps[name] = suction_bump(s["x"], s["mach_is"])["depth"]
    assert bumps["A2"] < 0.5 * bumps["A1"]


def test_compare_table_from_the_run(euler_run):
    _, out = euler_run
    table = json.loads((out / "compare.json").read_text())["cases"]
    assert [r["case"] for r in table] == ["A1", "A2"]
    assert all(r["solver"] == "euler" and r["converged"] for r in table)


@pytest.fixture(scope="module")
def b_run(tmp_path_factory):
    """B1 and B2 (high deflection, 100 deg). The paper: B2 peaks slightly higher and further aft
    than B1 (x about 0.75 against 0.60). Ours: B2 peaks further aft (0.72 against 0.64 on the
    coarse mesh) but 0.016 lower (0.932 against 0.948, the same on the medium mesh)."""
    status, out = run_coarse(tmp_path_factory.mktemp("euler_b"), "euler", "B1", "B2")
    assert status == EXIT_OK
    return {r["case"]: r for r in json.loads((out / "compare.json").read_text())["cases"]}


def test_b2_peaks_further_aft_than_b1(b_run):
    assert 0.55 < b_run["B1"]["peak_suction_x"] < 0.70
    assert b_run["B2"]["peak_suction_x"] > b_run["B1"]["peak_suction_x"] + 0.04


@pytest.mark.xfail(strict=True, reason="B2 from Table 1 peaks 0.016 lower than B1 with our solver and geometry; "
                   "see the b_run fixture")
def test_b2_peaks_slightly_higher_than_b1(b_run):
    assert b_run["B2"]["peak_suction_mach"] > b_run["B1"]["peak_suction_mach"]
