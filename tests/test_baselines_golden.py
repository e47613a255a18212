"""The baselines.* vectors replay from their transcripts alone, and a broken transcript is refused."""

import copy
import json
from pathlib import Path

import pytest

from reference import golden

GOLDEN = Path(__file__).resolve().parent.parent / "fixtures" / "golden"
SUITES = ["baselines.cot", "baselines.progprompt", "baselines.llm_mcts", "baselines.llm_mcts_oracle"]


@pytest.mark.parametrize("name", SUITES)
def test_every_case_replays_to_its_expected_output(name):
    suite = golden.all_suites()[name]
    paths = sorted((GOLDEN / name).glob("*.json"))
    assert len(paths) >= 8
    for path in paths:
        doc = json.loads(path.read_text(encoding="utf-8"))
        got = json.loads(golden.compact_json(golden.run_input(suite, doc["input"])))
        assert got == doc["expected"], path.name


@pytest.mark.parametrize("name", SUITES)
def test_a_missing_world_answer_is_a_case_error(name):
    suite = golden.all_suites()[name]
    doc = json.loads(sorted((GOLDEN / name).glob("*.json"))[0].read_text(encoding="utf-8"))
    broken = copy.deepcopy(doc["input"])
    broken["world"]["attempts"] = {}
    with pytest.raises(golden.CaseError, match="world transcript has no answer"):
        golden.run_input(suite, broken)


def test_a_malformed_budget_is_a_case_error():
    suite = golden.all_suites()["baselines.cot"]
    doc = json.loads(sorted((GOLDEN / "baselines.cot").glob("*.json"))[0].read_text(encoding="utf-8"))
    with pytest.raises(golden.CaseError, match="budget"):
        golden.run_input(suite, {**doc["input"], "budget": {"calls": 3}})


def _belief_case() -> dict:
    path = sorted((GOLDEN / "baselines.llm_mcts").glob("*.json"))[0]
    return json.loads(path.read_text(encoding="utf-8"))["input"]


def test_llm_mcts_replays_its_simulations_from_the_belief_transcript():
    """The belief vectors pin the simulations: without the belief transcript nothing runs, and a
    missing simulated attempt is a case error."""
    suite = golden.all_suites()["baselines.llm_mcts"]
    data = _belief_case()
    assert data["belief"]["loads"] and data["belief"]["attempts"]
    with pytest.raises(golden.CaseError, match="belief"):
        golden.run_input(suite, {k: v for k, v in data.items() if k != "belief"})
    broken = copy.deepcopy(data)
    broken["belief"]["attempts"] = {}
    with pytest.raises(golden.CaseError, match="belief transcript has no answer"):
        golden.run_input(suite, broken)


def test_llm_mcts_refuses_a_belief_world_it_did_not_sample():
    """The sampled documents are part of the contract: one changed node makes the replay stop."""
    suite = golden.all_suites()["baselines.llm_mcts"]
    broken = copy.deepcopy(_belief_case())
    node = broken["belief"]["documents"][-1]["nodes"][-1]
    node["class_name"] += "_x"
    with pytest.raises(golden.CaseError, match="differs from the transcript"):
        golden.run_input(suite, broken)
