"""Parsers of LLM output never raise, and report what they could not read."""

from hypothesis import given
from hypothesis import strategies as st

from reference.parsing import parse_action, parse_alternatives, parse_future, parse_plan


def test_plan_lines_are_normalised_and_junk_is_reported():
    parsed = parse_plan("Plan:\n1. Navigate(kitchen)\n- Acquire( plate ,fridge )\n\nPlace(plate, table).\nthen relax")
    assert parsed.items == ["Navigate(kitchen)", "Acquire(plate, fridge)", "Place(plate, table)"]
    assert parsed.rejected == ["Plan:", "then relax"]


def test_alternatives_are_blank_line_separated_blocks():
    parsed = parse_alternatives("Acquire(plate, cabinet)\nPlace(plate, sink)\n\nAcquire(plate, table)\n\n???")
    assert parsed.items == [["Acquire(plate, cabinet)", "Place(plate, sink)"], ["Acquire(plate, table)"]]
    assert parsed.rejected == ["???"]


def test_action_lines():
    assert parse_action("[PutIn]  <plate> (12)   <dishwasher>(7)") == ("[PutIn] <plate> (12) <dishwasher> (7)", [])
    assert parse_action("I think:\n[Walk] <kitchen> (1.11)") == ("[Walk] <kitchen> (1.11)", ["I think:"])
    assert parse_action("walk to the kitchen") == (None, ["walk to the kitchen"])
    assert parse_action("") == (None, [])


def test_future_lengths():
    assert parse_future("[Open] <fridge> (5)\n[Grab] <milk> (8)") == (2, [])
    assert parse_future("DONE") == (0, [])
    assert parse_future("no idea") == (None, ["no idea"])


@given(st.text())
def test_parsers_never_raise(text):
    parse_plan(text)
    parse_alternatives(text)
    parse_action(text)
    parse_future(text)
