"""`lhref golden gen` reaches every branch of the transcript suites (docs/porting.md, "Checking and fuzzing a
port"): every reason a search ends with, configurations other than the defaults, and in episodes nodes whose
subtask the world cannot read."""

from __future__ import annotations

from collections import Counter

from reference import golden
from reference.golden.tools import generate

SUITES = golden.all_suites()


def answers(name: str, n: int) -> tuple[list[dict], list[dict]]:
    inputs = list(generate(SUITES[name], n, 0))
    return inputs, [golden.run_input(SUITES[name], data) for data in inputs]


def test_generated_searches_end_for_every_reason_under_many_configurations():
    inputs, outputs = answers("astar.search", 30)
    reasons = Counter(out["reason"] for out in outputs)
    assert set(reasons) == {"already done", "done", "open list empty", "expansion budget spent"}, reasons
    assert len({golden.compact_json(d["config"]) for d in inputs}) > 20


def test_generated_episodes_hold_unreadable_subtasks_and_both_verdicts():
    inputs, outputs = answers("tta.episode", 12)
    reasons = Counter(run["reason"].split(":")[0] for out in outputs for run in out["subtasks"])
    assert reasons["invalid subtask"] > 0 and reasons["already done"] > 0 and reasons["done"] > 0, reasons
    assert {out["status"] for out in outputs} == {"SUCCESS", "FAILURE"}
    assert any(isinstance(v, dict) for d in inputs for v in d["world"]["done"].values())
    assert len({golden.compact_json(d["config"]) for d in inputs}) == len(inputs)
