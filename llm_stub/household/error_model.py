"""The scripted household LLM's error model (docs/llm-stub.md): the rates of every kind of error the
papers describe, the two assumptions no paper fixes, and one request's sample (`Sample`), whose goal
reading every household prompt shares. `model.py` answers the TTA* prompts and `baselines.py` the
baselines' prompts with it; the rates are part of the model card and never tuned to make a method win.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from llm_stub.household.knowledge import NEAR_TARGETS, parse_goal, siblings
from reference.rng import seeded_rng

# ---- the error model (docs/llm-stub.md); rates are per goal clause, per plan or per line ----
P_FORGET_GOAL = 0.0025  # a goal reading leaves out a clause (decomposition error); calibrated (v2)
P_WRONG_OBJECT = 0.03  # a goal reading names another object of the same kind (grounding error)
P_GENERAL_MISREAD = 0.10  # a clause in an unfamiliar phrasing is read with a wrong target (or relation)
P_JUNK_LINE = 0.05  # a plan contains a line that is not a subtask
P_ALTERNATIVE_ODD = 0.10  # an alternative location comes from a vague prior instead of commonsense
P_SKIP_STEP = 0.08  # a walk line is dropped and the action after it written in its place (skipped precondition)
P_WRONG_ID = 0.04  # a script line names the right class with a wrong instance id
P_UNPARSEABLE = 0.04  # a script line comes out as prose
P_FUTURE_OFF = 0.30  # a future sequence is one action too long or too short
P_FUTURE_WILD = 0.05  # a future sequence has an arbitrary length (0-9)
STEPS_PER_GOAL = 4  # its rough estimate of the actions one more goal clause takes
EXPLORATION = 0.25  # at temperature T a proposal departs from the best action with probability EXPLORATION * T
# horizon effect: the j-th clause of a goal reading, and a script line with j lines before it in the
# episode's script (the prompt's "Actions so far" plus the lines already written in this answer),
# err at the base rate x (1 + HORIZON_GROWTH * j); set by the calibration (docs/llm-stub.md)
HORIZON_GROWTH = 0.2  # calibrated (v2)
# how goal readings correlate: "independent" (each answer reads the goal afresh) or "episode" (one
# reading per goal and episode seed, repeated in every answer of the episode)
GOAL_CORRELATION = "independent"
CORRELATIONS = ("independent", "episode")


@dataclass(frozen=True)
class Assumptions:
    """The two assumptions of the error model that no paper fixes; benchmarks sweep them."""

    goal_correlation: str = GOAL_CORRELATION
    horizon_growth: float = HORIZON_GROWTH

    def __post_init__(self) -> None:
        if self.goal_correlation not in CORRELATIONS:
            raise ValueError(f"goal_correlation must be one of {CORRELATIONS}, not {self.goal_correlation!r}")
        if not self.horizon_growth >= 0:
            raise ValueError("horizon_growth must be >= 0")

    def horizon(self, j: int) -> float:
        """The factor of the j-th (0-based) clause of a goal reading or line of a script."""
        return 1.0 + self.horizon_growth * j


@dataclass
class Sample:
    """One sample of one request: the prompt text, its random stream and what the reading depends on."""

    text: str
    rng: random.Random
    temperature: float
    seed: int
    key: str
    index: int
    assumptions: Assumptions

    def horizon(self, j: int) -> float:
        return self.assumptions.horizon(j)

    def read_goal(self, goal: str) -> list[dict]:
        """The goal's clauses as the model reads them, with its decomposition errors (per clause j).

        The same function for every prompt that makes it read a goal (TTA* plans, CoT plans,
        ProgPrompt programs, whole-goal proposals and futures). Its random stream is the sample's
        own (independent) or one per goal and episode seed (episode), by `Assumptions`.
        """
        if self.assumptions.goal_correlation == "episode":
            rng = seeded_rng("household-llm-goal", goal, self.seed)
        else:
            rng = seeded_rng("household-llm-goal", self.key, self.index)
        clauses = []
        for j, clause in enumerate(parse_goal(goal)):
            h = self.horizon(j)
            if clause["relation"] is None or rng.random() < P_FORGET_GOAL * h:
                continue
            if clause["relation"] != "STATE" and rng.random() < P_WRONG_OBJECT * h:
                clause = {**clause, "object": sibling_class(clause["object"], rng)}
            if clause["general"] and rng.random() < P_GENERAL_MISREAD * h:
                clause = misread(clause)
            clauses.append(clause)
        return clauses


def misread(clause: dict) -> dict:
    """An unfamiliar phrasing read wrongly: a similar target, or (with none) the other relation."""
    near = NEAR_TARGETS.get(clause["target"])
    if near:
        return {**clause, "target": near}
    if clause["relation"] == "STATE":
        return {**clause, "state": "OFF"}
    return {**clause, "relation": "ON" if clause["relation"] == "INSIDE" else "INSIDE"}


def sibling_class(obj: str, rng: random.Random) -> str:
    """Another class it knows of the same kind (any class it knows when it cannot tell the kind)."""
    others = siblings(obj)
    return rng.choice(others) if others else obj


def wrong_id(action: str, rng: random.Random) -> str:
    head, sep, tail = action.rpartition("(")
    if not sep:
        return action
    number = int(tail.rstrip(")"))
    return f"{head}({number + rng.choice((1, 2, 3, -1))})"
