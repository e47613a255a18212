"""The scripted household LLM: a noisy commonsense expert that reads only its prompt (docs/llm-stub.md).

It answers the TTA* requests of `reference.prompts` (purposes ``plan``,
``alternatives``, ``propose_actions``, ``future``; the baselines' ``cot_plan``, ``program``,
``program_replan`` are answered by `llm_stub.household.baselines`) from the request text alone:
the goal sentence, the observation, the action history, the planner style. It is
deterministic: every sample is drawn from `seeded_rng("household-llm", key, i)`,
the key being the SHA-256 of the whole request (messages, n, temperature, seed,
purpose). Its errors are the kinds the papers describe, each at the rate of `llm_stub.household.error_model`;
the rates are part of its model card and never tuned to make a method win.
"""

from __future__ import annotations

import random
import re
from functools import lru_cache

from llm_stub.household import skills
from llm_stub.household.baselines import ANSWERS as BASELINE_ANSWERS
from llm_stub.household.error_model import (EXPLORATION, GOAL_CORRELATION, HORIZON_GROWTH, P_ALTERNATIVE_ODD,
                                            P_FUTURE_OFF, P_FUTURE_WILD, P_JUNK_LINE, P_SKIP_STEP, P_UNPARSEABLE,
                                            P_WRONG_ID, STEPS_PER_GOAL, Assumptions, Sample, wrong_id)
from llm_stub.household.knowledge import OPENABLE, location_prior, rooms_of
from llm_stub.household.text import block, history, observation, sections, subtask_parts
from reference.llm import LLMRequest, LLMResponse
from reference.rng import seeded_rng

STYLE_WORDS = {"shortest": "direct", "careful": "thorough", "first looks": "search-first"}


class ScriptedHouseholdLLM:
    """Implements `reference.llm.LLM` for the household prompts."""

    name = "scripted-household-v2"

    def __init__(self, goal_correlation: str = GOAL_CORRELATION, horizon_growth: float = HORIZON_GROWTH) -> None:
        self.assumptions = Assumptions(goal_correlation, horizon_growth)

    def complete(self, request: LLMRequest) -> LLMResponse:
        text = "\n".join(m.content for m in request.messages if m.role == "user")
        key = request.key()
        answer = {"plan": self._plan, "alternatives": self._alternatives,
                  "propose_actions": self._propose, "future": self._future}.get(request.purpose)
        if answer is None:  # the baseline prompts (CoT, ProgPrompt, LLM-MCTS): llm_stub/household/baselines.py
            answer = BASELINE_ANSWERS.get(request.purpose)
        texts = []
        for i in range(request.n):
            sample = Sample(text, seeded_rng("household-llm", key, i), request.temperature, request.seed, key, i,
                            self.assumptions)
            texts.append(answer(sample) if answer else "I cannot help with that.")
        return LLMResponse(tuple(texts))

    # ------------------------------------------------------------------ plans

    def _plan(self, s: Sample) -> str:
        info = sections(s.text)
        rng = s.rng
        style = next((st for word, st in STYLE_WORDS.items() if word in info.get("Style", "")), "direct")
        obs = observation(block(s.text, "Observation"))
        lines: list[str] = []
        for clause in s.read_goal(info.get("Goal", "")):
            if clause["relation"] == "STATE":
                verb = "SwitchOn" if clause["state"] == "ON" else "SwitchOff"
                lines += ([f"Navigate({rooms_of(clause['target'])[0]})"] if style == "thorough" else [])
                lines.append(f"{verb}({clause['target']})")
                continue
            obj, target = clause["object"], clause["target"]
            where = _guess_location(obj, obs, rng, s.temperature)
            if style in ("thorough", "search-first"):
                lines.append(f"Navigate({rooms_of(where)[0]})")
            lines.append(f"Acquire({obj}, {where})")
            if style == "thorough":
                lines.append(f"Navigate({rooms_of(target)[0]})")
                if target in OPENABLE:
                    lines.append(f"Open({target})")
            lines.append(f"Place({obj}, {target})")
            if style == "thorough" and target in OPENABLE:
                lines.append(f"Close({target})")
        lines = _dedupe_consecutive(lines)
        if rng.random() < P_JUNK_LINE:
            lines.insert(rng.randrange(len(lines) + 1), "Then check that everything is in order.")
        return "\n".join(lines)

    def _alternatives(self, s: Sample) -> str:
        info = sections(s.text)
        rng = s.rng
        kind, args = subtask_parts(info.get("Subtask", ""))
        rest = [l.strip() for l in block(s.text, "Rest of the plan").splitlines() if _SUBTASK_LINE.match(l.strip())]
        count = int(next((w for w in s.text.split() if w.isdigit()), "2"))
        if kind != "Acquire" or not args:
            return ""
        obj, tried = args[0], args[1] if len(args) > 1 else None
        ranked = [p for p, _ in location_prior(obj) if p != tried]
        blocks = []
        for _ in range(min(count, len(ranked))):
            if rng.random() < P_ALTERNATIVE_ODD:
                pick = rng.choice(["kitchen_counter", "kitchen_table", "sofa", "desk", "shelf", "nightstand"])
            else:
                pick = _weighted(ranked, location_prior(obj), rng, s.temperature)
            if pick in ranked:
                ranked.remove(pick)
            blocks.append("\n".join([f"Acquire({obj}, {pick})", *rest]))
        return "\n\n".join(blocks)

    # ------------------------------------------------------------------ actions

    def _current(self, s: Sample, info: dict, obs, hist) -> tuple[str, list[str], int]:
        """The subtask it works on: the prompt's, or for a whole goal (global search) the next clause."""
        subtask = info.get("Subtask", "")
        if "(" in subtask:
            kind, args = subtask_parts(subtask)
            return kind, args, 0
        step = skills.goal_step(s.read_goal(subtask), obs, hist)
        return step if step else ("", [], 0)

    def _propose(self, s: Sample) -> str:
        info = sections(s.text)
        rng = s.rng
        obs, hist = observation(block(s.text, "Observation")), history(s.text)
        kind, args, _ = self._current(s, info, obs, hist)
        ranked = list(_ranked_actions(s.text, kind, tuple(args)))
        h = s.horizon(len(hist))  # this line has len(hist) lines before it in the episode's script
        if not ranked or rng.random() < P_UNPARSEABLE * h:
            return f"I would look around the {obs.room[0] if obs.room else 'house'} first."
        choice = ranked[0]
        if len(ranked) > 1 and rng.random() < EXPLORATION * s.temperature:
            others = ranked[1:]  # the second-best is likelier than the fifth
            choice = rng.choices(others, weights=[1.0 / (rank + 1) for rank in range(len(others))])[0]
        roll = rng.random()  # one roll, two disjoint intervals: P(skip) and P(wrong id) are exactly the card's
        if roll < P_SKIP_STEP * h:
            if choice.startswith("[Walk]"):
                choice = _after_walk(kind, args, obs, hist, choice) or choice
        elif roll < (P_SKIP_STEP + P_WRONG_ID) * h:
            choice = wrong_id(choice, rng)
        return choice

    def _future(self, s: Sample) -> str:
        info = sections(s.text)
        rng = s.rng
        obs = observation(block(s.text, "Observation"))
        kind, args, later = self._current(s, info, obs, history(s.text))
        steps = skills.remaining_steps(kind, args, obs, info.get("Next action", "")) + STEPS_PER_GOAL * later
        roll = rng.random()
        if roll < P_FUTURE_WILD:
            steps = rng.randint(0, 9)
        elif roll < P_FUTURE_WILD + P_FUTURE_OFF:
            steps = max(0, steps + rng.choice((-1, 1)))
        if steps == 0:
            return "DONE"
        return "\n".join(f"[Walk] <{args[-1] if args else 'room'}> ({i})" for i in range(steps))


