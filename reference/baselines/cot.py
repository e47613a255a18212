"""Chain-of-thought planning with global replanning (Wei et al. 2022, "Chain-of-Thought Prompting Elicits
Reasoning in Large Language Models"; as a TTA* baseline, Sec. IV-B).

    "CoT and ProgPrompt generate linear action sequences. When execution fails, CoT regenerates the
    full plan" (TTA* Sec. IV-B); "Global replanning discards valid progress by reconstructing the
    full plan and may introduce new errors" (Sec. I).

One request writes the whole plan for the goal (reasoning first, then script lines). The agent runs
it line by line. On a failure (an action the world refuses, or a line that is no action) it asks for
a full new plan from the current state, up to `MAX_REPLANS` times. Under partial observation a plan
ends with ``CONTINUE`` where the model's grounding ends; the agent then asks for the next full plan
from the new observation, which is not a failure (docs/spec-notes.md ("Baselines"), P2-P4). A plan that
ends without ``CONTINUE`` is the model's claim that the goal holds: the episode ends.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from reference import prompts
from reference.baselines.episode import Budget, Episode
from reference.llm import LLM, LLMRequest
from reference.parsing import parse_script_plan
from reference.tta import HouseholdWorld

MAX_REPLANS = 10  # global replans after failures (not given in the paper)
TEMPERATURE = 0.0  # one greedy plan per request, as CoT is usually decoded


@dataclass(frozen=True)
class CoTConfig:
    max_replans: int = MAX_REPLANS
    temperature: float = TEMPERATURE

    def as_dict(self) -> dict:
        return {"max_replans": self.max_replans, "temperature": self.temperature}


def run_cot(goal: str, world: HouseholdWorld, state: Any, llm: LLM, seed: int = 0, config: CoTConfig = CoTConfig(),
            budget: Budget = Budget()) -> dict:
    """One CoT episode from ``state``: plan, execute, and on failure replan the whole task."""
    ep = Episode(state, budget)
    failures, failure = 0, ""
    while True:
        if not ep.can_call():
            ep.reason = "LLM call budget spent"
            break
        request = LLMRequest(prompts.cot_plan_prompt(goal, world.observation_text(ep.state), ep.history, failure),
                             "cot_plan", 1, config.temperature, seed)
        ep.llm_calls += 1
        steps = parse_script_plan(llm.complete(request).texts[0])
        outcome, failure = execute_plan(world, ep, steps)
        ep.trace.append({"call": "cot_plan", "steps": [s.text for s in steps], "outcome": outcome})
        if outcome == "failed":
            failures += 1
            if failures > config.max_replans:
                ep.reason = "replan budget spent"
                break
            continue  # global replanning: a whole new plan from the current state
        if outcome == "continue":
            continue  # grounding ended: the next plan starts from what the agent now sees
        ep.reason = outcome  # "finished" (the plan ran out) or "action budget spent"
        break
    return ep.result(world)


def execute_plan(world: HouseholdWorld, ep: Episode, steps) -> tuple[str, str]:
    """Run a script plan's lines in order.

    Returns the outcome ("finished", "continue", "failed", "action budget spent") and, after a
    failure, the failed step with the world's reason (the next prompt's feedback).
    """
    for step in steps:
        if step.kind in ("header", "assert"):  # CoT plans have neither; a stray one changes nothing
            continue
        if step.kind == "continue":
            return "continue", ""
        if not ep.can_act():
            return "action budget spent", ""
        if step.kind == "bad":
            ep.fail_line()
            return "failed", f"{step.text} (not a script line)"
        ok, reason = ep.act(world, step.text)
        if not ok:
            return "failed", f"{step.text} ({reason})"
    return "finished", ""
