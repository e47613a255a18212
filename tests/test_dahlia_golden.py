"""The DAHLIA golden suites: transcripts replay to the same prompts, bad input is a CaseError, mismatches are plan errors."""

import copy
import json
from pathlib import Path

import pytest

from reference import golden

GOLDEN = Path(__file__).resolve().parent.parent / "fixtures" / "golden"
SUITES = golden.all_suites()


def cases(suite):
    return [json.loads(p.read_text(encoding="utf-8")) for p in sorted((GOLDEN / suite).glob("*.json"))]


def results(suite):
    """The cases whose expected value is a result (not an ``error-*`` case outside the domain)."""
    return [doc for doc in cases(suite) if "error" not in doc["expected"]]


@pytest.mark.parametrize("suite, minimum", [("dahlia.prompt", 8), ("sandbox.verdict", 12), ("dahlia.episode", 8)])
def test_each_dahlia_suite_has_enough_cases(suite, minimum):
    assert len(cases(suite)) >= minimum


def test_replayed_episodes_send_exactly_the_recorded_requests():
    for doc in results("dahlia.episode"):
        recorded = [{"purpose": e["purpose"], "sha256": e["sha256"]} for e in doc["input"]["llm"]]
        assert doc["expected"]["requests"] == recorded, doc["case"]


def test_episode_vectors_cover_success_failure_repair_and_bad_output():
    docs = {d["case"]: d["expected"] for d in results("dahlia.episode")}
    assert any(e["reported_success"] for e in docs.values()) and any(not e["reported_success"] for e in docs.values())
    assert any(len(e["episodes"]) > 1 for e in docs.values())
    assert docs["hostile-plan-then-helper"]["episodes"][0]["status"] == "rejected"
    assert docs["hostile-plan-then-helper"]["episodes"][1]["helpers"]


def test_planner_prompt_vector_has_appendix_a_sections_in_order():
    doc = next(d for d in cases("dahlia.prompt") if d["case"] == "planner-with-feedback")
    text = doc["expected"]["text"]
    order = ["Existing Method Explanations", "Orientations in the Coordinate System", "General Requirements",
             "Task Examples", "Code Plan of the Previous Episode", "Feedback from the Previous Episodes", "Current Task"]
    assert [text.index(f"# {t}\n") for t in order] == sorted(text.index(f"# {t}\n") for t in order)
    assert "put_first_on_second(obj1, obj2) -> bool" in text and "left: y-    right: y+    front: x+" in text


def test_a_plan_that_strays_from_the_transcript_is_a_replay_mismatch_error():
    doc = next(d for d in cases("sandbox.verdict") if d["case"] == "stack-two-blocks")
    data = copy.deepcopy(doc["input"])
    data["code"] = "put_first_on_second('small orange block with obj_id 5', 'orange zone with obj_id 1')\n"
    out = golden.run_input(SUITES["sandbox.verdict"], data)
    assert out["status"] == "error" and out["error"]["type"] == "ReplayMismatch"


@pytest.mark.parametrize("suite, mutate", [
    ("dahlia.prompt", lambda d: d.pop("kind")),
    ("dahlia.prompt", lambda d: d.update(kind="sonnet")),
    ("dahlia.prompt", lambda d: d.update(api_docs=[1])),
    ("sandbox.verdict", lambda d: d.pop("transcript")),
    ("sandbox.verdict", lambda d: d.update(budgets={"bogus": 1})),
    ("dahlia.episode", lambda d: d.pop("llm")),
    ("dahlia.episode", lambda d: d.update(variant={"name": "full"})),
])
def test_malformed_inputs_are_case_errors(suite, mutate):
    data = copy.deepcopy(cases(suite)[0]["input"])
    mutate(data)
    with pytest.raises(golden.CaseError):
        golden.run_input(SUITES[suite], data)


def test_a_truncated_llm_transcript_ends_the_run_without_crashing():
    doc = next(d for d in cases("dahlia.episode") if len(d["expected"]["episodes"]) > 1)
    data = copy.deepcopy(doc["input"])
    data["llm"] = data["llm"][:1]
    out = golden.run_input(SUITES["dahlia.episode"], data)
    assert out["reported_success"] is False and out["episodes"]
