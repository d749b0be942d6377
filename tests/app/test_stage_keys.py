"""Stage keys carry the code that computes each stage: a changed code digest reruns the stage (and
those after it) and says why with --verbose; unchanged code and inputs reuse every stage."""

from __future__ import annotations

import re

from helpers import fresh_case, without_viscous

from bladegen.app.run import reuse
from bladegen.app.cli import EXIT_OK, main


def stage_lines(text: str) -> dict[str, str]:
    """The --verbose lines '  <stage>: <note>' by stage name."""
    return dict(re.findall(r"^  (design|mesh|solve_\w+|viscous): (.*)$", text, flags=re.M))


def test_code_digest_follows_the_package_source(tmp_path, monkeypatch):
    package = tmp_path / "digestpkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "model.py").write_text("A = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    reuse.code_digest.cache_clear()
    first = reuse.code_digest("digestpkg")
    assert reuse.code_digest("digestpkg") == first  # cached, and stable
    (package / "sub" / "model.py").write_text("A = 2\n")
    assert reuse.code_digest("digestpkg") == first  # once per process
    reuse.code_digest.cache_clear()
    second = reuse.code_digest("digestpkg")
    assert second != first
    (package / "sub" / "notes.txt").write_text("not code")
    reuse.code_digest.cache_clear()
    assert reuse.code_digest("digestpkg") == second  # only *.py files count
    reuse.code_digest.cache_clear()


def test_changed_solver_code_reruns_the_solve_and_says_why(tmp_path, monkeypatch, capsys):
    case = fresh_case("A1", tmp_path / "A1")
    (case / "case.toml").write_text(without_viscous((case / "case.toml").read_text()))  # design and solve only
    command = ["--verbose", "run", str(case), "--solver", "panel", "--no-plots"]
    assert main(command) == EXIT_OK
    first = stage_lines(capsys.readouterr().out)
    assert first == {"design": first["design"], "solve_panel": first["solve_panel"]}
    assert all(note.endswith("ran because no earlier run recorded") for note in first.values()), first

    assert main(command) == EXIT_OK  # nothing changed: both reused
    assert stage_lines(capsys.readouterr().out) == {"design": "reused", "solve_panel": "reused"}

    real = reuse.code_digest
    monkeypatch.setattr(reuse, "code_digest", lambda package: "0" * 64 if package == "solver" else real(package))
    assert main(command) == EXIT_OK  # as after an upgrade of the solver package
    third = stage_lines(capsys.readouterr().out)
    assert third["design"] == "reused"
    assert third["solve_panel"].endswith("ran because changed: solver's code"), third

    monkeypatch.setattr(reuse, "code_digest", lambda package: "1" * 64 if package == "bladegen" else real(package))
    assert main(command) == EXIT_OK  # the geometry code changed: the design reruns, the solve follows it
    fourth = stage_lines(capsys.readouterr().out)
    assert fourth["design"].endswith("ran because changed: bladegen's code"), fourth
    assert "the design" in fourth["solve_panel"] and "solver's code" in fourth["solve_panel"], fourth


def test_edited_inputs_and_missing_outputs_are_the_reason(tmp_path, capsys):
    case = fresh_case("A1", tmp_path / "A1")
    (case / "case.toml").write_text(without_viscous((case / "case.toml").read_text()))  # design and solve only
    command = ["--verbose", "run", str(case), "--solver", "panel", "--no-plots"]
    assert main(command) == EXIT_OK
    capsys.readouterr()
    text = (case / "case.toml").read_text()
    (case / "case.toml").write_text(text.replace("exit_mach = 0.8", "exit_mach = 0.7"))
    assert main(command) == EXIT_OK
    lines = stage_lines(capsys.readouterr().out)
    assert lines["design"] == "reused" and lines["solve_panel"].endswith("ran because changed: [flow]"), lines
    (case / "output" / "surface.csv").unlink()
    assert main(command) == EXIT_OK
    assert stage_lines(capsys.readouterr().out)["solve_panel"].endswith("ran because missing or damaged: surface.csv")


def test_a_record_without_inputs_is_rerun(tmp_path):
    key = reuse.StageKey.of("design", {"[cascade]": {"pitch": 1.0}}, ("bladegen",))
    reuse._store(tmp_path, {"design": {"digest": "an old digest", "outputs": []}})
    assert reuse.rerun_reason(tmp_path, "design", key, ()) == "recorded by an earlier bladegen without its inputs"
    reuse.record(tmp_path, "design", key, ())
    assert reuse.rerun_reason(tmp_path, "design", key, ()) is None