_SUBTASK_LINE = re.compile(r"^[A-Z][A-Za-z]*\(.*\)$")


@lru_cache(maxsize=256)  # the n samples of a request rank the same prompt alike: rank it once
def _ranked_actions(text: str, kind: str, args: tuple[str, ...]) -> tuple[str, ...]:
    """The skill model's ranked next actions for the subtask ``kind(args)`` on the prompt ``text``."""
    return tuple(skills.next_actions(kind, list(args), observation(block(text, "Observation")), history(text)))


def _guess_location(obj: str, obs, rng: random.Random, temperature: float) -> str:
    """Where the plate is: seen in the observation, else a commonsense guess (sampled when T > 0)."""
    for item in obs.visible.values():
        if item.cls == obj and item.parent is not None and item.parent in obs.visible:
            return obs.visible[item.parent].cls
    prior = location_prior(obj)
    return _weighted([p for p, _ in prior], prior, rng, temperature)


def _weighted(candidates: list[str], prior, rng: random.Random, temperature: float) -> str:
    weights = dict(prior)
    if temperature <= 0 or not candidates:
        return candidates[0] if candidates else "kitchen_counter"
    sharpened = [weights.get(c, 1) ** (1.0 / temperature) for c in candidates]
    return rng.choices(candidates, weights=sharpened)[0]


def _after_walk(kind, args, obs, hist, walk: str) -> str | None:
    """The action that would follow ``walk``, proposed as if the walk had already happened."""
    target_id = int(walk.rsplit("(", 1)[1].rstrip(")"))
    if target_id not in obs.visible:
        return None
    obs.close = obs.close | {target_id}
    following = skills.next_actions(kind, args, obs, hist)
    return following[0] if following and not following[0].startswith("[Walk]") else None


def _dedupe_consecutive(lines: list[str]) -> list[str]:
    out: list[str] = []
    for l in lines:
        if not out or out[-1] != l:
            out.append(l)
    return out
