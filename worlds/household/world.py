"""`HouseholdWorld`: the seam the TTA* agent and the baselines call (docs/household.md, "Protocol").

States are opaque immutable snapshots (`scene.State`); restoring is passing an old one back.
    observe(s)            -> Observation(text, data)   partial observation of the character's room
    attempt(s, action)    -> (ok, new_s, reason)       one VirtualHome script line; failure keeps s
    subtask_done(s, sub)  -> bool                      TTA* termination condition of a subtask
    goal_status(s)        -> GoalStatus                SR / GCR of the task's goal
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import SubtaskError
from .execute import attempt as attempt_action
from .goals import GoalStatus, Predicate, goal_status, parse_predicate
from .observation import observe_global, observe_partial, render_text
from .scene import State
from .subtasks import Subtask, parse_subtask, subtask_done


@dataclass(frozen=True)
class Observation:
    text: str
    data: dict


class HouseholdWorld:
    """A household task: an initial state and a goal. Holds no mutable episode state."""

    def __init__(self, initial: State, goal=(), goal_text: str = ""):
        self.initial = initial
        self.goal: tuple[Predicate, ...] = tuple(parse_predicate(g) if isinstance(g, str) else g for g in goal)
        self.goal_text = goal_text

    @classmethod
    def from_graph(cls, document: dict, goal=(), goal_text: str = "", char_id: int | None = None) -> "HouseholdWorld":
        return cls(State.from_dict(document, char_id), goal, goal_text)

    def reset(self) -> State:
        return self.initial

    def observe(self, state: State) -> Observation:
        data = observe_partial(state)
        return Observation(render_text(data), data)

    def observe_global(self, state: State) -> dict:
        return observe_global(state)

    def attempt(self, state: State, action) -> tuple[bool, State, str | None]:
        return attempt_action(state, action)

    def subtask_done(self, state: State, subtask) -> bool:
        if isinstance(subtask, str):
            subtask = parse_subtask(subtask)
        if not isinstance(subtask, Subtask):
            raise SubtaskError(f"not a subtask: {subtask!r}")
        return subtask_done(state, subtask)

    def goal_status(self, state: State) -> GoalStatus:
        return goal_status(state, list(self.goal))
