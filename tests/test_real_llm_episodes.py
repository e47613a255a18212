"""One TTA* episode and one DAHLIA episode end to end with a real model (SmolLM2-135M on llama.cpp's server).

The server is started by the test (or passed in: `lhref local-llm run -- pytest -m real_llm`).
Each run is recorded with --record, then replayed with --llm replay: and must print the same bytes.
What is asserted is the pipeline, not the score: every request was answered (and recorded), every
answer was either parsed or rejected with a reason, and the episode ended with a result.
"""

import json
import os
from types import SimpleNamespace

import pytest

from llm_stub.local_server import SMOLLM2_NAME, LocalServer
from llm_stub.recorded import load_records
from real_llm import require_real_llm
from reference.commands.fixtures import _run
from reference.harness.parse_audit import audit

pytestmark = pytest.mark.real_llm

TTA = ["tta", "--split", "base", "--difficulty", "simple", "--task", "0", "--json"]
DAHLIA = ["dahlia", "--task", "A", "--seed", "0", "--max-episodes", "1", "--json"]


@pytest.fixture(scope="module")
def server():
    """A server started here, or the one `lhref local-llm run -- pytest -m real_llm` passes in LHREF_LLM_URL."""
    if os.environ.get("LHREF_LLM_URL"):
        yield SimpleNamespace(base_url=os.environ["LHREF_LLM_URL"], name=os.environ.get("LHREF_LLM_MODEL", SMOLLM2_NAME))
        return
    require_real_llm()
    with LocalServer() as running:
        yield running


def record_then_replay(server, argv, path):
    status, out, err = _run([*argv, "--llm", f"openai:{server.base_url}", "--model", server.name,
                             "--llm-timeout", "600", "--llm-text-only", "--record", str(path)])
    assert status == 0, err
    records = load_records(path)
    replay_status, replayed, replay_err = _run([*argv, "--llm", f"replay:{path}"])
    assert replay_status == 0, replay_err
    assert replayed == out  # byte for byte
    return json.loads(out), records


def assert_every_answer_accounted_for(records):
    rates, log = audit(records)
    answers = sum(len(response.texts) for _, response in records)
    assert sum(r.answers for r in rates.values()) == answers
    assert sum(r.answers - r.parsed for r in rates.values()) == len(log)
    assert all(entry["reason"] and entry["reason"] != "unknown purpose" for entry in log)


def test_a_tta_episode_with_the_real_model(server, tmp_path):
    summary, records = record_then_replay(server, TTA, tmp_path / "tta.jsonl")
    assert len(records) == summary["llm_calls"] > 0  # every request answered and recorded
    assert {request.purpose for request, _ in records} >= {"plan"}
    assert_every_answer_accounted_for(records)
    assert isinstance(summary["success"], bool) and 0.0 <= summary["gcr"] <= 1.0  # it ended with a result
    assert summary["status"] and isinstance(summary["rejected_lines"], int)


def test_a_dahlia_episode_with_the_real_model(server, tmp_path):
    summary, records = record_then_replay(server, DAHLIA, tmp_path / "dahlia.jsonl")
    purposes = [request.purpose for request, _ in records]
    assert purposes[0] == "code_plan" and len(records) == summary["llm_calls"]
    assert_every_answer_accounted_for(records)
    assert isinstance(summary["success"], bool) and len(summary["episodes"]) == 1
