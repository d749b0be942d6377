"""fit.json and fit.png of a fit (A1, 120 points per surface, nodes left to the fit)."""

from __future__ import annotations

import json

import matplotlib.image
import numpy as np
import pytest

from bladegen.app.run.writers import export_points, selig_points
from bladegen.fit import BladePoints, fit_blade
from bladegen.fit.fit_picture import plot_fit


@pytest.fixture(scope="module")
def a1_fit(paper_blades, paper_cases):
    loop = selig_points(paper_blades["A1"], export_points(paper_blades["A1"], 120))
    cascade = paper_cases["A1"].blade.cascade
    points = BladePoints(loop[:120][::-1], loop[119:], cascade.resolved_pitch, cascade.inlet_angle, cascade.exit_angle)
    return fit_blade(points)


def test_fit_json(a1_fit):
    report = json.loads(a1_fit.to_json())
    assert report["tolerance"] == 1e-4 and report["tolerance_met"] is True
    for name in ("suction", "pressure"):
        surface = report["surfaces"][name]
        quality = a1_fit.surface(name).quality
        assert surface["nodes_used"] == 4 == len(surface["nodes"])
        assert surface["max_deviation"] == quality.max_deviation < 1e-8  # exact points; the throat measured on
        # their interpolant (120 points) is good to about 1e-9, and so is the fit that keeps it
        assert surface["rms_deviation"] <= surface["max_deviation"]
        at = surface["max_deviation_at"]
        assert set(at) == {"x", "y", "s"} and 0.0 <= at["s"] <= a1_fit.surfaces[name].length
        assert np.min(np.linalg.norm(a1_fit.points[name] - [at["x"], at["y"]], axis=1)) == 0.0  # a point of the file
        assert surface["reason"] == "tolerance met" and surface["attempts"][0]["kept"]
    assert report["surfaces"]["suction"]["throat_node"] == 3 and report["surfaces"]["pressure"]["throat_node"] is None
    assert report["cascade"]["throat"] == a1_fit.throat


def test_case_text_states_the_quality(a1_fit):
    text = a1_fit.case_toml("A1_fit", "A1 refitted")
    for name in ("suction", "pressure"):
        q = a1_fit.surface(name).quality
        assert f"#   {name}: 4 nodes, {q.points} points, max deviation {q.max_deviation:.3g}" in text
    assert 'name = "A1_fit"' in text and "throat_node = 3" in text and "trailing_edge" not in text


def test_fit_png(a1_fit, tmp_path):
    path = tmp_path / "fit.png"
    plot_fit(a1_fit, path, "A1 refitted")
    image = matplotlib.image.imread(path)
    assert image.shape[0] > 800 and image.shape[1] > 1200
    assert np.std(image[..., :3]) > 0.05  # not blank


def test_geometry_only():
    """bladegen.fit (plot included) imports nothing of the meshing or the flow solvers."""
    import subprocess
    import sys

    code = ("import sys, bladegen.fit, bladegen.fit.fit_picture; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('meshing', 'solver', 'gmsh')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
