"""Shared fixtures: the paper's four blades, built once per test session."""

from __future__ import annotations

import pytest
from helpers import CASES, PAPER_BLADES

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section


@pytest.fixture(scope="session")
def paper_cases():
    return {name: load_case(CASES / name) for name in PAPER_BLADES}


@pytest.fixture(scope="session")
def paper_blades(paper_cases):
    return {name: case_section(case) for name, case in paper_cases.items()}
