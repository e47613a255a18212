"""One TTA* episode and one open-loop DAHLIA episode end to end with a real model (SmolLM2-135M on llama.cpp's server).

The server is started for the episodes (or passed in: `lhref local-llm run -- pytest -m real_llm`).
Each run is recorded with --record, then replayed with --llm replay: and must print the same bytes.
What is asserted is the pipeline, not the score: every request was answered (and recorded), every
answer was either parsed or rejected with a reason, and the episode ended with a result.

The episodes run as commands in a job beside the rest of the suite, on the core pytest leaves idle
(tests/real_llm_episodes_job.py, tests/beside.py); these tests wait for it and check what it wrote.
"""

import json
from pathlib import Path

import pytest

from llm_stub.recorded import load_records
from reference.harness.parse_audit import audit

pytestmark = pytest.mark.real_llm


def record_then_replay(episodes, name):
    run = episodes[name]
    assert run["record"]["status"] == 0, run["record"]["err"]
    assert run["replay"]["status"] == 0, run["replay"]["err"]
    assert run["replay"]["out"] == run["record"]["out"]  # byte for byte
    return json.loads(run["record"]["out"]), load_records(Path(run["recording"]))


def assert_every_answer_accounted_for(records):
    rates, log = audit(records)
    answers = sum(len(response.texts) for _, response in records)
    assert sum(r.answers for r in rates.values()) == answers
    assert sum(r.answers - r.parsed for r in rates.values()) == len(log)
    assert all(entry["reason"] and entry["reason"] != "unknown purpose" for entry in log)


def test_a_tta_episode_with_the_real_model(real_model_episodes):
    summary, records = record_then_replay(real_model_episodes, "tta")
    assert len(records) == summary["llm_calls"] > 0  # every request answered and recorded
    assert {request.purpose for request, _ in records} >= {"plan"}
    assert_every_answer_accounted_for(records)
    assert isinstance(summary["success"], bool) and 0.0 <= summary["gcr"] <= 1.0  # it ended with a result
    assert summary["status"] and isinstance(summary["rejected_lines"], int)


def test_a_dahlia_episode_with_the_real_model(real_model_episodes):
    summary, records = record_then_replay(real_model_episodes, "dahlia")
    purposes = [request.purpose for request, _ in records]
    assert purposes[0] == "code_plan" and len(records) == summary["llm_calls"]
    assert_every_answer_accounted_for(records)
    assert isinstance(summary["success"], bool) and len(summary["episodes"]) == 1
