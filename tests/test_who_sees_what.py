"""Who sees what (docs/benchmarks.md): no method but an oracle variant reads the true goal before it is
done; TTA*'s subtask termination reads the observation only; every request, sample and world attempt
is charged to the same meter."""

import pytest

from llm_stub.household import ScriptedHouseholdLLM
from reference.baselines.episode import Budget
from reference.harness import household
from reference.harness.bench_runner import METHODS, ORACLES, run_episode
from reference.harness.metering import CountingLLM, CountingWorld, Meter, PrivilegedRead
from reference.llm import LLMRequest
from worlds.household.oracle import solve


def test_observed_subtask_termination_is_sound_and_complete_where_the_expert_finishes_a_subtask():
    for record in household.tasks("base", "hard")[:60]:
        world, start = household.agent_world(record)
        trajectory = solve(world.world.initial, list(world.world.goal))
        states = [start] + list(trajectory.states)
        subtasks = [sub for sub, _, _ in trajectory.segments]
        for sub, _, end in trajectory.segments:
            assert world.subtask_done(states[end], sub), (record["id"], sub)  # seen where it is reached
        for state in states:
            for sub in subtasks:
                if world.subtask_done(state, sub):  # never done on what it sees unless done in the world
                    assert world.world.subtask_done(state, sub), (record["id"], sub)


def test_a_placed_object_out_of_sight_does_not_count_as_observed():
    record = household.task("base", "hard", 0)
    world, start = household.agent_world(record)
    trajectory = solve(world.world.initial, list(world.world.goal))
    last = trajectory.states[-1]
    hidden = [sub for sub, _, _ in trajectory.segments
              if sub.startswith("Place(") and world.world.subtask_done(last, sub) and not world.subtask_done(last, sub)]
    assert hidden, "the first goal's placement should be out of sight at the end of a two-room task"


class _Cheat:
    """A method that stops on the true goal: reads goal_status, then acts."""

    def run(self, world, state):
        while world.goal_status(state)[0] < world.goal_status(state)[1]:
            ok, state, _ = world.attempt(state, "[Walk] <kitchen> (2)")
        return state


def test_acting_after_reading_the_true_goal_is_refused_unless_oracle():
    record = household.task("base", "simple", 0)
    world, start = household.agent_world(record)
    with pytest.raises(PrivilegedRead):
        _Cheat().run(CountingWorld(world, Meter(Budget()), "real"), start)
    oracle = Meter(Budget(actions=3), oracle=True)
    with pytest.raises(Exception) as info:
        _Cheat().run(CountingWorld(world, oracle, "real"), start)
    assert not isinstance(info.value, PrivilegedRead)


def test_samples_and_calls_are_charged_per_request():
    meter = Meter(Budget(llm_calls=2))
    llm = CountingLLM(ScriptedHouseholdLLM(), meter)
    from reference import prompts
    request = LLMRequest(prompts.plan_prompt("Put the plate in the dishwasher.", "room: kitchen (2)", "direct"),
                         "plan", 5, 0.7, 0)
    llm.complete(request)
    llm.complete(request)
    assert (meter.llm_calls, meter.samples) == (2, 10)
    with pytest.raises(Exception, match="LLM call budget"):
        llm.complete(request)


@pytest.mark.parametrize("method", METHODS)
def test_every_method_runs_under_the_meter_and_reports_one_set_of_counters(method):
    for index in (0, 3):
        out = run_episode(method, household.task("base", "hard", index), 0, Budget(llm_calls=60, actions=80))
        assert out["llm_calls"] <= 60 and out["attempts"] <= 80
        assert out["attempts"] == out["snapshot_tried"] + out["simulated_tried"] + (
            0 if method in ("tta", "max", "freq", "g_only", "h_only") or method.startswith("global_astar")
            else out["tried"])
        assert out["samples"] >= out["llm_calls"]
        if method in ("cot", "progprompt"):
            assert out["snapshot_tried"] == out["simulated_tried"] == 0
        if method == "llm_mcts":
            assert out["snapshot_tried"] == 0  # it never tries anything on the true world but its own steps
        if method not in ORACLES and method != "llm_mcts":
            assert out["simulated_tried"] == 0
