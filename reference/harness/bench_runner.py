"""Running one household episode of any benchmarked method under one meter and one budget.

Every method gets the same wrappers (`reference.harness.metering`): its LLM is a `CountingLLM`,
and each world handle a `CountingWorld` of the kind its use is: ``real`` for actions the episode is
scored on, ``snapshot`` for tries on snapshots of the true world, ``simulated`` for the agent's own
belief worlds. A spent budget ends the episode where the agent stands. SR / GCR are then read from
the true goal on that state, by the harness, after the method has returned (docs/benchmarks.md,
"Who sees what").

Exec, for every method: executable share of the actions that reached the real world. For the
snapshot searches (TTA* and its ablations, global A*) those are the actions of the subtask paths
they committed, all executable by construction; their snapshot tries are counted apart.
"""

from __future__ import annotations

from reference.baselines.episode import Budget
from reference.harness.metering import BudgetSpent, CountingLLM, CountingWorld, Meter

TTA_METHODS = ("tta", "max", "freq", "g_only", "h_only")
ORACLES = ("llm_mcts_oracle", "global_astar_oracle")
METHODS = ("tta", "cot", "progprompt", "llm_mcts", "global_astar", "max", "freq", "g_only", "h_only") + ORACLES
BUDGET = Budget()


class _Committed(CountingWorld):
    """A snapshot handle that remembers the last state a subtask search committed and its depth."""

    def __init__(self, world, meter, start) -> None:
        super().__init__(world, meter, "snapshot")
        self.committed, self.depth = start, {start: 0}
        self.committed_depth = 0

    def attempt(self, state, action):
        ok, new_state, reason = super().attempt(state, action)
        if ok and new_state not in self.depth:
            self.depth[new_state] = self.depth.get(state, 0) + 1
        return ok, new_state, reason

    def subtask_done(self, state, subtask):
        done = self.world.subtask_done(state, subtask)
        if done:
            self.committed, self.committed_depth = state, self.depth.get(state, self.committed_depth)
        return done


class _Real(CountingWorld):
    """The real-world handle: remembers the state its last executable action led to."""

    def __init__(self, world, meter, start) -> None:
        super().__init__(world, meter, "real")
        self.current = start

    def attempt(self, state, action):
        ok, new_state, reason = super().attempt(state, action)
        if ok:
            self.current = new_state
        return ok, new_state, reason


def _evaluation(method: str, index, seed: int):
    from reference.baselines.freq_sampling import FrequencySampling
    from reference.baselines.g_only import PastCostOnly
    from reference.baselines.h_only import FutureCostOnly
    from reference.baselines.max_vote import MajorityVote

    return {"tta": lambda: None, "max": MajorityVote, "freq": lambda: FrequencySampling(seed),
            "g_only": lambda: PastCostOnly(index), "h_only": lambda: FutureCostOnly(index)}[method]()


def run_episode(method: str, record: dict, seed: int, budget: Budget = BUDGET, llm_factory=None) -> dict:
    """One episode; returns success, gcr, exec and the meter's counts (llm_calls, samples, attempts by kind).

    ``llm_factory`` makes the LLM of the episode; the default is the scripted household LLM.
    """
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household

    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}")
    world, start = household.agent_world(record)
    meter = Meter(budget, oracle=method in ORACLES)
    llm = CountingLLM(llm_factory() if llm_factory else ScriptedHouseholdLLM(), meter)
    goal = record["goal_text"]
    expansions, reason, committed = 0, "", None
    if method in TTA_METHODS or method.startswith("global_astar"):
        handle = _Committed(world, meter, start)
        try:
            if method in TTA_METHODS:
                from reference.tta import run_tta

                index = household.expert_index()
                result = run_tta(goal, handle, start, llm, index, seed, evaluation=_evaluation(method, index, seed))
                final, real, reason = result.final_state, len(result.actions), result.status
                expansions = sum(len(r.expansions) for r in result.runs)
            else:
                from reference.baselines.global_astar import run_global_astar
                from reference.harness.belief_world import BeliefSimulator

                r = run_global_astar(goal, handle, start, llm, household.global_expert_index(), seed,
                                     simulator=BeliefSimulator(), oracle=method == "global_astar_oracle",
                                     commit_world=world)
                final, real, reason, expansions = _replay(world, start, r["actions"]), len(r["actions"]), \
                    r["reason"], r["expansions"]
        except BudgetSpent as exc:
            final, real, reason = handle.committed, handle.committed_depth, str(exc)
        committed = real
    else:
        handle = _Real(world, meter, start)
        try:
            r = _run_baseline(method, goal, handle, start, llm, seed, budget, meter)
            final, reason, expansions = r["final_state"], r["reason"], r["expansions"]
        except BudgetSpent as exc:
            final, reason = handle.current, str(exc)
    satisfied, total = world.goal_status(final)  # SR from the true goal, after the method returned
    counts = meter.counts()
    if committed is not None:  # the committed actions reached the real world (charged as snapshot tries)
        counts["tried"] = counts["valid"] = committed
    return {"success": satisfied == total, "gcr": satisfied / total if total else 0.0,
            "exec": counts["valid"] / counts["tried"] if counts["tried"] else 1.0, "reason": reason,
            "expansions": expansions, **counts}


def _replay(world, state, actions):
    for action in actions:
        ok, state, _ = world.attempt(state, action)
    return state


def _run_baseline(method, goal, world, start, llm, seed, budget, meter) -> dict:
    from reference.baselines.cot import run_cot
    from reference.baselines.progprompt import run_progprompt

    if method == "llm_mcts":
        from reference.baselines.llm_mcts import run_llm_mcts
        from reference.harness.belief_world import BeliefSimulator

        return run_llm_mcts(goal, world, start, llm, seed, budget=budget,
                            simulator=SimulatedHandle(BeliefSimulator(), meter))
    if method == "llm_mcts_oracle":
        from reference.baselines.llm_mcts_oracle import run_llm_mcts_oracle

        return run_llm_mcts_oracle(goal, CountingWorld(world.world, meter, "snapshot"), start, llm, seed,
                                   budget=budget, real_world=world)
    return {"cot": run_cot, "progprompt": run_progprompt}[method](goal, world, start, llm, seed, budget=budget)


class SimulatedHandle(CountingWorld):
    """The belief simulator, its attempts charged as ``simulated``."""

    def __init__(self, simulator, meter) -> None:
        super().__init__(simulator, meter, "simulated")

    def load(self, document):
        return self.world.load(document)

    def satisfied(self, state, conditions) -> int:
        return self.world.satisfied(state, conditions)
