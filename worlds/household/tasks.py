"""Task records as worlds: a stored task (fixtures/tasks/*.jsonl) -> `HouseholdWorld`."""

from __future__ import annotations

from .generate import CHARACTER_ID, build_scene
from .goals import Predicate
from .scene import State
from .world import HouseholdWorld


def task_goal(task: dict) -> list[Predicate]:
    return [Predicate.from_record(g) for g in task["goal"]]


def task_world(task: dict) -> HouseholdWorld:
    """The world of a task: its rebuilt scene graph, its goal and goal text."""
    state = State.from_dict(build_scene(task), CHARACTER_ID)
    return HouseholdWorld(state, task_goal(task), task["goal_text"])
