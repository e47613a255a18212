"""What every household method shares: the per-task budgets and the episode result (docs/spec-notes.md ("Baselines"), P1).

    "For all baselines, we use their recommended configurations." (TTA* Sec. IV-B)

The papers give no budgets; ours are one set for every method, so no method wins by spending
more: LLM requests, world attempts of every kind, per task, charged by the harness's meter
(`reference.harness.metering`) to the same counters for every method. The expansion cap is kept
for the baselines' own loops but set so that it never binds before the call budget.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from reference import metrics

MAX_LLM_CALLS = 400  # LLM requests per task, whatever they ask for; TTA* on a four-goal task spends about 200
MAX_ACTIONS = 400  # world attempts per task of any kind: real, on snapshots, on belief worlds
MAX_EXPANSIONS = 400  # search expansions per task: never binding before the LLM-call budget


@dataclass(frozen=True)
class Budget:
    llm_calls: int = MAX_LLM_CALLS
    actions: int = MAX_ACTIONS
    expansions: int = MAX_EXPANSIONS

    def as_dict(self) -> dict:
        return {"llm_calls": self.llm_calls, "actions": self.actions, "expansions": self.expansions}


@dataclass
class Episode:
    """A running episode's world state and counts; every baseline loop keeps one."""

    state: Any
    budget: Budget
    llm_calls: int = 0
    tried: int = 0
    valid: int = 0
    expansions: int = 0
    history: list[str] = field(default_factory=list)  # the actions that executed, in order
    trace: list[dict] = field(default_factory=list)  # one entry per LLM plan / replan / decision
    reason: str = ""

    def can_call(self) -> bool:
        return self.llm_calls < self.budget.llm_calls

    def can_act(self) -> bool:
        return self.tried < self.budget.actions

    def act(self, world, action: str) -> tuple[bool, str | None]:
        """Try one action on the real world (counted for Exec); a valid one moves the episode on."""
        ok, new_state, reason = world.attempt(self.state, action)
        self.tried += 1
        if ok:
            self.valid += 1
            self.state = new_state
            self.history.append(action)
        return ok, reason

    def fail_line(self) -> None:
        """An unparseable plan line: a step that maps to no admissible action (counted against Exec)."""
        self.tried += 1

    def result(self, world) -> dict:
        satisfied, total = world.goal_status(self.state)
        return {"success": metrics.success(satisfied, total), "gcr": metrics.goal_condition_rate(satisfied, total),
                "exec": metrics.execution_rate(self.valid, self.tried), "actions": list(self.history),
                "tried": self.tried, "valid": self.valid, "llm_calls": self.llm_calls,
                "expansions": self.expansions, "reason": self.reason, "trace": self.trace,
                "final_state": self.state}
