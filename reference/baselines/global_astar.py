"""TTA* Table II "w/o Task Tree (Global Search)": the same A* and cost terms over the whole task.

    "When the Task Tree is removed and only A* search is retained, all three metrics decrease
    substantially." (Sec. IV-C)

No plan proposals, no tree: one A* search whose "subtask" is the task goal itself, compared against
whole expert trajectories (D_expert unsegmented), with a depth and an expansion budget large enough
for a whole task (`GLOBAL_SEARCH`). The search stops when the agent judges the goal done: every
condition of its own reading of the goal (one `goal_conditions` request, as LLM-MCTS reads it)
holds in what it has observed along the path (`belief.Memory`), never on the true goal predicates.
`oracle=True` stops on the true goal instead (the upper-bound variant `global_astar_oracle`).
"""

from __future__ import annotations

from typing import Any

from reference import metrics
from reference.astar import SearchConfig, astar_search
from reference.baselines.belief import Memory, known_world, parse_conditions
from reference.baselines.llm_mcts_prompts import goal_conditions_prompt
from reference.expert import ExpertIndex
from reference.llm import LLM, LLMRequest
from reference.tta import HouseholdWorld

# A whole hard task takes 10-30 actions; the budget allows as many expansions as TTA* could spend on
# six subtasks (6 x 8) and a depth of 40 actions.
GLOBAL_SEARCH = SearchConfig(max_depth=40, max_expansions=48)


class _WholeGoal:
    """The world with the task goal as the only subtask, done when the agent judges it done."""

    def __init__(self, world: HouseholdWorld, state: Any, judge) -> None:
        self.world, self.judge = world, judge
        self.memories = {state: Memory()}
        self.memories[state].update(world.observation_text(state))

    def observation_text(self, state: Any) -> str:
        return self.world.observation_text(state)

    def attempt(self, state: Any, action: str):
        ok, new_state, reason = self.world.attempt(state, action)
        if ok and new_state not in self.memories:  # what the agent would have seen along this path
            memory = self.memories[state].copy()
            memory.update(self.world.observation_text(new_state))
            self.memories[new_state] = memory
        return ok, new_state, reason

    def subtask_done(self, state: Any, subtask: str) -> bool:
        return self.judge(self, state)


def run_global_astar(goal: str, world: HouseholdWorld, state: Any, llm: LLM, index: ExpertIndex, seed: int = 0,
                     config: SearchConfig = GLOBAL_SEARCH, simulator=None, oracle: bool = False,
                     commit_world: HouseholdWorld | None = None) -> dict:
    """One episode of global A*; ``index`` holds whole expert trajectories (subtask = the goal text).

    ``simulator`` evaluates the agent's goal reading on its observed world (`harness.belief_world`);
    ``commit_world`` replays the deepest path of a failed search (default: ``world``).
    """
    llm_calls = 0
    if oracle:
        judge = lambda whole, s: (lambda sat_total: sat_total[0] == sat_total[1])(world.goal_status(s))  # noqa: E731
    else:
        if simulator is None:
            raise ValueError("global A* needs a simulator to judge its own goal reading")
        text = llm.complete(LLMRequest(goal_conditions_prompt(goal), "goal_conditions", 1, 0.0, seed)).texts[0]
        llm_calls += 1
        conditions = parse_conditions(text)

        def judge(whole: _WholeGoal, s: Any) -> bool:
            memory = whole.memories.get(s)
            if memory is None or not conditions:
                return not conditions
            return simulator.satisfied(simulator.load(known_world(memory)), conditions) == len(conditions)
    result = astar_search(_WholeGoal(world, state, judge), llm, index, goal, goal, state, seed, config)
    final, path = (result.state, result.actions) if result.success else _best_effort(commit_world or world, state,
                                                                                      result)
    satisfied, total = world.goal_status(final)
    return {"success": metrics.success(satisfied, total), "gcr": metrics.goal_condition_rate(satisfied, total),
            "exec": metrics.execution_rate(result.valid, result.tried), "actions": path,
            "tried": result.tried, "valid": result.valid, "expansions": len(result.expansions),
            "reason": result.reason, "llm_calls": llm_calls}


def _best_effort(world: HouseholdWorld, state: Any, result) -> tuple[Any, list[str]]:
    """A failed global search leaves the world where its deepest valid path got (GCR counts partial goals)."""
    paths = [t["history"] + [t["action"]] for t in result.tries if t["valid"]]
    if not paths:
        return state, []
    best = max(paths, key=len)  # ties: the first tried
    done = []
    for action in best:
        ok, state, _ = world.attempt(state, action)
        if not ok:
            break
        done.append(action)
    return state, done
