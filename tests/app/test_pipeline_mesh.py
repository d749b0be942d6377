"""The mesh command and stage reuse: design and mesh are skipped when their inputs are unchanged."""

from __future__ import annotations

import json

import pytest
from helpers import fresh_case

from bladegen.app.cli import EXIT_INPUT, EXIT_OK, main
from bladegen.app.run.pipeline import MESH_PLOTS, MESH_TABLES, load_mesh
from bladegen.app.run.reuse import load_record


def copy_case(tmp_path, name="A2"):
    case = tmp_path / name
    fresh_case(name, case)
    return case


@pytest.mark.slow
def test_mesh_command_writes_files_and_reuses_stages(tmp_path):
    case = copy_case(tmp_path)
    assert main(["--quiet", "mesh", str(case), "--level", "coarse"]) == EXIT_OK
    out = case / "output"
    for name in MESH_TABLES + MESH_PLOTS:
        assert (out / name).exists(), name
    quality = json.loads((out / "mesh_quality.json").read_text())
    assert quality["level"] == "coarse" and quality["min_angle_deg"] >= 20.0
    first = load_record(out)
    mtime = (out / "mesh.msh").stat().st_mtime_ns
    mesh = load_mesh(out / "passage_mesh.npz")
    assert mesh.triangles.shape[0] == quality["n_cells"]
    assert set(mesh.surface_nodes) == {"suction", "pressure"}  # the stored mesh keeps its blade nodes
    # unchanged inputs: nothing is rewritten
    assert main(["--quiet", "mesh", str(case), "--level", "coarse"]) == EXIT_OK
    assert (out / "mesh.msh").stat().st_mtime_ns == mtime
    assert load_record(out) == first
    # a solver-only edit keeps design and mesh
    text = (case / "case.toml").read_text()
    (case / "case.toml").write_text(text.replace("exit_mach = 0.8", "exit_mach = 0.7"))
    assert main(["--quiet", "mesh", str(case), "--level", "coarse"]) == EXIT_OK
    assert (out / "mesh.msh").stat().st_mtime_ns == mtime
    # a geometry edit redoes both
    (case / "case.toml").write_text(text.replace("end_angle = -65.0", "end_angle = -64.5"))
    assert main(["--quiet", "mesh", str(case), "--level", "coarse"]) == EXIT_OK
    second = load_record(out)
    assert second["design"]["digest"] != first["design"]["digest"]
    assert second["mesh"]["digest"] != first["mesh"]["digest"]


def test_mesh_of_unmeshable_geometry_is_a_clean_error(tmp_path, capsys):
    case = copy_case(tmp_path, "A2_coordinates")
    text = (case / "case.toml").read_text()
    # a pitch of 0.05 chords makes the blade overlap its neighbour: refused before meshing (and
    # before the panel method, which needs no mesh: bladegen.app.run.pipeline.require_passage)
    (case / "case.toml").write_text(text.replace("pitch = 1.1547005383792515", "pitch = 0.05"))
    assert main(["mesh", str(case)]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "the blade overlaps its neighbour one pitch above" in err and "pitch S/b = 0.05 is too small" in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (case / "output" / "mesh.msh").exists()
