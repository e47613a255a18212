"""`lhref golden gen` reaches every branch of the transcript, baseline and DAHLIA suites (docs/porting.md,
"Checking and fuzzing a port"): every reason a search or a baseline episode ends with, configurations other
than the defaults, nodes whose subtask the world cannot read, every prompt kind and replanning combination,
every sandbox status and every DAHLIA episode status."""

from __future__ import annotations

from collections import Counter

import pytest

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


BASELINE_REASONS = {
    "baselines.cot": {"finished", "replan budget spent", "action budget spent", "LLM call budget spent"},
    "baselines.progprompt": {"finished", "replan budget spent", "action budget spent", "LLM call budget spent"},
    "baselines.llm_mcts": {"the agent judges the goal done", "no action proposed", "action budget spent",
                           "LLM call budget spent"},
    "baselines.llm_mcts_oracle": {"goal reached", "no valid action found", "expansion budget spent",
                                  "action budget spent"},
}


@pytest.mark.parametrize("suite", sorted(BASELINE_REASONS))
def test_generated_baseline_episodes_end_for_every_reason_under_many_configurations(suite):
    inputs, outputs = answers(suite, 40)
    assert {out["reason"] for out in outputs} == BASELINE_REASONS[suite]
    assert {out["success"] for out in outputs} == {True, False}
    assert len({golden.compact_json([d["config"], d["budget"]]) for d in inputs}) > 20
    assert any(text == "I am not sure what to do here." for d in inputs for call in d["llm"]
               for text in call["response"]["texts"])  # unreadable answers


def test_generated_prompts_reach_every_kind_and_every_replanning_combination():
    inputs, outputs = answers("dahlia.prompt", 200)
    assert {d["kind"] for d in inputs} == {"planner", "cap", "reporter", "parse_obj_name", "parse_position",
                                           "parse_function", "parse_completion"}
    planners = [(d, out["text"]) for d, out in zip(inputs, outputs) if d["kind"] == "planner"]
    sections = {("# Code Plan of the Previous Episode\n" in text, "# Feedback from the Previous Episodes\n" in text,
                 d["cot"]) for d, text in planners}
    assert sections == {(code, feedback, cot) for code in (True, False) for feedback in (True, False)
                        for cot in (True, False)}
    assert any(d.get("previous_code", "x").strip() == "" and "previous_code" in d for d, _ in planners)
    assert any(not n.isascii() for d in inputs for n in d.get("objects", []))


def test_generated_plans_reach_every_sandbox_status():
    inputs, outputs = answers("sandbox.verdict", 30)
    assert {out["status"] for out in outputs} == {"ok", "error", "rejected", "budget_exceeded"}
    assert {out["error"]["type"] for out in outputs if out["status"] == "budget_exceeded"} == {
        "StepBudgetExceeded", "ActionBudgetExceeded"}
    assert len({golden.compact_json(d["budgets"]) for d in inputs}) > 3


def test_generated_dahlia_runs_reach_every_episode_status_variant_and_verdict():
    inputs, outputs = answers("dahlia.episode", 30)
    episodes = [e for out in outputs for e in out["episodes"]]
    assert {e["status"] for e in episodes} == {"ok", "error", "rejected", "budget_exceeded", "no_code"}
    assert {d["variant"]["name"] for d in inputs} == {"full", "planner-only", "random", "cap"}
    assert {out["reported_success"] for out in outputs} == {True, False}
    assert any(e["helpers"] for e in episodes) and any(e["report"].get("note") for e in episodes)
    assert any(len(out["episodes"]) > 1 for out in outputs)
    assert len({golden.compact_json(d["config"]) for d in inputs}) > 10
