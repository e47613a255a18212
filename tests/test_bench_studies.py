"""`lhref bench budget | sensitivity`: JSON shapes, the cap binds, a labelled SVG, bad input."""

import json

import pytest

from reference.cli import main
from reference.commands import bench_studies


def test_budget_json_rows_and_svg(tmp_path, capsys):
    svg = tmp_path / "b.svg"
    argv = ["bench", "budget", "--split", "base", "--difficulty", "hard", "--budgets", "10,400", "--limit", "2",
            "--json", "--svg", str(svg)]
    assert main(argv) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert {tuple(sorted(r)) for r in rows} == {("budget", "llm_calls", "method", "samples", "sr")}
    assert {r["method"] for r in rows} == set(bench_studies.BUDGET_METHODS) and {r["budget"] for r in rows} == {10, 400}
    for r in rows:
        assert r["llm_calls"] <= r["budget"] and r["samples"] >= r["llm_calls"]
    tta = {r["budget"]: r for r in rows if r["method"] == "tta"}
    assert tta[10]["llm_calls"] <= 10 < tta[400]["llm_calls"]  # the cap binds
    text = svg.read_text(encoding="utf-8")
    assert text.startswith("<svg") and "LLM-call budget per task" in text and "success rate SR (%)" in text
    assert all(m in text for m in bench_studies.BUDGET_METHODS)


def test_sensitivity_json_rows(capsys):
    assert main(["bench", "sensitivity", "--limit", "1", "--growths", "0,0.1", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert {tuple(sorted(r)) for r in rows} == {("correlation", "horizon_growth", "llm_calls", "method", "sr")}
    assert {(r["correlation"], r["horizon_growth"]) for r in rows} == {
        (c, g) for c in ("independent", "episode") for g in (0.0, 0.1)}


@pytest.mark.parametrize("argv", [["budget", "--budgets", "0"], ["budget", "--budgets", "x"],
                                  ["budget", "--split", "nowhere"], ["sensitivity", "--growths", "-1"]])
def test_bad_input_is_one_line_and_exit_2(argv, capsys):
    assert main(["bench", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("lhref: error:")
