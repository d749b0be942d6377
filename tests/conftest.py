"""Shared fixtures: the paper's four blades, built once per test session."""

from __future__ import annotations

from pathlib import Path

import pytest

from bladegen.blade import build_blade
from bladegen.case import load_case

REPO = Path(__file__).resolve().parents[1]
CASES = REPO / "cases"
PAPER_BLADES = ("A1", "A2", "B1", "B2")
SHARED = REPO.parent / "shared"


@pytest.fixture(scope="session")
def paper_cases():
    return {name: load_case(CASES / name) for name in PAPER_BLADES}


@pytest.fixture(scope="session")
def paper_blades(paper_cases):
    return {name: build_blade(case) for name, case in paper_cases.items()}


def run_coarse(out: Path, solver: str, *names: str) -> tuple[int, Path]:
    """`bladegen run` of the named paper cases on the coarse mesh into `out`; (exit status, out)."""
    from bladegen.cli import main

    status = main(["--quiet", "run", *(str(CASES / n) for n in names), "--solver", solver,
                   "--level", "coarse", "--out", str(out)])
    return status, out
