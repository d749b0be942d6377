"""`bladegen bucket`: the loss bucket of one blade (bladegen.app.viscous.bucket), coupled on the
panel method, flagged points never drawn or labelled as converged, and its bad inputs."""

from __future__ import annotations

import csv
import json

import pytest
from helpers import CASES

from bladegen.app.case import load_case
from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.run.pipeline import case_section, evaluate
from bladegen.app.viscous.bucket import STATUSES, at_exit_mach, parse_incidence
from bladegen.app.viscous.inputs import boundary_layers
from bladegen.errors import CaseError


@pytest.mark.parametrize("text", ["-10:10", "a:b:3", "10:-10:3", "0:1:0", "0:0:3", "0:1:1000", "nan:1:3"])
def test_bad_incidence_ranges_are_refused_with_the_allowed_form(text):
    with pytest.raises(CaseError, match=rf"--incidence '{text}': expected LO:HI:N in degrees"):
        parse_incidence(text)


def test_incidences_are_evenly_spaced():
    assert list(parse_incidence("-10:10:5")) == [-10.0, -5.0, 0.0, 5.0, 10.0]
    assert list(parse_incidence("3:3:1")) == [3.0]


def test_bad_exit_mach_and_out_of_range_inlet_angles_are_clean_errors(tmp_path, capsys):
    assert main(["bucket", str(CASES / "A2"), "--incidence=0:1:2", "--exit-mach", "1.5", "--out",
                 str(tmp_path)]) == EXIT_INPUT
    assert "--exit-mach 1.5: " in capsys.readouterr().err
    assert main(["bucket", str(CASES / "A2"), "--incidence=80:90:2", "--out", str(tmp_path)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "--incidence: 90 deg makes the inlet angle 90 deg" in err and "Traceback" not in err


@pytest.mark.slow
def test_the_bucket_of_a2_flags_what_did_not_converge_and_matches_a_run_at_zero_incidence(tmp_path, capsys):
    """A2 at exit Mach 0.3, coarse points, i = -10, -5, 0 deg: all three converge. -10 did not
    before the shape-factor floor was stated in Hk (newton.Coupling.shape_floor): a suction
    station two behind transition sat on the floor H = 1.06 for all 120 Newton iterations. The
    design point's Y is that of the coupled boundary layers on the case's own blade (the same
    code path as `bladegen run`), to the csv's 10 digits."""
    assert main(["--quiet", "bucket", str(CASES / "A2"), "--incidence=-10:0:3", "--exit-mach", "0.3",
                 "--level", "coarse", "--out", str(tmp_path)]) == EXIT_OK
    root = tmp_path / "A2" / "bucket"
    with open(root / "bucket.csv") as f:
        rows = list(csv.DictReader(f))
    data = json.loads((root / "bucket.json").read_text())
    assert [float(r["incidence"]) for r in rows] == [-10.0, -5.0, 0.0]
    assert all(r["status"] in STATUSES for r in rows)
    assert data["reynolds"] == 8e5 and data["exit_mach"] == 0.3 and data["design_inlet_angle"] == 0.0
    for row in rows:
        if row["status"] == "converged":
            assert row["reason"] == "" and 0.01 < float(row["profile_loss"]) < 0.05
            assert row["method"] == "coupled (panel)"
        else:  # a flagged point says why
            assert row["reason"]
    assert [r["status"] for r in rows] == ["converged"] * 3, [r["reason"] for r in rows]
    case = at_exit_mach(load_case(CASES / "A2"), 0.3)
    run = evaluate(case, "panel", "coarse", section=case_section(case))
    expected = boundary_layers(case, run.section, run.solution.surfaces, run.solution.summary)
    assert float(rows[2]["profile_loss"]) == pytest.approx(expected.profile_loss, rel=1e-9)  # 10 digits in the csv
    assert (root / "bucket.png").stat().st_size > 20_000
