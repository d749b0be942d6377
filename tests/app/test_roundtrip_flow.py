"""The coordinate-file round trip gives the same flow as the parametric case.

cases/A2_coordinates holds the Selig file bladegen wrote for A2 (10 decimals); its imported
surfaces lie within 2e-10 of the parametric ones (tests/test_coordinates.py). Both cases are
re-clustered and meshed independently, so the meshes differ in the placement of the points by
O(spacing) along the surface: the surface Mach numbers then agree to the discretisation error
of the coarse mesh, well inside 0.01 away from the leading and trailing edges (x in 0.05..0.95).
The exit flow angle agrees to 0.05 deg.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import CASES

from bladegen.app.cli import EXIT_OK, main
from bladegen.app.review.compare import read_columns


@pytest.mark.slow
def test_imported_a2_gives_the_parametric_flow(tmp_path):
    for name in ("A2", "A2_coordinates"):
        assert main(["--quiet", "solve", str(CASES / name), "--solver", "euler", "--level", "coarse",
                     "--out", str(tmp_path)]) == EXIT_OK
    a, b = (read_columns(tmp_path / n / "surface.csv") for n in ("A2", "A2_coordinates"))
    for side in ("suction", "pressure"):
        inside = (a[side]["x"] > 0.05) & (a[side]["x"] < 0.95)
        other = np.interp(a[side]["s"], b[side]["s"], b[side]["mach_is"])
        assert np.max(np.abs(other - a[side]["mach_is"])[inside]) < 0.01, side
    sa, sb = (json.loads((tmp_path / n / "summary.json").read_text()) for n in ("A2", "A2_coordinates"))
    assert abs(sa["exit_flow_angle_deg"] - sb["exit_flow_angle_deg"]) < 0.05


@pytest.mark.slow
def test_interrupted_run_leaves_earlier_outputs_intact(tmp_path, monkeypatch):
    root = tmp_path / "out"
    out = root / "A1"
    assert main(["--quiet", "solve", str(CASES / "A1"), "--solver", "panel", "--level", "coarse",
                 "--out", str(root)]) == EXIT_OK
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    import solver.panel.adapter

    monkeypatch.setattr(solver.panel.adapter, "solve_cascade", interrupted)
    assert main(["--quiet", "solve", str(CASES / "A1"), "--solver", "panel", "--level", "medium",
                 "--out", str(root)]) == 130
    after = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert after == before
    assert not [p for p in out.iterdir() if p.name.startswith(".staging")]
