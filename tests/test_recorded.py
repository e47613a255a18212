"""Record and replay: a replay reproduces the recorded answers; misses and bad files are clear errors."""

import json

import pytest

from llm_stub.recorded import RecordingLLM, ReplayLLM, load_records
from reference.llm import LLMError, LLMRequest, LLMResponse, MeteredLLM, chat


class EchoLLM:
    def __init__(self):
        self.calls = 0

    def complete(self, request):
        self.calls += 1
        return LLMResponse(tuple(f"{request.purpose} #{self.calls}.{i}" for i in range(request.n)))


def req(text, purpose="plan", n=1):
    return LLMRequest(chat("system", text), purpose, n=n, temperature=0.5, seed=3)


def test_record_then_replay_gives_the_same_answers(tmp_path):
    path = tmp_path / "rec.jsonl"
    recorder = RecordingLLM(EchoLLM(), path)
    asked = [req("a"), req("b", n=2), req("a")]
    answers = [recorder.complete(r) for r in asked]
    replay = ReplayLLM.from_file(path)
    assert [replay.complete(r) for r in asked] == answers  # the second "a" gets the second recorded answer
    assert replay.complete(req("a")) == answers[2]  # the last answer repeats
    line = json.loads(path.read_text(encoding="utf-8").splitlines()[0])
    assert sorted(line) == ["key", "request", "response"] and line["key"] == asked[0].key()
    assert sorted(line["request"]) == ["messages", "n", "purpose", "seed", "temperature"]


def test_a_miss_names_the_purpose_key_and_nearest_request(tmp_path):
    path = tmp_path / "rec.jsonl"
    recorder = RecordingLLM(EchoLLM(), path)
    recorder.complete(req("Goal: put the plate in the sink", purpose="plan"))
    recorder.complete(req("Subtask: Acquire(plate, fridge)", purpose="alternatives"))
    with pytest.raises(LLMError) as err:
        ReplayLLM.from_file(path).complete(req("Goal: put the cup in the sink", purpose="plan"))
    message = str(err.value)
    assert "replay miss" in message and "'plan' request" in message
    assert req("Goal: put the cup in the sink").key()[:12] in message
    assert "nearest: the 'plan' request at line 1" in message and "first differs at character" in message


@pytest.mark.parametrize("content, problem", [
    ("{not json\n", "line 1: not a recording line"),
    ('{"request": {}}\n', "missing field"),
])
def test_malformed_recordings_name_the_line(tmp_path, content, problem):
    path = tmp_path / "bad.jsonl"
    path.write_text(content, encoding="utf-8")
    with pytest.raises(LLMError, match=problem):
        load_records(path)


def test_an_edited_recording_is_refused(tmp_path):
    path = tmp_path / "rec.jsonl"
    RecordingLLM(EchoLLM(), path).complete(req("a"))
    data = json.loads(path.read_text(encoding="utf-8"))
    data["request"]["seed"] = 4
    path.write_text(json.dumps(data) + "\n", encoding="utf-8")
    with pytest.raises(LLMError, match="key does not match"):
        load_records(path)


def test_a_missing_recording_is_a_clear_error(tmp_path):
    with pytest.raises(LLMError, match="cannot read recording"):
        ReplayLLM.from_file(tmp_path / "nope.jsonl")


def test_metered_llm_refuses_a_wrong_number_of_texts():
    class Short:
        def complete(self, request):
            return LLMResponse(("only one",))
    with pytest.raises(LLMError, match="asked for 3 texts, got 1"):
        MeteredLLM(Short()).complete(req("x", n=3))


def test_metered_llm_counts_calls_and_prompt_characters():
    llm = MeteredLLM(EchoLLM())
    llm.complete(req("abc"))
    llm.complete(req("abcd", purpose="future"))
    assert llm.calls == 2 and llm.prompt_chars == len("system") * 2 + 7
    assert llm.calls_by_purpose == {"plan": 1, "future": 1}
