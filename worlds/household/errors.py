"""Typed errors and failure reasons of the household world.

Bad *input* (a graph JSON that is not a scene graph, a script line that does not parse) raises an
exception naming the field or line. A well-formed action whose preconditions do not hold is not
an error: it returns a `Failure` with a reason code, and the state is left unchanged, as
VirtualHome's executor yields no successor state.
"""

from __future__ import annotations


class HouseholdError(ValueError):
    """Base class of the world's input errors."""


class GraphError(HouseholdError):
    """A scene-graph JSON document is malformed; `field` names the offending path, e.g. `edges[3].to_id`."""

    def __init__(self, field: str, message: str):
        super().__init__(f"{field}: {message}")
        self.field = field


class ScriptError(HouseholdError):
    """A script line does not parse; `line` is its 1-based number and `code` the reason code."""

    def __init__(self, line: int, code: str, message: str):
        super().__init__(f"line {line}: {message}")
        self.line = line
        self.code = code


class SubtaskError(HouseholdError):
    """A high-level subtask text does not parse."""


class GoalError(HouseholdError):
    """A goal predicate text or record does not parse."""


# Reason codes of failed actions. Parse-level codes first, then precondition codes; each names
# the first precondition (in VirtualHome's check order) that does not hold.
REASONS = (
    "bad-syntax", "unknown-action", "wrong-arity", "unknown-object",
    "not-close", "hands-full", "inside-closed", "not-grabbable", "already-held", "not-holding",
    "not-openable", "already-open", "already-closed", "switched-on", "no-switch", "already-on",
    "already-off", "unplugged", "no-plug", "already-plugged-in", "already-plugged-out",
    "sitting", "not-sitting", "already-sitting", "already-lying", "not-sittable", "not-lieable",
    "occupied", "no-room", "not-facing", "other-room", "not-drinkable", "not-readable",
    "not-pourable", "not-recipient", "not-clothes", "not-worn", "not-person", "not-movable",
    "not-eatable", "not-cuttable", "no-knife", "not-squeezable", "not-grabbed", "not-typeable",
    "not-lookable", "empty-hands",
)


_KNOWN_REASONS = frozenset(REASONS)


class Failure(str):
    """Why an action did not execute: a `code` from `REASONS` and a human-readable `message`.

    It is a `str` ("code: message"), so it goes straight into prompts, logs and JSON, and it is
    typed: callers branch on `.code`, never on the wording. (No per-instance dict: a search
    makes thousands of these; `code` and `message` are read back from the text.)
    """

    __slots__ = ()

    def __new__(cls, code: str, message: str):
        if code not in _KNOWN_REASONS:
            raise ValueError(f"unknown failure code {code!r}")
        return str.__new__(cls, f"{code}: {message}")

    @property
    def code(self) -> str:
        return self[:self.index(": ")]

    @property
    def message(self) -> str:
        return self[self.index(": ") + 2:]

    def __getnewargs__(self):
        return (self.code, self.message)
