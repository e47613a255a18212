"""High-level subtasks: parser, termination conditions, the failure-prone rule."""

import pytest

from worlds.household import HouseholdWorld, State, SubtaskError, attempt, parse_subtask
from worlds.household.testing import tiny_scene


def _world_after(*lines):
    world = HouseholdWorld(State.from_dict(tiny_scene()))
    state = world.reset()
    for line in lines:
        ok, state, reason = attempt(state, line)
        assert ok, reason
    return world, state


def test_parse_and_print():
    for text in ["Navigate(kitchen)", "Acquire(plate, fridge)", "Acquire(plate)", "Place(plate, kitchen_table)",
                 "Open(fridge)", "Close(fridge)", "SwitchOn(tv)", "SwitchOff(tv.14)"]:
        assert str(parse_subtask(text)) == text
    assert str(parse_subtask(" acquire( plate ,fridge ) ")) == "Acquire(plate, fridge)"


@pytest.mark.parametrize("text", ["Navigate", "Fly(kitchen)", "Place(plate)", "Open(a, b)", "Acquire()",
                                  "Acquire(plate, fridge, sofa)", "Open(fr idge)", 42])
def test_bad_subtasks_raise(text):
    with pytest.raises(SubtaskError):
        parse_subtask(text)


def test_failure_prone_rule():
    assert parse_subtask("Acquire(plate, fridge)").failure_prone
    for text in ["Acquire(plate)", "Navigate(kitchen)", "Place(plate, fridge)", "Open(fridge)", "SwitchOn(tv)"]:
        assert not parse_subtask(text).failure_prone
    alternative = parse_subtask("Acquire(plate, fridge)").with_location("kitchen_cabinet")
    assert str(alternative) == "Acquire(plate, kitchen_cabinet)" and alternative.failure_prone


def test_termination_conditions():
    world, start = _world_after()
    world, state = _world_after("[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)")
    cases = {
        "Navigate(kitchen)": (False, True), "Navigate(fridge)": (False, True),
        "Acquire(plate, fridge)": (False, True), "Acquire(plate, sofa)": (False, True), "Acquire(mug)": (False, False),
        "Open(fridge)": (False, True), "Close(fridge)": (False, False),
        "Place(milk, fridge)": (True, True), "Place(plate, fridge)": (True, False),
        "SwitchOn(fridge)": (False, False), "SwitchOff(fridge)": (False, True),
    }
    for text, (at_start, after) in cases.items():
        assert world.subtask_done(start, text) == at_start, text
        assert world.subtask_done(state, text) == after, text


def test_place_is_done_when_put_and_released():
    world, state = _world_after("[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)",
                                "[Walk] <sofa> (13)", "[PutBack] <plate> (100) <sofa> (13)")
    assert world.subtask_done(state, "Place(plate, sofa)")
    assert not world.subtask_done(state, "Acquire(plate)")
