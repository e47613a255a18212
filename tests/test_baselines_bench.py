"""`lhref bench table1|table2|brittleness|scaling`: worker-count independence, budgets of TTA*, bad input."""

import json

import pytest

from reference.baselines.episode import Budget
from reference.cli import main
from reference.commands import bench_household as bench
from reference.harness import household
from reference.harness.bench_runner import METHODS, run_episode


def test_workers_1_and_2_agree(capsys):
    outs = []
    for workers in ("1", "2"):
        assert main(["bench", "table2", "--limit", "2", "--seeds", "1", "--workers", workers, "--json"]) == 0
        rows = json.loads(capsys.readouterr().out)["rows"]
        outs.append([{k: v for k, v in r.items() if k != "wall_s"} for r in rows])
    assert outs[0] == outs[1] and {r["method"] for r in outs[0]} == set(bench.TABLE2_METHODS)


@pytest.mark.parametrize("method", METHODS)
def test_every_method_stays_within_a_small_budget(method):
    budget = Budget(llm_calls=12, actions=6, expansions=4)
    out = run_episode(method, household.task("base", "hard", 0), 0, budget)
    assert out["llm_calls"] <= budget.llm_calls and out["attempts"] <= budget.actions


@pytest.mark.parametrize("argv", [["table1", "--seeds", "0"], ["table2", "--limit", "0"],
                                  ["scaling", "--workers", "0"]])
def test_bad_bench_input_is_one_line_and_exit_2(argv, capsys):
    assert main(["bench", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("lhref: error:")


def test_brittleness_is_eq10_of_base_simple_and_hard():
    table = [{"method": "a", "difficulty": "simple", "sr": 80.0}, {"method": "a", "difficulty": "hard", "sr": 40.0},
             {"method": "b", "difficulty": "simple", "sr": 0.0}, {"method": "b", "difficulty": "hard", "sr": 0.0}]
    assert bench.brittleness(table) == {"a": 50.0, "b": None}


def test_slope_is_least_squares():
    assert bench.slope([1, 2, 3], [2, 4, 6]) == pytest.approx(2.0)
    assert bench.slope([1, 1], [3, 5]) == 0.0


def test_brittleness_writes_a_labelled_svg(tmp_path, capsys):
    svg = tmp_path / "b.svg"
    assert main(["bench", "brittleness", "--limit", "1", "--seeds", "1", "--svg", str(svg), "--json"]) == 0
    text = svg.read_text(encoding="utf-8")
    assert text.startswith("<svg") and "brittleness" in text and "legend" in text
    assert "brittleness" in json.loads(capsys.readouterr().out)
