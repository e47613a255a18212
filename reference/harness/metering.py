"""One meter per household episode, the same for every method: every LLM request (and every sample in
it) and every world attempt, by kind, charged to the same counters and capped by the same budget.

The harness wraps the LLM and each world handle it gives a method; the method cannot reach the
counters, so no method is charged differently from another (docs/benchmarks.md, "Who sees what").

World attempts are of three kinds:
- ``real``: an action sent to the world the episode is scored on (Exec's numerator/denominator);
- ``snapshot``: an action tried on a snapshot of the true world and thrown away unless the method
  commits it (TTA*'s subtask A*, global A*, LLM-MCTS-oracle's simulations);
- ``simulated``: an action tried on a world the agent built from its own belief (LLM-MCTS).

Goal reads: a method that is not an oracle may read the true goal status only to report its result
after its last request and attempt; a read followed by another request or attempt is a decision
made on the true goal, and the episode is refused (`PrivilegedRead`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from reference.baselines.episode import Budget
from reference.llm import LLMResponse

KINDS = ("real", "snapshot", "simulated")


class BudgetSpent(Exception):
    """A per-task budget ran out; the episode ends where the agent stands."""


class PrivilegedRead(RuntimeError):
    """A method acted after reading the true goal status."""


@dataclass
class Meter:
    budget: Budget
    oracle: bool = False  # an oracle variant may read the true goal (reported apart)
    llm_calls: int = 0
    samples: int = 0
    prompt_chars: int = 0
    tried: dict = field(default_factory=lambda: {k: 0 for k in KINDS})
    valid: dict = field(default_factory=lambda: {k: 0 for k in KINDS})
    events: int = 0
    goal_reads: list = field(default_factory=list)  # event count at each read of the true goal

    @property
    def attempts(self) -> int:
        return sum(self.tried.values())

    def charge_call(self, request) -> None:
        if self.llm_calls >= self.budget.llm_calls:
            raise BudgetSpent("LLM call budget spent")
        self._event()
        self.llm_calls += 1
        self.samples += request.n
        self.prompt_chars += sum(len(m.content) for m in request.messages)

    def charge_attempt(self, kind: str) -> None:
        if self.attempts >= self.budget.actions:
            raise BudgetSpent("world attempt budget spent")
        self._event()
        self.tried[kind] += 1

    def read_goal(self) -> None:
        self.goal_reads.append(self.events)

    def _event(self) -> None:
        if not self.oracle and self.goal_reads:
            raise PrivilegedRead("the method read the true goal status and then acted")
        self.events += 1

    def counts(self) -> dict:
        return {"llm_calls": self.llm_calls, "samples": self.samples, "prompt_chars": self.prompt_chars,
                "tried": self.tried["real"], "valid": self.valid["real"],
                "snapshot_tried": self.tried["snapshot"], "snapshot_valid": self.valid["snapshot"],
                "simulated_tried": self.tried["simulated"], "simulated_valid": self.valid["simulated"],
                "attempts": self.attempts}


class CountingLLM:
    """The episode's LLM: each request is charged before it is sent."""

    def __init__(self, llm, meter: Meter) -> None:
        self.llm, self.meter = llm, meter

    def complete(self, request) -> LLMResponse:
        self.meter.charge_call(request)
        return self.llm.complete(request)


class CountingWorld:
    """A world handle whose attempts are charged as ``kind``; the rest of the world passes through."""

    def __init__(self, world, meter: Meter, kind: str) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown attempt kind {kind!r}")
        self.world, self.meter, self.kind = world, meter, kind

    def observation_text(self, state):
        return self.world.observation_text(state)

    def attempt(self, state, action):
        self.meter.charge_attempt(self.kind)
        ok, new_state, reason = self.world.attempt(state, action)
        self.meter.valid[self.kind] += int(ok)
        return ok, new_state, reason

    def subtask_done(self, state, subtask):
        return self.world.subtask_done(state, subtask)

    def goal_status(self, state):
        self.meter.read_goal()
        return self.world.goal_status(state)
