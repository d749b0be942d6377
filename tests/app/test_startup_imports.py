"""The command line imports what a command uses when it uses it: its help and the parsing and
checking of a case load none of gmsh, meshio, matplotlib or MKL (a structural test, in a fresh
interpreter, not a timing test; benchmarks/bench_startup.py times them)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("gmsh", "meshio", "matplotlib", "mkl", "numba")
"""Top-level modules a case check must not import (MKL: the library or its Python package; numba:
the Euler solver's kernels, loaded when a solve imports them)."""


def imported_after(code: str) -> dict:
    """Which heavy modules are in sys.modules after ``code`` runs in a fresh interpreter, and
    whether libmkl_rt was loaded (solver.euler.pardiso.MKL)."""
    probe = f"""
import json, sys
{code}
pardiso = sys.modules.get("solver.euler.pardiso")
print(json.dumps({{"modules": sorted({{m.split(".")[0] for m in sys.modules}} & set({HEAVY!r})),
                  "numpy": "numpy" in sys.modules, "scipy": "scipy" in sys.modules,
                  "mkl_loaded": pardiso is not None and pardiso.MKL not in (None, pardiso.NOT_LOADED)}}))
"""
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_command_line_and_its_help_import_no_numerics():
    found = imported_after("import bladegen.app.cli as cli\ncli.build_parser().format_help()")
    assert found == {"modules": [], "numpy": False, "scipy": False, "mkl_loaded": False}


@pytest.mark.parametrize("case", ["A1", "A2_coordinates"])
def test_parsing_and_checking_a_case_loads_no_mesher_plots_or_mkl(case):
    found = imported_after(f"""
from bladegen.app.cli import main
assert main(["--quiet", "check", "cases/{case}"]) in (0, 4)
from bladegen.app.case import load_case
load_case("cases/{case}")
""")
    assert found["modules"] == [] and not found["mkl_loaded"], found


def test_checking_and_designing_a_parametric_blade_imports_no_scipy(tmp_path):
    """scipy's import alone (any subpackage: its array-API layer and docstring rewriting) costs
    about 0.3-0.4 s of CPU with scipy 1.17; the geometry library finds roots (bladegen.roots)
    and nearest points (bladegen.nearest) with numpy, so check and design start without it.
    A coordinate file still needs scipy.interpolate."""
    found = imported_after(f"""
from bladegen.app.cli import main
assert main(["--quiet", "check", "cases/A2"]) in (0, 4)
assert main(["--quiet", "design", "cases/A1", "--no-plots", "--out", {str(tmp_path)!r}]) == 0
""")
    assert not found["scipy"], found


def test_a_case_with_euler_settings_reads_them_without_mkl(tmp_path):
    case = tmp_path / "A2"
    case.mkdir()
    text = (ROOT / "cases" / "A2" / "case.toml").read_text()
    (case / "case.toml").write_text(text + '\n[solver.euler]\nlinear_solver = "superlu"\n')
    found = imported_after(f"""
from bladegen.app.case import load_case
assert load_case({str(case)!r}).solver.settings["euler"].linear_solver == "superlu"
""")
    assert found["modules"] == [] and not found["mkl_loaded"], found


def test_design_without_pictures_imports_no_plotting_or_mesher(tmp_path):
    """gmsh is the one heavy module: its OpenCASCADE kernel writes blade.step and blade.iges. The
    viscous-inviscid coupling (scipy.interpolate and the boundary-layer solver) waits for a run."""
    found = imported_after(f"""
from bladegen.app.cli import main
assert main(["--quiet", "design", "cases/A1", "--no-plots", "--out", {str(tmp_path)!r}]) == 0
assert "solver.interaction" not in sys.modules and "scipy.interpolate" not in sys.modules, "coupling imported"
""")
    assert found["modules"] == ["gmsh"] and not found["mkl_loaded"], found
    assert (tmp_path / "A1" / "blade.step").exists()
    assert (tmp_path / "A1" / "geometry.json").exists()
