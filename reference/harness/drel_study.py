"""How the choice of D_rel shapes TTA*'s g/h balance (docs/spec-notes.md C2): a measurement, not a method.

    python -m reference.harness.drel_study --limit 60 --seeds 1

runs TTA* on the first ``limit`` hard Base tasks (Table II's split) with the scripted LLM under
three D_rel policies and prints, per policy, SR/GCR and what the open list was ordered by:

- ``subtask-once`` (the reference, C2): top K by the mean of sim(subtask, G_tau) and
  sim(start observation, the segment's first observation), chosen once per subtask search;
- ``task-goal``: the same ranked by the mean of three similarities, the task goal sentence
  against the segment's task goal added (the paper's "the textual descriptions of the task goal");
- ``per-node``: re-selected at every expansion from the expanded node's observation
  (the paper's "the current state").

Each policy is an `Evaluation` around the same `ExpertIndex`, so the search, the LLM and the
world are the same. The figures: means of g, h, C_action, C_key over every scored candidate;
the mean spread (max - min) of g and of h within an expansion with two or more candidates; and
how often the candidate with the lowest f is also the one with the lowest g, or with the lowest h.
"""

from __future__ import annotations

import argparse
import statistics
import sys

from reference import costs
from reference.astar import Candidate, TTAEvaluation
from reference.embedding import Indexed, length
from reference.expert import ExpertIndex, Relevant


class TaskGoalEvaluation(TTAEvaluation):
    """D_rel ranked by subtask, task-goal and start-state similarity (once per search)."""

    def __init__(self, index: ExpertIndex, goal: str) -> None:
        super().__init__(index)
        vectors = index.embedder.embed([goal] + sorted({s.goal for s in index.segments}))
        self.goal_vec, self.goal_len = vectors[0], length(vectors[0])
        by_goal = dict(zip(sorted({s.goal for s in index.segments}), (Indexed(v) for v in vectors[1:])))
        self.task_sims = [by_goal[s.goal].sim(self.goal_vec, self.goal_len) for s in index.segments]
        self.cache: dict[tuple[str, str], Relevant] = {}
        self.current: Relevant | None = None

    def relevant(self, subtask: str, observation: str) -> Relevant:
        key = (subtask, observation)
        if key not in self.cache:
            sub_vec, obs_vec = self.index.embedder.embed([subtask, observation])
            sub_len, obs_len = length(sub_vec), length(obs_vec)
            top_k, best_task = self.index.top_k, max(self.task_sims, default=0.0)
            groups = sorted(((vec.sim(sub_vec, sub_len), members) for _, vec, members in self.index.goal_groups),
                            key=lambda item: -item[0])
            ranked: list[tuple[float, int, float]] = []
            for sub_sim, members in groups:  # exact top K: stop once no segment left could enter it
                if len(ranked) >= top_k and -(sub_sim + best_task + 1.0) / 3.0 > ranked[top_k - 1][0]:
                    break
                for i in members:
                    state_sim = self.index.state_vectors[i][0].sim(obs_vec, obs_len)
                    ranked.append((-(sub_sim + self.task_sims[i] + state_sim) / 3.0, i, sub_sim))
                ranked.sort()
                del ranked[top_k:]
            sims = tuple(sub_sim for _, _, sub_sim in ranked)
            self.cache[key] = Relevant(tuple(i for _, i, _ in ranked), sims,
                                       tuple(costs.softmax_weights(sims, self.index.temperature)) if ranked else ())
        return self.cache[key]

    def score(self, c: Candidate) -> costs.Score:
        # Every subtask search starts by expanding its start node, whose candidates have no history:
        # their observation is the start observation, and D_rel stays fixed until the next search.
        if not c.history:
            self.current = self.relevant(c.subtask, c.observation)
        return self.index.score(self.current, c.subtask, c.history, c.observation, c.action, c.future_lengths)


