"""The seam issue 4's agent calls: observe / attempt / subtask_done / goal_status on opaque states."""

import pytest

from worlds.household import HouseholdWorld, Observation, Subtask, SubtaskError, parse_subtask
from worlds.household.fixtures import load_tasks
from worlds.household.tasks import task_world


@pytest.fixture
def world():
    return task_world(load_tasks("base", "simple")[0])


def test_observe_gives_text_and_structure(world):
    obs = world.observe(world.reset())
    assert isinstance(obs, Observation) and obs.text.startswith("room: ")
    assert set(obs.data) == {"room", "holding", "close", "visible"}


def test_attempt_returns_ok_new_state_reason_and_never_mutates(world):
    s0 = world.reset()
    saved = s0.to_dict()
    ok, s1, reason = world.attempt(s0, "[Walk] <kitchen> (2)")
    assert ok and reason is None and s1 is not s0
    ok, s2, reason = world.attempt(s1, "[Grab] <fridge> (10)")
    assert not ok and s2 is s1 and reason.code == "not-grabbable"
    assert s0.to_dict() == saved and world.reset() is s0


def test_subtask_done_accepts_text_or_subtask(world):
    s0 = world.reset()
    assert world.subtask_done(s0, "Navigate(kitchen)") == world.subtask_done(s0, parse_subtask("Navigate(kitchen)"))
    assert isinstance(parse_subtask("Open(fridge)"), Subtask)
    with pytest.raises(SubtaskError):
        world.subtask_done(s0, 3)


def test_goal_status_of_the_task(world):
    status = world.goal_status(world.reset())
    assert not status.success and status.gcr == 0.0 and status.required == (1,)
    assert world.goal_text == load_tasks("base", "simple")[0]["goal_text"]


def test_from_graph_with_text_goals(world):
    other = HouseholdWorld.from_graph(world.reset().to_dict(), goal=["OPEN(fridge)"], char_id=1)
    assert [str(p) for p in other.goal] == ["OPEN(fridge)"]
