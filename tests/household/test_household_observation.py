"""Partial observation: the character's room, open containers' content, what it holds."""

from worlds.household import HouseholdWorld, State, attempt
from worlds.household.testing import APPLE, FRIDGE, KITCHEN, MILK, MUG, PLATE, SOFA, tiny_scene


def _after(*lines):
    state = State.from_dict(tiny_scene())
    for line in lines:
        ok, state, reason = attempt(state, line)
        assert ok, reason
    return state


def _visible_ids(state):
    return {item["id"] for item in HouseholdWorld(state).observe(state).data["visible"]}


def test_only_the_characters_room_is_visible():
    state = _after()
    seen = _visible_ids(state)
    assert MUG in seen and SOFA in seen
    assert APPLE not in seen and FRIDGE not in seen


def test_closed_containers_hide_their_content_open_ones_show_it():
    closed = _after("[Walk] <fridge> (10)")
    assert FRIDGE in _visible_ids(closed) and PLATE not in _visible_ids(closed)
    opened = _after("[Walk] <fridge> (10)", "[Open] <fridge> (10)")
    assert {PLATE, MILK} <= _visible_ids(opened)


def test_held_objects_are_listed_as_holding_and_text_is_compact():
    state = _after("[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)")
    obs = HouseholdWorld(state).observe(state)
    assert [h["id"] for h in obs.data["holding"]] == [PLATE]
    assert PLATE not in _visible_ids(state)
    assert obs.data["room"] == {"id": KITCHEN, "class_name": "kitchen"}
    lines = obs.text.splitlines()
    assert lines[0] == "room: kitchen (2)"
    assert lines[1] == "holding: plate (100)"
    assert "fridge (10) [OFF, OPEN]" in lines[3] and "milk (107) inside fridge (10)" in lines[3]


def test_observation_is_deterministic_and_global_view_sees_everything():
    state = _after("[Walk] <fridge> (10)")
    world = HouseholdWorld(state)
    assert world.observe(state) == world.observe(state)
    everything = {o["id"] for room in world.observe_global(state)["rooms"] for o in room["objects"]}
    assert {PLATE, MILK, MUG, APPLE} <= everything


def test_prompt_text_matches_the_documented_example():
    """docs/household.md, "Observation", shows exactly this text."""
    state = _after("[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)")
    assert HouseholdWorld(state).observe(state).text == (
        "room: kitchen (2)\n"
        "holding: plate (100)\n"
        "close to: fridge (10); plate (100); milk (107)\n"
        "see: fridge (10) [OFF, OPEN]; kitchen_table (11); chair (12); apple (101) on kitchen_table (11); "
        "cutlery_knife (104) on kitchen_table (11); bread_slice (106) on kitchen_table (11); "
        "milk (107) inside fridge (10)")
