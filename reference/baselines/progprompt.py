"""ProgPrompt with local replanning (Singh et al. 2023, "ProgPrompt: Generating Situated Robot Task Plans
using Large Language Models"; as a TTA* baseline, Sec. IV-B).

    "ProgPrompt replans from the failure point" (TTA* Sec. IV-B); "Local replanning can miss
    decomposition errors introduced in earlier steps, which may lead to repeated but ineffective
    revisions" (Sec. I). ProgPrompt's plans are programs with a comment per step group and
    assertions whose else-branch is a recovery action (Singh et al. Sec. III).

One request writes a program: a ``# ...`` comment per part of the goal (the decomposition), script
lines, and ``assert close to <x> (id) else: <recovery>`` before acting. The agent runs it; an
assertion is checked on the current observation and, when false, its recovery runs first. On a
failure, or at ``CONTINUE`` where grounding ends, the agent asks to rewrite the program from that
point: the request carries the comments of the parts not yet finished, so the decomposition of the
first program is kept (docs/spec-notes.md ("Baselines"), P5-P6). The episode ends when a program runs
out, or after `MAX_REPLANS` failures.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from reference import prompts
from reference.baselines.episode import Budget, Episode
from reference.llm import LLM, LLMRequest
from reference.parsing import PlanStep, lines_of, parse_script_plan
from reference.tta import HouseholdWorld

MAX_REPLANS = 10  # local replans after failures, the same number as CoT's global ones
TEMPERATURE = 0.0


@dataclass(frozen=True)
class ProgPromptConfig:
    max_replans: int = MAX_REPLANS
    temperature: float = TEMPERATURE

    def as_dict(self) -> dict:
        return {"max_replans": self.max_replans, "temperature": self.temperature}


def close_to(observation: str, target: str) -> bool:
    """``assert close to <cup> (8)``: the observation's ``close to:`` line names ``cup (8)``."""
    ref = re.sub(r"<([^<>]+)>[ \t]*\(([0-9]+)\)", r"\1 (\2)", target)
    line = next((l for l in lines_of(observation) if l.startswith("close to:")), "")  # the ASCII grammar's lines
    return any(part.strip(" \t") == ref for part in line[len("close to:"):].split(";"))


def run_progprompt(goal: str, world: HouseholdWorld, state: Any, llm: LLM, seed: int = 0,
                   config: ProgPromptConfig = ProgPromptConfig(), budget: Budget = Budget()) -> dict:
    """One ProgPrompt episode from ``state``: program, execute with assertions, replan locally."""
    ep = Episode(state, budget)
    if not ep.can_call():
        ep.reason = "LLM call budget spent"
        return ep.result(world)
    request = LLMRequest(prompts.program_prompt(goal, world.observation_text(ep.state), ep.history),
                         "program", 1, config.temperature, seed)
    ep.llm_calls += 1
    steps = parse_script_plan(llm.complete(request).texts[0])
    parts = [s.text for s in steps if s.kind == "header"]  # the program's decomposition, kept to the end
    failures = 0
    while True:
        outcome, part, where = execute_program(world, ep, steps, parts)
        ep.trace.append({"call": "program" if len(ep.trace) == 0 else "program_replan",
                         "steps": [s.text for s in steps], "outcome": outcome})
        if outcome in ("finished", "action budget spent"):
            ep.reason = outcome
            break
        if outcome == "failed":
            failures += 1
            if failures > config.max_replans:
                ep.reason = "replan budget spent"
                break
        if not ep.can_call():
            ep.reason = "LLM call budget spent"
            break
        remaining = parts[part:] if parts else []  # local: from the part where it stopped to the end
        request = LLMRequest(prompts.program_replan_prompt(goal, world.observation_text(ep.state), ep.history,
                                                           remaining, where), "program_replan", 1,
                             config.temperature, seed)
        ep.llm_calls += 1
        steps = parse_script_plan(llm.complete(request).texts[0])
    return ep.result(world)


def execute_program(world: HouseholdWorld, ep: Episode, steps: list[PlanStep],
                    parts: list[str]) -> tuple[str, int, str]:
    """Run a program; returns (outcome, index of the part it stopped in, what stopped it)."""
    part = 0
    for step in steps:
        if step.kind == "header":
            part = parts.index(step.text) if step.text in parts else part
            continue
        if step.kind == "continue":
            return "continue", part, "CONTINUE"
        if not ep.can_act():
            return "action budget spent", part, ""
        if step.kind == "bad":
            ep.fail_line()
            return "failed", part, f"{step.text} (not a script line)"
        if step.kind == "assert":
            if not close_to(world.observation_text(ep.state), step.text):
                ok, reason = ep.act(world, step.recovery)
                if not ok:
                    return "failed", part, f"{step.recovery} ({reason})"
            continue
        ok, reason = ep.act(world, step.text)
        if not ok:
            return "failed", part, f"{step.text} ({reason})"
    return "finished", part, ""
