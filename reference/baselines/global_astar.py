"""TTA* Table II "w/o Task Tree (Global Search)": the same A* and cost terms over the whole task.

    "When the Task Tree is removed and only A* search is retained, all three metrics decrease
    substantially." (Sec. IV-C)

No plan proposals, no tree: one A* search whose "subtask" is the task goal itself, terminated when
every goal condition holds, compared against whole expert trajectories (D_expert unsegmented),
with a depth and an expansion budget large enough for a whole task (`GLOBAL_SEARCH`).
"""

from __future__ import annotations

from typing import Any

from reference import metrics
from reference.astar import SearchConfig, astar_search
from reference.expert import ExpertIndex
from reference.llm import LLM
from reference.tta import HouseholdWorld

# A whole hard task takes 10-30 actions; the budget allows as many expansions as TTA* could spend on
# six subtasks (6 x 8) and a depth of 40 actions.
GLOBAL_SEARCH = SearchConfig(max_depth=40, max_expansions=48)


class _WholeGoal:
    """The world with the task goal as the only subtask: done when every goal condition holds."""

    def __init__(self, world: HouseholdWorld, goal: str) -> None:
        self.world, self.goal = world, goal

    def observation_text(self, state: Any) -> str:
        return self.world.observation_text(state)

    def attempt(self, state: Any, action: str):
        return self.world.attempt(state, action)

    def subtask_done(self, state: Any, subtask: str) -> bool:
        satisfied, total = self.world.goal_status(state)
        return satisfied == total


def run_global_astar(goal: str, world: HouseholdWorld, state: Any, llm: LLM, index: ExpertIndex, seed: int = 0,
                     config: SearchConfig = GLOBAL_SEARCH) -> dict:
    """One episode of global A*; ``index`` holds whole expert trajectories (subtask = the goal text)."""
    result = astar_search(_WholeGoal(world, goal), llm, index, goal, goal, state, seed, config)
    final = result.state if result.success else _best_effort(world, state, result)
    satisfied, total = world.goal_status(final)
    return {"success": metrics.success(satisfied, total), "gcr": metrics.goal_condition_rate(satisfied, total),
            "exec": metrics.execution_rate(result.valid, result.tried), "actions": result.actions,
            "tried": result.tried, "valid": result.valid, "expansions": len(result.expansions),
            "reason": result.reason}


def _best_effort(world: HouseholdWorld, state: Any, result) -> Any:
    """A failed global search leaves the world where its deepest valid path got (GCR counts partial goals)."""
    paths = [t["history"] + [t["action"]] for t in result.tries if t["valid"]]
    if not paths:
        return state
    best = max(paths, key=len)  # ties: the first tried
    for action in best:
        ok, state, _ = world.attempt(state, action)
        if not ok:
            break
    return state
