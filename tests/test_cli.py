"""The `lhref` command line: help everywhere, `python -m reference` is `lhref`, the demo's contract."""

import json
import subprocess
import sys

import pytest

from reference.cli import build_parser, main


def _subcommand_paths(parser, prefix=()):
    for action in parser._actions:
        if action.__class__.__name__ == "_SubParsersAction":
            for name, sub in action.choices.items():
                yield prefix + (name,)
                yield from _subcommand_paths(sub, prefix + (name,))


PATHS = sorted(_subcommand_paths(build_parser()))


def test_top_level_help_lists_the_commands(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    for command in ("demo", "golden"):
        assert command in out


@pytest.mark.parametrize("path", PATHS, ids=[" ".join(p) for p in PATHS])
def test_every_subcommand_has_help(capsys, path):
    with pytest.raises(SystemExit) as exit_:
        main([*path, "--help"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.startswith("usage: lhref " + " ".join(path))


def test_python_dash_m_reference_is_lhref():
    proc = subprocess.run([sys.executable, "-m", "reference", "demo", "--fig2", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] == "SUCCESS"


def test_fig2_demo_forces_a_backtrack_and_reports_the_visit_order(capsys):
    assert main(["demo", "--fig2", "--json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert trace["targets"] == ["0.0", "0.1.0"]
    assert trace["visits"] == ["0", "0.0", "0.1", "0.2", "0.2.0", "0.2.0.0", "0.2.0.0.0"]
    assert trace["outcomes"] == [True, False, False, True, True, True, True]


def test_fig2_demo_text_shows_the_tree_and_visits(capsys, tmp_path):
    dot = tmp_path / "tree.dot"
    assert main(["demo", "--fig2", "--dot", str(dot)]) == 0
    out = capsys.readouterr().out
    assert "(root)" in out and "Visit order:" in out and "FAIL Acquire(plate, fridge)" in out
    assert "Status: SUCCESS" in out
    assert dot.read_text(encoding="utf-8").startswith("digraph task_tree {")


def test_an_unwritable_dot_path_is_one_line_error():
    proc = subprocess.run([sys.executable, "-m", "reference", "demo", "--fig2", "--dot", "/nonexistent-dir/x.dot"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
