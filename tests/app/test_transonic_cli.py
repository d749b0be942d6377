"""Transonic exits through the application: the case takes exit_mach up to solver.gas.EXIT_MACH_MAX,
the panel method answers a sonic exit with one clean message (exit 2) naming the Euler solver."""

from __future__ import annotations

from helpers import CASES

from bladegen.app.cli import EXIT_INPUT, main


def test_the_panel_method_refuses_a_transonic_exit_in_one_message(tmp_path, capsys):
    case = tmp_path / "A2"
    case.mkdir()
    text = (CASES / "A2" / "case.toml").read_text()
    assert "exit_mach = 0.8\n" in text
    (case / "case.toml").write_text(text.replace("exit_mach = 0.8\n", "exit_mach = 1.1\n"))
    assert main(["--quiet", "solve", str(case), "--solver", "panel", "--out", str(tmp_path / "out")]) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1
    assert "[flow] exit_mach = 1.1: the panel method has no answer" in err and "--solver euler" in err
