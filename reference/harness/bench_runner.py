"""Running one household episode of any benchmarked method under the shared per-task budgets.

The baselines of `reference.baselines` enforce `Budget` themselves; the TTA*-based methods (TTA*
and its Table II ablations) are wrapped: a metered LLM and world stop the episode when a budget is
spent, and the episode is scored on the last state a subtask search committed (TTA*'s world never
rolls back, so that is the world the agent stands in).
"""

from __future__ import annotations

from reference.baselines.episode import Budget
from reference.llm import MeteredLLM

TTA_METHODS = ("tta", "max", "freq", "g_only", "h_only")
METHODS = ("tta", "cot", "progprompt", "llm_mcts", "global_astar", "max", "freq", "g_only", "h_only")
BUDGET = Budget()


class BudgetSpent(Exception):
    pass


class _Guarded:
    """World and LLM wrapper for TTA*: counts actions, calls and expansions; remembers committed states."""

    def __init__(self, world, llm, budget: Budget, start) -> None:
        self.world, self.llm, self.budget = world, llm, budget
        self.tried = self.valid = self.calls = self.expansions = 0
        self.committed = start

    def observation_text(self, state):
        return self.world.observation_text(state)

    def attempt(self, state, action):
        if self.tried >= self.budget.actions:
            raise BudgetSpent("action budget spent")
        self.tried += 1
        ok, new_state, reason = self.world.attempt(state, action)
        self.valid += int(ok)
        return ok, new_state, reason

    def subtask_done(self, state, subtask):
        done = self.world.subtask_done(state, subtask)
        if done:
            self.committed = state
        return done

    def goal_status(self, state):
        return self.world.goal_status(state)

    def complete(self, request):
        if self.calls >= self.budget.llm_calls:
            raise BudgetSpent("LLM call budget spent")
        if request.purpose == "propose_actions":
            if self.expansions >= self.budget.expansions:
                raise BudgetSpent("expansion budget spent")
            self.expansions += 1
        self.calls += 1
        return self.llm.complete(request)


def _evaluation(method: str, index, seed: int):
    from reference.baselines.freq_sampling import FrequencySampling
    from reference.baselines.g_only import PastCostOnly
    from reference.baselines.h_only import FutureCostOnly
    from reference.baselines.max_vote import MajorityVote

    return {"tta": lambda: None, "max": MajorityVote, "freq": lambda: FrequencySampling(seed),
            "g_only": lambda: PastCostOnly(index), "h_only": lambda: FutureCostOnly(index)}[method]()


def run_episode(method: str, record: dict, seed: int, budget: Budget = BUDGET, llm_factory=None) -> dict:
    """One episode; returns success, gcr, exec, llm_calls, prompt_chars, expansions, tried, reason.

    ``llm_factory`` makes the (metered) LLM of the episode; the default is the scripted household LLM.
    """
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household

    world, start = household.agent_world(record)
    llm = llm_factory() if llm_factory else MeteredLLM(ScriptedHouseholdLLM())
    goal = record["goal_text"]
    if method in TTA_METHODS:
        from reference.tta import run_tta

        index = household.expert_index()
        guard = _Guarded(world, llm, budget, start)
        try:
            result = run_tta(goal, guard, start, guard, index, seed, evaluation=_evaluation(method, index, seed))
            out = {"success": result.success, "gcr": result.gcr, "exec": result.exec_rate, "reason": result.status}
        except BudgetSpent as exc:
            satisfied, total = world.goal_status(guard.committed)
            out = {"success": satisfied == total, "gcr": satisfied / total,
                   "exec": guard.valid / guard.tried if guard.tried else 1.0, "reason": str(exc)}
        out.update(tried=guard.tried, expansions=guard.expansions)
    else:
        out = _run_baseline(method, goal, world, start, llm, seed, budget)
    return {**out, "llm_calls": llm.calls, "prompt_chars": llm.prompt_chars}


def _run_baseline(method, goal, world, start, llm, seed, budget) -> dict:
    if method == "global_astar":
        from reference.baselines.global_astar import run_global_astar
        from reference.harness import household

        guard = _Guarded(world, llm, budget, start)
        try:
            r = run_global_astar(goal, guard, start, guard, household.global_expert_index(), seed)
        except BudgetSpent as exc:
            satisfied, total = world.goal_status(start)
            return {"success": False, "gcr": satisfied / total, "exec": guard.valid / max(guard.tried, 1),
                    "reason": str(exc), "tried": guard.tried, "expansions": guard.expansions}
        return {"success": r["success"], "gcr": r["gcr"], "exec": r["exec"], "reason": r["reason"],
                "tried": r["tried"], "expansions": r["expansions"]}
    from reference.baselines.cot import run_cot
    from reference.baselines.llm_mcts import run_llm_mcts
    from reference.baselines.progprompt import run_progprompt

    run = {"cot": run_cot, "progprompt": run_progprompt, "llm_mcts": run_llm_mcts}[method]
    r = run(goal, world, start, llm, seed, budget=budget)
    return {key: r[key] for key in ("success", "gcr", "exec", "reason", "tried", "expansions")}
