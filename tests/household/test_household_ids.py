"""Object ids carry no information about the goal (the generator's seeded id shuffle), and walking to
an object inside a closed container behaves exactly as VirtualHome's evolving_graph does."""

import math
from itertools import islice

import pytest

from worlds.household.fixtures import load_tasks
from worlds.household.generate import build_scene

SPLITS = (("base", "hard"), ("novel_scene", "hard"), ("base", "simple"))


def _objects(task: dict) -> tuple[list[int], list[int]]:
    """(every object id, the goal objects' ids) of a task's initial scene graph."""
    scene = build_scene(task)
    props = [n for n in scene["nodes"] if n["category"] == "Props"]
    subjects = {g["subject"] for g in task["goal"] if g["kind"] != "STATE"}
    return sorted(n["id"] for n in props), sorted(n["id"] for n in props if n["class_name"] in subjects)


def _bound(expected: float) -> float:
    """A one-sided Poisson-binomial tail bound: the count exceeds it with probability well below 1e-4."""
    return expected + 4.0 * math.sqrt(expected) + 3.0


@pytest.mark.parametrize("split,difficulty", SPLITS)
def test_goal_objects_are_not_the_smallest_ids_more_often_than_chance(split, difficulty):
    smallest_is_goal = all_goal_first = 0
    expected_smallest = expected_all_first = 0.0
    tasks = load_tasks(split, difficulty)
    for task in tasks:
        ids, goal_ids = _objects(task)
        k, n = len(goal_ids), len(ids)
        if k == 0:
            continue
        smallest_is_goal += ids[0] in goal_ids
        expected_smallest += k / n  # the smallest id is a goal object by chance
        all_goal_first += ids[:k] == goal_ids
        expected_all_first += 1 / math.comb(n, k)  # the goal objects hold the k smallest ids by chance
    assert smallest_is_goal <= _bound(expected_smallest), (smallest_is_goal, expected_smallest)
    assert all_goal_first <= _bound(expected_all_first), (all_goal_first, expected_all_first)
    # and not less often either: a shuffle, not an inverted leak
    assert smallest_is_goal >= expected_smallest - 4.0 * math.sqrt(expected_smallest) - 3.0


def test_goal_order_does_not_decide_id_order():
    """Among tasks with two object goals, the first goal's object has the smaller id about half the time."""
    first_smaller = pairs = 0
    for task in load_tasks("base", "hard"):
        subjects = [g["subject"] for g in task["goal"] if g["kind"] != "STATE"]
        if len(subjects) < 2:
            continue
        scene = build_scene(task)
        ids = {n["class_name"]: n["id"] for n in scene["nodes"] if n["category"] == "Props"}
        pairs += 1
        first_smaller += ids[subjects[0]] < ids[subjects[1]]
    assert pairs > 200
    assert abs(first_smaller / pairs - 0.5) <= 4 * math.sqrt(0.25 / pairs)


def _closed_container_walks(limit: int):
    """(task, object id, container id) for objects that start inside a closed container."""
    for task in load_tasks("base", "hard"):
        scene = build_scene(task)
        closed = {n["id"] for n in scene["nodes"] if "CLOSED" in n["states"]}
        for e in scene["edges"]:
            if e["relation_type"] == "INSIDE" and e["to_id"] in closed and e["from_id"] >= 100:
                yield task, scene, e["from_id"], e["to_id"]
                break


def test_walking_to_an_object_in_a_closed_container_is_virtualhomes_rule():
    pytest.importorskip("virtualhome_eval")
    pytest.importorskip("networkx")
    from worlds.household.interop import Program, _same_graph, ours_run, vh_run

    checked = 0
    for task, scene, obj, container in islice(_closed_container_walks(40), 20):
        name = {n["id"]: n["class_name"] for n in scene["nodes"]}
        lines = (f"[Walk] <{name[obj]}> ({obj})", f"[Grab] <{name[obj]}> ({obj})")
        program = Program(task["id"], lines, scene)
        (ours_ok, ours_fail), ours_final = ours_run(program)
        (vh_ok, vh_fail), _ = vh_run(program)
        assert (ours_ok, ours_fail) == (vh_ok, vh_fail) == (False, 1), task["id"]  # walk succeeds, grab fails
        walk_only = Program(task["id"], lines[:1], scene)
        (ours_ok, _), ours_final = ours_run(walk_only)
        (vh_ok, _), vh_final = vh_run(walk_only)
        assert ours_ok and vh_ok
        assert _same_graph(vh_final, ours_final), task["id"]
        checked += 1
    assert checked == 20
