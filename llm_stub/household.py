"""The scripted household LLM: a noisy commonsense expert that reads only its prompt (docs/llm-stub.md).

It answers the TTA* requests of `reference.prompts` (purposes ``plan``,
``alternatives``, ``propose_actions``, ``future``; the baselines' ``cot_plan``, ``program``,
``program_replan`` are answered by `llm_stub.household_baselines`) from the request text alone:
the goal sentence, the observation, the action history, the planner style. It is
deterministic: every sample is drawn from `seeded_rng("household-llm", key, i)`,
the key being the SHA-256 of the whole request (messages, n, temperature, seed,
purpose). Its errors are the kinds the papers describe, each at the rate below;
the rates are part of its model card and never tuned to make a method win.
"""

from __future__ import annotations

import random

from llm_stub import household_skills as skills
from llm_stub.household_knowledge import OPENABLE, location_prior, parse_goal, rooms_of
from llm_stub.household_text import block, history, observation, sections, subtask_parts
from reference.llm import LLMRequest, LLMResponse
from reference.rng import seeded_rng

# ---- the error model (docs/llm-stub.md); rates are per goal clause, per plan or per sample ----
P_FORGET_GOAL = 0.015  # a plan leaves out one goal clause (decomposition error); calibrated, was 0.05
P_WRONG_OBJECT = 0.03  # a plan names another object of the same kind (grounding error)
P_JUNK_LINE = 0.05  # a plan contains a line that is not a subtask
P_ALTERNATIVE_ODD = 0.10  # an alternative location comes from a vague prior instead of commonsense
P_SKIP_STEP = 0.08  # a proposed action skips its precondition (e.g. grab before walking there)
P_WRONG_ID = 0.04  # a proposed action names the right class with a wrong instance id
P_UNPARSEABLE = 0.04  # a proposal is prose instead of a script line
P_FUTURE_OFF = 0.30  # a future sequence is one action too long or too short
P_FUTURE_WILD = 0.05  # a future sequence has an arbitrary length (0-9)
STEPS_PER_GOAL = 4  # its rough estimate of the actions one more goal clause takes
EXPLORATION = 0.25  # at temperature T a proposal departs from the best action with probability EXPLORATION * T
# horizon effect: the j-th clause or line of one answer errs at its rate x (1 + HORIZON_GROWTH * j); calibrated, was 0
HORIZON_GROWTH = 3.0


def horizon(j: int) -> float:
    """The horizon factor of the j-th (0-based) clause or line the model writes in one answer."""
    return 1.0 + HORIZON_GROWTH * j

STYLE_WORDS = {"shortest": "direct", "careful": "thorough", "first looks": "search-first"}


