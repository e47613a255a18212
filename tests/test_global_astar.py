"""TTA* Table II 'w/o Task Tree': one A* over the whole task."""

import pytest

pytest.importorskip("worlds.household")

from llm_stub.household import ScriptedHouseholdLLM  # noqa: E402
from reference.baselines.global_astar import GLOBAL_SEARCH, run_global_astar  # noqa: E402
from reference.harness import household  # noqa: E402
from reference.harness.belief_world import BeliefSimulator  # noqa: E402
from reference.llm import MeteredLLM  # noqa: E402


@pytest.mark.parametrize("difficulty, index", [("simple", 0), ("simple", 4), ("hard", 0), ("hard", 3)])
def test_global_search_stays_within_budget_and_its_path_is_valid(difficulty, index):
    record = household.task("base", difficulty, index)
    world, state = household.agent_world(record)
    llm = MeteredLLM(ScriptedHouseholdLLM())
    result = run_global_astar(record["goal_text"], world, state, llm, household.global_expert_index(), 0,
                              simulator=BeliefSimulator())
    assert result["expansions"] <= GLOBAL_SEARCH.max_expansions and len(result["actions"]) <= GLOBAL_SEARCH.max_depth
    assert llm.calls_by_purpose.get("plan", 0) == 0 and llm.calls_by_purpose.get("alternatives", 0) == 0
    for action in result["actions"]:
        ok, state, reason = world.attempt(state, action)
        assert ok, reason
    if result["success"]:
        satisfied, total = world.goal_status(state)
        assert satisfied == total


def test_the_whole_expert_index_holds_one_segment_per_trajectory():
    index = household.global_expert_index()
    assert len(index.segments) == 550
    assert all(s.goal == s.subtask for s in index.segments)
