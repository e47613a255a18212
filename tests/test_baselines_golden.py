"""The baselines.* vectors replay from their transcripts alone, and a broken transcript is refused."""

import copy
import json
from pathlib import Path

import pytest

from reference import golden

GOLDEN = Path(__file__).resolve().parent.parent / "fixtures" / "golden"
SUITES = ["baselines.cot", "baselines.progprompt", "baselines.llm_mcts_oracle"]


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
