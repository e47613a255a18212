"""Recorded LLM requests match as parsed JSON values (fixtures/golden/README.md, "Transcripts"): a port whose JSON
writer prints the temperature 1.0 as ``1`` (JavaScript's does) replays the same run (docs/spec-notes.md V8)."""

from __future__ import annotations

import json

import pytest

from reference import golden
from reference.golden.tools import answer_line
from reference.llm import LLMRequest, Message

SEARCH = golden.all_suites()["astar.search"]


def _with_temperature(data: dict, written: float | int) -> bytes:
    """The input with the search temperature, and that of every request asked at it, written as ``written``."""
    old = data["config"]["search"]["temperature"]
    data = json.loads(json.dumps(data))
    data["config"]["search"]["temperature"] = written
    for call in data["llm"]:
        if call["request"]["temperature"] == old:
            call["request"]["temperature"] = written
    return json.dumps(data).encode()


@pytest.mark.parametrize("case", ["edge-backtrack-to-a-sibling", "base-simple-0000"])
def test_an_integral_temperature_written_as_an_integer_replays_the_same_search(case):
    data = json.loads((golden.DEFAULT_DIR / "astar.search" / f"{case}.json").read_text(encoding="utf-8"))["input"]
    as_float, as_integer = (answer_line(SEARCH, _with_temperature(data, t), 1) for t in (1.0, 1))
    assert not golden.is_error(as_float) and as_integer == as_float
    mixed = json.loads(_with_temperature(data, 1.0))
    mixed["config"]["search"]["temperature"] = 1  # the port asks with 1, the recording says 1.0
    assert answer_line(SEARCH, json.dumps(mixed).encode(), 1) == as_float


def test_requests_equal_as_values_have_one_key():
    def request(temperature):
        return LLMRequest((Message("user", "hi"),), "plan", 2, temperature, 7)
    assert request(1).key() == request(1.0).key() and request(1) == request(1.0)
    assert request(1).to_json()["temperature"] == 1.0 and request(0.5).key() != request(1).key()
