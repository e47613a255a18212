"""High-level subtasks of TTA*'s task tree (TTA* Sec. III-A: "a standard format, such as
Navigate(place)"; "Each subtask node is associated with a deterministic termination condition,
which is checked against the current environment state").

Vocabulary: Navigate(place), Acquire(obj) / Acquire(obj, loc), Place(obj, target), Open(obj),
Close(obj), SwitchOn(obj), SwitchOff(obj). Arguments are class names or `class.id` (see
`goals.Ref`). The failure-prone rule (TTA* Sec. III-A, Alg. 2 FindFailures): "actions whose
success depends on uncertain object existence or location are marked as failure-prone, while
deterministic state-transition actions are not": Acquire with a location guess is failure-prone,
every other subtask is not.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .errors import GoalError, SubtaskError
from .goals import Ref
from .scene import State

ARITY = {"Navigate": (1,), "Acquire": (1, 2), "Place": (2,), "Open": (1,), "Close": (1,),
         "SwitchOn": (1,), "SwitchOff": (1,)}
_BY_LOWER = {name.lower(): name for name in ARITY}
_TEXT = re.compile(r"^\s*([A-Za-z_]+)\s*\((.*)\)\s*$")


@dataclass(frozen=True)
class Subtask:
    kind: str
    args: tuple  # of Ref

    def __str__(self) -> str:
        return f"{self.kind}(" + ", ".join(str(a) for a in self.args) + ")"

    @property
    def failure_prone(self) -> bool:
        """TTA* Alg. 2 FindFailures' rule: only an Acquire that guesses a location can fail for
        reasons the plan cannot see (the object is elsewhere, or absent)."""
        return self.kind == "Acquire" and len(self.args) == 2

    @property
    def location(self):
        """The location guess of an Acquire (the slot Alg. 2 replaces with alternatives)."""
        return self.args[1] if self.kind == "Acquire" and len(self.args) == 2 else None

    def with_location(self, location: str) -> "Subtask":
        """The alternative branch of a failure-prone Acquire: same object, another location."""
        if self.kind != "Acquire":
            raise SubtaskError(f"{self} has no location to replace")
        return Subtask("Acquire", (self.args[0], Ref.parse(location)))


def parse_subtask(text: str) -> Subtask:
    """Parse `Acquire(plate, fridge)`; raises SubtaskError naming what is wrong."""
    if not isinstance(text, str):
        raise SubtaskError("subtask must be a string")
    match = _TEXT.match(text)
    if not match:
        raise SubtaskError(f"expected 'Name(arg, ...)', got {text!r}")
    kind = _BY_LOWER.get(match.group(1).lower())
    if kind is None:
        raise SubtaskError(f"unknown subtask {match.group(1)!r} (known: {', '.join(ARITY)})")
    raw_args = [a.strip() for a in match.group(2).split(",")] if match.group(2).strip() else []
    if len(raw_args) not in ARITY[kind]:
        expected = " or ".join(str(n) for n in ARITY[kind])
        raise SubtaskError(f"{kind} takes {expected} argument(s), got {len(raw_args)}: {text!r}")
    try:
        args = tuple(Ref.parse(a) for a in raw_args)
    except GoalError as exc:
        raise SubtaskError(f"{exc} in {text!r}") from exc
    return Subtask(kind, args)


def _is_room_class(state: State, ref: Ref) -> bool:
    matches = ref.matches(state)
    return bool(matches) and all(state.node(n).is_room for n in matches)


def subtask_done(state: State, subtask: Subtask) -> bool:
    """The deterministic termination condition of each subtask on a state:
    - Navigate(room): the character is in that room; Navigate(object): it is CLOSE to one.
    - Acquire(obj[, loc]): the character holds one obj (the location is only a search hint).
    - Place(obj, target): an obj that is not held is ON or INSIDE a target.
    - Open/Close(obj): an obj the character is close to is OPEN / CLOSED.
    - SwitchOn/SwitchOff(obj): an obj the character is close to is ON / OFF.
    """
    kind, args = subtask.kind, subtask.args
    if kind == "Navigate":
        if _is_room_class(state, args[0]):
            return state.room_of(state.char) in args[0].matches(state)
        close = set(state.targets(state.char, "CLOSE"))
        return any(n in close for n in args[0].matches(state))
    if kind == "Acquire":
        held = set(state.held())
        return any(n in held for n in args[0].matches(state))
    if kind == "Place":
        held = set(state.held())
        targets = set(args[1].matches(state))
        return any(n not in held and (targets & set(state.targets(n, "ON")) or targets & set(state.targets(n, "INSIDE")))
                   for n in args[0].matches(state))
    wanted = {"Open": "OPEN", "Close": "CLOSED", "SwitchOn": "ON", "SwitchOff": "OFF"}[kind]
    return any(state.has_state(n, wanted) and state.is_close(n) for n in args[0].matches(state))
