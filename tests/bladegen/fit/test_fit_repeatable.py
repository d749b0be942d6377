"""The fit gives the same case from run to run (issue 24, task MB).

A held nose (bladegen.fit.nose, bladegen.fit.start's big nose) fixes beta_c and delta from the points'
circle; `LeadingEdgeParameters.with_vector` ignores their slots, so a solve that frees them sees columns of
round-off only (measured on A1 with the 0.008 b circle: norms 1e-9 and 4.5e-9 against 1.7e-3..3.1e5 for the
rest, from the warm-started throat placement). MINPACK scales them by those norms (x_scale="jac"), and its
first joined step moved beta_c by -+3.5e16 with a sign and size set by round-off, which differed between
processes: scipy 1.17.1's qrfac, recomputing the norm of a nearly dependent column, reads one element past
the Jacobian (valgrind: "Invalid read of size 8 ... 0 bytes after a block" allocated in minpack_lmder), so
the heap's contents entered the step (docs/fitting.md, "Why the A1 circle fit changed from run to run").
So no solve frees a held nose's slots (bladegen.fit.solve.Problem).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fit_blades import exported_start
from helpers.real_blade import write_real_case

from bladegen.fit.solve import Problem

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def a1_start(paper_cases, tmp_path_factory):
    """The A1 points `bladegen design` writes, its throat circle and the fit's start (four nodes per surface)."""
    return exported_start("A1", paper_cases["A1"].blade.cascade, tmp_path_factory.mktemp("a1"))


def test_a_held_nose_frees_neither_beta_c_nor_delta(a1_start):
    """With the nose held, beta_c and delta (vector slots 0 and 1) are left out of every solve, whether the
    solve frees all parameters (the fair and the joined fits) or names them; without it they stay free."""
    points, throat, start = a1_start
    le = start.leading_edge
    held = start.with_leading_edge(le.with_held_nose(0.008, le.construction_angle, (0.0, 0.0, np.log(1e-3), np.log(1e-3)),
                                                     (float(start.suction.nodes[0, 0]), float(start.pressure.nodes[0, 0]))))
    size = held.vector().size
    assert held.leading_edge.held_slots == (0, 1)
    for free in (None, np.arange(size)):
        problem = Problem(points, throat, held, free)
        assert problem.free.tolist() == list(range(2, size)), free
    assert Problem(points, throat, start).free.tolist() == list(range(start.vector().size))


def _fitted_bytes(source: Path, out: Path, perturb: int, seed: int) -> tuple[str, str]:
    """md5 of case.toml and fit/fit.json of `bladegen fit source` run in a fresh process whose fresh heap
    memory is filled with byte `perturb` (glibc's MALLOC_PERTURB_; other C libraries ignore it) and whose
    string hashes use `seed`, single-threaded."""
    env = dict(os.environ, PYTHONPATH=str(REPO), MALLOC_PERTURB_=str(perturb), PYTHONHASHSEED=str(seed),
               OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    subprocess.run([sys.executable, "-m", "bladegen.app.cli", "--quiet", "fit", str(source), "--out", str(out)],
                   env=env, cwd=REPO, check=True, capture_output=True)
    return tuple(hashlib.md5((out / name).read_bytes()).hexdigest() for name in ("case.toml", "fit/fit.json"))


@pytest.mark.slow  # two fits of the 404-point A1 circle file, 20 s CPU each (load 5)
def test_the_a1_circle_fit_is_the_same_in_two_processes(paper_cases, paper_blades, tmp_path):
    """A1 with the 0.008 b circle (tests/bladegen/fit/test_fit_round_nose.py's file) fitted in two processes
    with different heap contents and hash seeds writes the same bytes. Main before the fix (b10bc70) wrote
    three different case.toml files in four single-thread runs (PYTHONHASHSEED=0; the refused joint solve's RMS 1.1e-4 / 2.0e-4 b)."""
    source = write_real_case(tmp_path / "A1_nose", paper_blades["A1"], paper_cases["A1"].blade.cascade, decimals=5,
                             le_radius=0.008)
    first = _fitted_bytes(source, tmp_path / "first", perturb=85, seed=0)
    second = _fitted_bytes(source, tmp_path / "second", perturb=170, seed=1)
    assert first == second
