"""The oracle expert solves every stored task; its plans are valid step by step; D_expert."""

import pytest
from hypothesis import given, reject
from hypothesis import strategies as st

from worlds.household import attempt
from worlds.household.fixtures import EXPERT_SIZE, load_expert, load_tasks, split_names
from worlds.household.generate import make_task
from worlds.household.oracle import OracleError, solve
from worlds.household.splits import ALL_SPLITS
from worlds.household.subtasks import parse_subtask
from worlds.household.tasks import task_world


@pytest.mark.parametrize("split, difficulty", split_names())
def test_oracle_solves_every_task_with_a_valid_plan(split, difficulty):
    for task in load_tasks(split, difficulty):
        world = task_world(task)
        trajectory = solve(world.initial, list(world.goal))
        state = world.initial
        for line in trajectory.actions:  # replay independently of the oracle
            ok, state, reason = world.attempt(state, line)
            assert ok, (task["id"], line, reason)
        assert world.goal_status(state).success, task["id"]
        covered = [i for _, start, end in trajectory.segments for i in range(start, end)]
        assert covered == list(range(len(trajectory.actions))), task["id"]


def test_oracle_really_plans_from_the_state():
    """Drop the goal object where it was grabbed: the replanned Acquire starts from the room floor."""
    for task in load_tasks("base", "simple")[:40]:
        world = task_world(task)
        trajectory = solve(world.initial, list(world.goal))
        grabs = [i for i, a in enumerate(trajectory.actions) if a.startswith("[Grab]")]
        if not grabs:
            continue
        state = trajectory.states[grabs[0]]
        ok, dropped, _ = attempt(state, trajectory.actions[grabs[0]].replace("[Grab]", "[Drop]"))
        assert ok
        replanned = solve(dropped, list(world.goal))
        first = [s for s, _, _ in replanned.segments if s.startswith("Acquire")][0]
        room = dropped.node(dropped.room_of(dropped.char)).class_name
        assert first.endswith(f", {room})"), (task["id"], first)
        assert not any(a.startswith("[Open]") for a in replanned.actions[:2])


def test_oracle_reports_unreachable_goals():
    from worlds.household import parse_predicate
    world = task_world(load_tasks("base", "simple")[0])
    with pytest.raises(OracleError):
        solve(world.initial, [parse_predicate("INSIDE(unicorn, fridge)")])


def test_d_expert_has_550_segmented_trajectories_that_replay():
    records = load_expert()
    assert len(records) == EXPERT_SIZE
    training = {t["id"]: t for d in ("simple", "hard") for t in load_tasks("training", d)}
    for record in records[::10]:
        world = task_world(training[record["task"]])
        assert world.observe(world.initial).text == record["initial_observation"]
        state = world.initial
        for step in record["steps"]:
            ok, state, _ = world.attempt(state, step["action"])
            assert ok and world.observe(state).text == step["observation"]
        ends = [s["end"] for s in record["segments"]]
        assert ends[-1] == len(record["steps"]) and [s["start"] for s in record["segments"]] == [0] + ends[:-1]
        replay = world.initial
        for segment in record["segments"]:
            for step in record["steps"][segment["start"]:segment["end"]]:
                _, replay, _ = world.attempt(replay, step["action"])
            assert world.subtask_done(replay, parse_subtask(segment["subtask"]))
        assert world.goal_status(state).success



@given(st.sampled_from(ALL_SPLITS), st.integers(0, 2**32), st.integers(1, 6))
def test_oracle_solves_freshly_generated_tasks(split, seed, n_goals):
    """Beyond the stored fixtures: any seed, any split's vocabulary, one to six goals."""
    try:
        task = make_task("fresh", seed, split.apartments, split.objects, split.families, n_goals)
    except ValueError:
        reject()  # fewer feasible families than goals asked (novel vocabularies are small)
    world = task_world(task)
    assert not world.goal_status(world.initial).success
    trajectory = solve(world.initial, list(world.goal))
    state = world.initial
    for line in trajectory.actions:
        ok, state, reason = world.attempt(state, line)
        assert ok, reason
    assert world.goal_status(state).success
