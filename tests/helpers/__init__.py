"""Helpers shared by the tests: repository paths and a coarse pipeline run.

Imported as ``helpers`` (pytest puts ``tests/`` on the path, see ``pyproject.toml``); fixtures
stay in ``conftest.py``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CASES = REPO / "cases"
PAPER_BLADES = ("A1", "A2", "B1", "B2")
SHARED = REPO.parent / "shared"


def fresh_case(name: str, target: Path) -> Path:
    """A copy of ``cases/<name>`` at ``target`` without its ``output`` folder (a user's run of the
    README's main job leaves one there); returns ``target``."""
    shutil.copytree(CASES / name, target, ignore=shutil.ignore_patterns("output"))
    return target


def without_viscous(text: str) -> str:
    """A case file's text without its [viscous] table (A1 and A2 have one), for a test that
    appends its own."""
    import tomlkit

    document = tomlkit.parse(text)
    document.pop("viscous", None)
    return tomlkit.dumps(document)


def run_coarse(out: Path, solver: str, *names: str) -> tuple[int, Path]:
    """`bladegen run` of the named paper cases on the coarse mesh into `out`; (exit status, out)."""
    from bladegen.app.cli import main

    status = main(["--quiet", "run", *(str(CASES / n) for n in names), "--solver", solver,
                   "--level", "coarse", "--out", str(out)])
    return status, out
