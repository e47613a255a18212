"""Goal predicates and the success metrics SR and GCR (TTA* Sec. IV-A: "SR", "GCR").

A goal is a list of predicates over the final state: INSIDE(a, b), ON(a, b), HOLDS(a) and state
predicates OPEN(a), CLOSED(a), ON(a) (switched on: one argument), OFF(a), CLEAN(a), ... Arguments are bound to a
class name (`plate`: any plate) or to a node id (`plate.12`, the `name.id` form of
virtualhome-eval's `tl_goal` formulas). A predicate may ask for `count` distinct objects
(LLM-MCTS' "on_plate_table: 2"). SR = every predicate satisfied; GCR = satisfied share of the
count-weighted predicates (see docs/spec-notes.md ("Household world") for ProgPrompt's final-minus-initial GCR).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .errors import GoalError
from .scene import State
from .vocabulary import HOLDS, STATES

RELATION_KINDS = ("INSIDE", "ON")
KINDS = RELATION_KINDS + ("HOLDS", "STATE")


@dataclass(frozen=True)
class Ref:
    """A class-bound (`node_id is None`) or id-bound reference to scene nodes."""

    class_name: str
    node_id: int | None = None

    def matches(self, state: State) -> tuple:
        if self.node_id is not None:
            ok = state.has_node(self.node_id) and state.node(self.node_id).class_name == self.class_name
            return (self.node_id,) if ok else ()
        return state.nodes_of_class(self.class_name)

    def __str__(self) -> str:
        return self.class_name if self.node_id is None else f"{self.class_name}.{self.node_id}"

    @classmethod
    def parse(cls, text: str) -> "Ref":
        text = text.strip()
        match = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(?:\.(\d+))?", text)
        if not match:
            raise GoalError(f"bad object reference {text!r} (expected 'class' or 'class.id')")
        return cls(match.group(1).lower(), int(match.group(2)) if match.group(2) else None)


@dataclass(frozen=True)
class Predicate:
    kind: str                 # INSIDE | ON | HOLDS | STATE
    subject: Ref
    target: Ref | None = None  # INSIDE / ON
    state: str | None = None   # STATE
    count: int = 1

    def satisfied_count(self, state: State) -> int:
        """How many distinct subject nodes satisfy it (capped at `count`)."""
        hits = 0
        for node_id in self.subject.matches(state):
            if self.holds_for(state, node_id):
                hits += 1
                if hits >= self.count:
                    break
        return hits

    def holds_for(self, state: State, node_id: int) -> bool:
        """Whether this one node satisfies the predicate (ignoring `count`)."""
        if self.kind == "STATE":
            return state.has_state(node_id, self.state)
        if self.kind == "HOLDS":
            return any(node_id in state.targets(state.char, hand) for hand in HOLDS)
        targets = set(self.target.matches(state))
        return any(t in targets for t in state.targets(node_id, self.kind))

    def satisfied(self, state: State) -> bool:
        return self.satisfied_count(state) >= self.count

    def __str__(self) -> str:
        suffix = f" x{self.count}" if self.count != 1 else ""
        if self.kind == "STATE":
            return f"{self.state}({self.subject}){suffix}"
        if self.kind == "HOLDS":
            return f"HOLDS({self.subject}){suffix}"
        return f"{self.kind}({self.subject}, {self.target}){suffix}"

    def to_record(self) -> dict:
        record = {"kind": self.kind, "subject": str(self.subject)}
        if self.target is not None:
            record["target"] = str(self.target)
        if self.state is not None:
            record["state"] = self.state
        if self.count != 1:
            record["count"] = self.count
        return record

    @classmethod
    def from_record(cls, record: dict) -> "Predicate":
        try:
            kind = record["kind"]
            subject = Ref.parse(record["subject"])
        except (KeyError, TypeError) as exc:
            raise GoalError(f"goal record needs 'kind' and 'subject': {record!r}") from exc
        if kind not in KINDS:
            raise GoalError(f"unknown goal kind {kind!r}")
        target = Ref.parse(record["target"]) if kind in RELATION_KINDS and "target" in record else None
        if kind in RELATION_KINDS and target is None:
            raise GoalError(f"{kind} goal needs a 'target'")
        state = record.get("state")
        if kind == "STATE" and state not in STATES:
            raise GoalError(f"unknown state {state!r}")
        count = record.get("count", 1)
        if type(count) is not int or count < 1:
            raise GoalError(f"count must be a positive integer, got {count!r}")
        return cls(kind, subject, target, state if kind == "STATE" else None, count)


_TEXT = re.compile(r"^\s*([A-Z_]+)\(\s*([^,()]+?)\s*(?:,\s*([^,()]+?)\s*)?\)\s*(?:x(\d+))?\s*$")


def parse_predicate(text: str) -> Predicate:
    """Parse `INSIDE(plate, dishwasher)`, `ON(plate.12, table) x2`, `HOLDS(cup)`, `OPEN(fridge)`."""
    match = _TEXT.match(text)
    if not match:
        raise GoalError(f"cannot parse goal predicate {text!r}")
    name, first, second, count = match.groups()
    count = int(count) if count else 1
    if second is not None:
        if name not in RELATION_KINDS:
            raise GoalError(f"{name} takes one argument: {text!r}")
        return Predicate(name, Ref.parse(first), Ref.parse(second), None, count)
    if name == "INSIDE":
        raise GoalError(f"INSIDE needs two arguments: {text!r}")
    if name == "HOLDS":
        return Predicate("HOLDS", Ref.parse(first), None, None, count)
    if name in STATES:
        return Predicate("STATE", Ref.parse(first), None, name, count)
    raise GoalError(f"unknown goal predicate {name!r}")


@dataclass(frozen=True)
class GoalStatus:
    satisfied: tuple   # per predicate: satisfied count
    required: tuple    # per predicate: count

    @property
    def success(self) -> bool:
        """SR's per-task indicator: every predicate satisfied in the final state."""
        return all(s >= r for s, r in zip(self.satisfied, self.required))

    @property
    def gcr(self) -> float:
        """Goal-condition recall: satisfied share of the count-weighted predicates."""
        total = sum(self.required)
        return sum(min(s, r) for s, r in zip(self.satisfied, self.required)) / total if total else 1.0

    def to_dict(self) -> dict:
        return {"success": self.success, "gcr": self.gcr, "satisfied": list(self.satisfied),
                "required": list(self.required)}


def goal_status(state: State, goal: list[Predicate]) -> GoalStatus:
    return GoalStatus(tuple(p.satisfied_count(state) for p in goal), tuple(p.count for p in goal))
