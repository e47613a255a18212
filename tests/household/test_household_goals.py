"""Goal predicates, SR and GCR."""

import pytest

from worlds.household import GoalError, HouseholdWorld, Predicate, State, attempt, parse_predicate
from worlds.household.testing import tiny_scene


def test_parse_and_print_round_trip():
    for text in ["INSIDE(plate, fridge)", "ON(plate.100, kitchen_table) x2", "HOLDS(mug)", "OPEN(fridge)",
                 "ON(tv)", "CLEAN(mug)"]:
        assert str(parse_predicate(text)) == text
    assert parse_predicate("ON(tv)").kind == "STATE" and parse_predicate("ON(a, b)").kind == "ON"


@pytest.mark.parametrize("text", ["INSIDE(plate)", "HOLDS(a, b)", "FLY(x)", "INSIDE(plate fridge)", "OPEN()", "OPEN(3x)"])
def test_bad_predicates_raise(text):
    with pytest.raises(GoalError):
        parse_predicate(text)


def test_records_round_trip_and_validate():
    p = parse_predicate("ON(plate, kitchen_table) x2")
    assert Predicate.from_record(p.to_record()) == p
    for bad in [{}, {"kind": "NEAR", "subject": "a"}, {"kind": "INSIDE", "subject": "a"},
                {"kind": "STATE", "subject": "a", "state": "MELTED"}, {"kind": "HOLDS", "subject": "a", "count": 0}]:
        with pytest.raises(GoalError):
            Predicate.from_record(bad)


def test_sr_and_gcr_follow_the_state():
    goal = ["INSIDE(milk, kitchen_table)", "OPEN(fridge)", "HOLDS(plate)", "ON(plate.100, sofa)"]
    world = HouseholdWorld(State.from_dict(tiny_scene()), goal)
    state = world.reset()
    assert world.goal_status(state).gcr == 0.0 and not world.goal_status(state).success
    for line in ["[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)"]:
        ok, state, reason = attempt(state, line)
        assert ok, reason
    status = world.goal_status(state)
    assert status.satisfied == (0, 1, 1, 0) and status.gcr == 0.5 and not status.success


def test_id_bound_refs_need_the_right_class_and_counts_need_distinct_objects():
    state = State.from_dict(tiny_scene())
    assert parse_predicate("ON(apple.101, kitchen_table)").satisfied(state)
    assert not parse_predicate("ON(plate.101, kitchen_table)").satisfied(state)
    two = parse_predicate("ON(apple, kitchen_table) x2")
    assert two.satisfied_count(state) == 1 and not two.satisfied(state)
    world = HouseholdWorld(state, [two])
    assert world.goal_status(state).gcr == 0.5