class PerNodeEvaluation(TTAEvaluation):
    """D_rel re-selected at every expansion from the expanded node's observation."""

    def __init__(self, index: ExpertIndex) -> None:
        super().__init__(index)
        self.cache: dict[tuple[str, str], Relevant] = {}

    def score(self, c: Candidate) -> costs.Score:
        key = (c.subtask, c.observation)
        if key not in self.cache:
            self.cache[key] = self.index.relevant(c.subtask, c.observation)
        return self.index.score(self.cache[key], c.subtask, c.history, c.observation, c.action, c.future_lengths)


def balance(runs) -> dict:
    """The g/h figures of the module docstring over the subtask runs of many episodes."""
    scored, g_spread, h_spread, by_g, by_h, decided = [], [], [], 0, 0, 0
    for run in runs:
        for expansion in run.expansions:
            cands = expansion["candidates"]
            scored += cands
            if len(cands) < 2:
                continue
            decided += 1
            best = min(range(len(cands)), key=lambda i: (cands[i]["f"], i))
            by_g += best == min(range(len(cands)), key=lambda i: (cands[i]["g"], i))
            by_h += best == min(range(len(cands)), key=lambda i: (cands[i]["h"], i))
            g_spread.append(max(c["g"] for c in cands) - min(c["g"] for c in cands))
            h_spread.append(max(c["h"] for c in cands) - min(c["h"] for c in cands))
    mean = lambda key: statistics.fmean(c[key] for c in scored) if scored else float("nan")  # noqa: E731
    return {"candidates": len(scored), "g": mean("g"), "h": mean("h"), "c_action": mean("c_action"),
            "c_key": mean("c_key"), "max_c_action": max((c["c_action"] for c in scored), default=float("nan")),
            "g_spread": statistics.fmean(g_spread) if g_spread else float("nan"),
            "h_spread": statistics.fmean(h_spread) if h_spread else float("nan"),
            "best_f_is_best_g": by_g / decided if decided else float("nan"),
            "best_f_is_best_h": by_h / decided if decided else float("nan")}


def main(argv: list[str] | None = None) -> int:
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household
    from reference.tta import run_tta

    parser = argparse.ArgumentParser(prog="python -m reference.harness.drel_study", description=__doc__.split("\n\n")[0])
    parser.add_argument("--limit", type=int, default=60, help="first N hard Base tasks (default 60)")
    parser.add_argument("--seeds", type=int, default=1, help="episode seeds 0..N-1 (default 1)")
    args = parser.parse_args(argv)
    index = household.expert_index()
    records = household.tasks("base", "hard")[: args.limit]
    policies = {"subtask-once": lambda goal: TTAEvaluation(index),
                "task-goal": lambda goal: TaskGoalEvaluation(index, goal),
                "per-node": lambda goal: PerNodeEvaluation(index)}
    print("| D_rel policy | episodes | SR | GCR | candidates | mean g | mean h | mean C_action | max C_action | "
          "mean C_key | g spread | h spread | best f = best g | best f = best h |")
    print("| --- " * 14 + "|")
    for name, make in policies.items():
        results, runs = [], []
        for seed in range(args.seeds):
            for record in records:
                world, state = household.agent_world(record)
                result = run_tta(record["goal_text"], world, state, ScriptedHouseholdLLM(), index, seed,
                                 evaluation=make(record["goal_text"]))
                results.append(result)
                runs += result.runs
        b = balance(runs)
        sr = 100 * statistics.fmean(r.success for r in results)
        gcr = 100 * statistics.fmean(r.gcr for r in results)
        print(f"| {name} | {len(results)} | {sr:.1f} | {gcr:.1f} | {b['candidates']} | {b['g']:.3f} | {b['h']:.3f} | "
              f"{b['c_action']:.3f} | {b['max_c_action']:.3f} | {b['c_key']:.3f} | {b['g_spread']:.3f} | "
              f"{b['h_spread']:.3f} | {100 * b['best_f_is_best_g']:.1f}% | {100 * b['best_f_is_best_h']:.1f}% |",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
