"""Integers as written (docs/porting.md, "Numbers and JSON"; spec-notes P6): an integer field of a golden input
takes a JSON number without fraction or exponent, and only such, however its value reads. The case files
cannot hold `8e0` or `-0` (a canonical JSON writer prints them `8.0` and `0`), so these lines are checked here
through `golden run`'s line reader."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from reference import golden
from reference.golden.tools import answer_line

GOLDEN = Path(__file__).resolve().parent.parent / "fixtures" / "golden"
SUITE = golden.all_suites()["dahlia.episode"]
BASE = json.loads((GOLDEN / "dahlia.episode" / "a-2-full.json").read_text(encoding="utf-8"))["input"]
HOLE = '"max_episodes": %s' % BASE["config"]["max_episodes"]


def line(number_text: str) -> bytes:
    text = json.dumps(BASE, sort_keys=True)
    assert HOLE in text  # the field the test rewrites is where the test expects it
    return text.replace(HOLE, f'"max_episodes": {number_text}', 1).encode()


@pytest.mark.parametrize("written", ["5", "2", "5.0", "5e0", "5E+0", "0", "-0", "9" * 400, "1e400", "true"])
def test_an_integer_field_accepts_exactly_the_numbers_written_as_integers(written):
    answer = answer_line(SUITE, line(written), 1)
    accepted = written in ("5", "2")  # -0 is the integer 0, an integer but no episode count
    assert ("error" not in answer) == accepted, answer
    if written in ("-0", "0"):
        assert "max_episodes" in answer["error"] and "expected an integer >= 1" in answer["error"], answer


def test_minus_zero_is_read_as_the_integer_zero():
    value = json.loads(line("-0"))["config"]["max_episodes"]
    assert value == 0 and isinstance(value, int)