class ScriptedHouseholdLLM:
    """Implements `reference.llm.LLM` for the household prompts."""

    name = "scripted-household-v1"

    def complete(self, request: LLMRequest) -> LLMResponse:
        text = "\n".join(m.content for m in request.messages if m.role == "user")
        key = request.key()
        answer = {"plan": self._plan, "alternatives": self._alternatives,
                  "propose_actions": self._propose, "future": self._future}.get(request.purpose)
        if answer is None:  # the baseline prompts (CoT, ProgPrompt): llm_stub/household_baselines.py
            from llm_stub.household_baselines import ANSWERS

            answer = ANSWERS.get(request.purpose)
        texts = []
        for i in range(request.n):
            rng = seeded_rng("household-llm", key, i)
            texts.append(answer(text, rng, request.temperature, request.seed) if answer else "I cannot help with that.")
        return LLMResponse(tuple(texts))

    # ------------------------------------------------------------------ plans

    def _plan(self, text: str, rng: random.Random, temperature: float, seed: int) -> str:
        info = sections(text)
        style = next((s for word, s in STYLE_WORDS.items() if word in info.get("Style", "")), "direct")
        obs = observation(block(text, "Observation"))
        lines: list[str] = []
        for j, clause in enumerate(parse_goal(info.get("Goal", ""))):
            if clause["relation"] is None or rng.random() < P_FORGET_GOAL * horizon(j):
                continue
            if clause["relation"] == "STATE":
                verb = "SwitchOn" if clause["state"] == "ON" else "SwitchOff"
                lines += ([f"Navigate({rooms_of(clause['target'])[0]})"] if style == "thorough" else [])
                lines.append(f"{verb}({clause['target']})")
                continue
            obj, target = clause["object"], clause["target"]
            if rng.random() < P_WRONG_OBJECT * horizon(j):
                obj = _sibling_class(obj, rng)
            where = _guess_location(obj, obs, rng, temperature)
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

    def _alternatives(self, text: str, rng: random.Random, temperature: float, seed: int) -> str:
        info = sections(text)
        kind, args = subtask_parts(info.get("Subtask", ""))
        rest = [l for l in block(text, "Rest of the plan").splitlines() if l.strip() and not l.startswith("(")]
        count = int(next((w for w in text.split() if w.isdigit()), "2"))
        if kind != "Acquire" or not args:
            return ""
        obj, tried = args[0], args[1] if len(args) > 1 else None
        ranked = [p for p, _ in location_prior(obj) if p != tried]
        blocks = []
        for _ in range(min(count, len(ranked))):
            if rng.random() < P_ALTERNATIVE_ODD:
                pick = rng.choice(["kitchen_counter", "kitchen_table", "sofa", "desk", "shelf", "nightstand"])
            else:
                pick = _weighted(ranked, location_prior(obj), rng, temperature)
            if pick in ranked:
                ranked.remove(pick)
            blocks.append("\n".join([f"Acquire({obj}, {pick})", *rest]))
        return "\n\n".join(blocks)

    # ------------------------------------------------------------------ actions

    def _current(self, info: dict, obs, hist, seed: int) -> tuple[str, list[str], int]:
        """The subtask it works on: the prompt's, or for a whole goal (global search) the next clause.

        Reading a whole goal it makes the same decomposition errors as when it writes a plan, at the
        same rates; they are drawn once per goal and seed, so it misreads a goal the same way at every
        step of one episode, as a plan carries its errors to the end.
        """
        subtask = info.get("Subtask", "")
        if "(" in subtask:
            kind, args = subtask_parts(subtask)
            return kind, args, 0
        rng = seeded_rng("household-llm-goal", subtask, seed)
        clauses = []
        for j, clause in enumerate(parse_goal(subtask)):
            if clause["relation"] is None or rng.random() < P_FORGET_GOAL * horizon(j):
                continue
            if clause["relation"] != "STATE" and rng.random() < P_WRONG_OBJECT * horizon(j):
                clause = {**clause, "object": _sibling_class(clause["object"], rng)}
            clauses.append(clause)
        step = skills.goal_step(clauses, obs, hist)
        return step if step else ("", [], 0)

    def _propose(self, text: str, rng: random.Random, temperature: float, seed: int) -> str:
        info = sections(text)
        obs, hist = observation(block(text, "Observation")), history(text)
        kind, args, _ = self._current(info, obs, hist, seed)
        ranked = skills.next_actions(kind, args, obs, hist)
        if not ranked or rng.random() < P_UNPARSEABLE:
            return f"I would look around the {obs.room[0] if obs.room else 'house'} first."
        choice = ranked[0]
        if len(ranked) > 1 and rng.random() < EXPLORATION * temperature:
            others = ranked[1:]  # the second-best is likelier than the fifth
            choice = rng.choices(others, weights=[1.0 / (rank + 1) for rank in range(len(others))])[0]
        roll = rng.random()
        if roll < P_SKIP_STEP and choice.startswith("[Walk]"):
            skipped = _after_walk(kind, args, obs, hist, choice)
            choice = skipped or choice
        elif roll < P_SKIP_STEP + P_WRONG_ID:
            choice = _wrong_id(choice, rng)
        return choice

    def _future(self, text: str, rng: random.Random, temperature: float, seed: int) -> str:
        info = sections(text)
        obs = observation(block(text, "Observation"))
        kind, args, later = self._current(info, obs, history(text), seed)
        steps = skills.remaining_steps(kind, args, obs, info.get("Next action", "")) + STEPS_PER_GOAL * later
        roll = rng.random()
        if roll < P_FUTURE_WILD:
            steps = rng.randint(0, 9)
        elif roll < P_FUTURE_WILD + P_FUTURE_OFF:
            steps = max(0, steps + rng.choice((-1, 1)))
        if steps == 0:
            return "DONE"
        return "\n".join(f"[Walk] <{args[-1] if args else 'room'}> ({i})" for i in range(steps))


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


def _sibling_class(obj: str, rng: random.Random) -> str:
    from worlds.household.catalog import BASE_OBJECTS

    kind = BASE_OBJECTS.get(obj, ("",))[0]
    others = sorted(c for c, (k, _) in BASE_OBJECTS.items() if k == kind and c != obj)
    return rng.choice(others) if others else obj


def _after_walk(kind, args, obs, hist, walk: str) -> str | None:
    """The action that would follow ``walk``, proposed as if the walk had already happened."""
    target_id = int(walk.rsplit("(", 1)[1].rstrip(")"))
    if target_id not in obs.visible:
        return None
    obs.close = obs.close | {target_id}
    following = skills.next_actions(kind, args, obs, hist)
    return following[0] if following and not following[0].startswith("[Walk]") else None


def _wrong_id(action: str, rng: random.Random) -> str:
    head, sep, tail = action.rpartition("(")
    if not sep:
        return action
    number = int(tail.rstrip(")"))
    return f"{head}({number + rng.choice((1, 2, 3, -1))})"


def _dedupe_consecutive(lines: list[str]) -> list[str]:
    out: list[str] = []
    for l in lines:
        if not out or out[-1] != l:
            out.append(l)
    return out
