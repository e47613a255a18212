"""The oracle expert: regression planning with handcrafted heuristics under global observation
(TTA* Sec. IV-A, after Watch-And-Help / LLM-MCTS [28]).

For each unsatisfied goal predicate the oracle regresses to the preconditions of the action
that achieves it, down to what already holds: PutIn(a, b) needs a held and b close and open;
holding a needs a close and not inside a closed container; each closed container on a's INSIDE
chain needs opening, from the outside in; being close needs a Walk (a Walk to the room first
when the room changes, as Watch-And-Help's heuristic does). It reads the true state (global
observation), executes every action in the world and checks it succeeded, and labels each action
with the high-level subtask it serves, which yields D_expert's per-subtask segmentation.

Heuristic choices (explicit tie breaks): goals are taken placement goals first, then HOLDS, then
state goals (switching an appliance on before filling it would make it unopenable); among
candidate objects the nearest is taken (already held, then in the character's room, then lowest
id); among targets, one in the subject's room first, then lowest id.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .errors import HouseholdError
from .execute import attempt
from .goals import Predicate, goal_status
from .scene import State
from .subtasks import parse_subtask, subtask_done

_ORDER = {"INSIDE": 0, "ON": 0, "HOLDS": 1, "STATE": 2}
_STATE_ACTION = {"OPEN": ("Open", "Open"), "CLOSED": ("Close", "Close"), "ON": ("SwitchOn", "SwitchOn"),
                 "OFF": ("SwitchOff", "SwitchOff")}


class OracleError(HouseholdError):
    """The oracle could not solve a task (a bug in it or an unsolvable task)."""


@dataclass
class Trajectory:
    actions: list = field(default_factory=list)        # script lines
    states: list = field(default_factory=list)         # state after each action
    segments: list = field(default_factory=list)       # [subtask text, start, end) over actions


class _Planner:
    def __init__(self, state: State):
        self.state = state
        self.trajectory = Trajectory()
        self._open_segment = None

    # -- bookkeeping -----------------------------------------------------------------------------
    def begin(self, subtask: str) -> None:
        self._open_segment = [subtask, len(self.trajectory.actions)]

    def end(self) -> None:
        subtask, start = self._open_segment
        end = len(self.trajectory.actions)
        if end > start:
            if not subtask_done(self.state, parse_subtask(subtask)):
                raise OracleError(f"{subtask} not done after its actions")
            self.trajectory.segments.append([subtask, start, end])
        self._open_segment = None

    def do(self, action: str, node: int, other: int | None = None) -> None:
        line = f"[{action}] <{self.state.node(node).class_name}> ({node})"
        if other is not None:
            line += f" <{self.state.node(other).class_name}> ({other})"
        ok, new_state, reason = attempt(self.state, line)
        if not ok:
            raise OracleError(f"{line} failed: {reason}")
        self.state = new_state
        self.trajectory.actions.append(line)
        self.trajectory.states.append(new_state)

    def name(self, node: int) -> str:
        return self.state.node(node).class_name

    # -- regression steps ------------------------------------------------------------------------
    def navigate_to_room_of(self, node: int) -> None:
        """Navigate(room): walk to the room first when the target is in another room."""
        room = self.state.room_of(node)
        if room is not None and room != self.state.room_of(self.state.char):
            self.begin(f"Navigate({self.name(room)})")
            self.do("Walk", room)
            self.end()

    def get_close(self, node: int) -> None:
        if not self.state.is_close(node):
            self.do("Walk", node)

    def support_of(self, obj: int):
        """Where an object lies: the non-room node it is ON or INSIDE (lowest id), else its room."""
        nodes = self.state.graph.nodes
        for relation in ("ON", "INSIDE"):
            found = sorted(n for n in self.state.targets(obj, relation) if not nodes[n].is_room)
            if found:
                return found[0]
        return self.state.room_of(obj)

    def closed_containers(self, obj: int) -> list[int]:
        """Closed containers on the object's INSIDE chain, outermost first."""
        chain, current, nodes = [], obj, self.state.graph.nodes
        while True:
            containers = sorted(n for n in self.state.targets(current, "INSIDE") if not nodes[n].is_room)
            if not containers:
                break
            current = containers[0]
            chain.append(current)
        return [c for c in reversed(chain) if self.state.has_state(c, "CLOSED")]

    def acquire(self, obj: int) -> None:
        """Regress HOLDS(obj): open what encloses it, get close, grab (subtask Acquire(obj, loc))."""
        if obj in self.state.held():
            return
        if len(self.state.held()) == 2:
            raise OracleError("both hands full")
        self.navigate_to_room_of(obj)
        support = self.support_of(obj)
        self.begin(f"Acquire({self.name(obj)}, {self.name(support)})" if support is not None
                   else f"Acquire({self.name(obj)})")
        for container in self.closed_containers(obj):
            self.get_close(container)
            self.do("Open", container)
        self.get_close(obj)
        self.do("Grab", obj)
        self.end()

    def place(self, obj: int, target: int, relation: str) -> None:
        """Regress INSIDE/ON(obj, target): hold it, reach the target, open it, put (Place(obj, target))."""
        self.acquire(obj)
        self.navigate_to_room_of(target)
        self.begin(f"Place({self.name(obj)}, {self.name(target)})")
        self.get_close(target)
        if relation == "INSIDE" and "CAN_OPEN" in self.state.node(target).properties \
                and not self.state.has_state(target, "OPEN"):
            self.do("Open", target)
        self.do("PutIn" if relation == "INSIDE" else "PutBack", obj, target)
        self.end()

    def set_state(self, node: int, wanted: str) -> None:
        action, subtask = _STATE_ACTION[wanted]
        self.navigate_to_room_of(node)
        self.begin(f"{subtask}({self.name(node)})")
        self.get_close(node)
        self.do(action, node)
        self.end()

    # -- choosing instances ----------------------------------------------------------------------
    def nearest(self, candidates) -> int:
        held = set(self.state.held())
        room = self.state.room_of(self.state.char)
        return min(candidates, key=lambda n: (n not in held, self.state.room_of(n) != room, n))

    def achieve(self, predicate: Predicate) -> None:
        for _ in range(predicate.count):
            if predicate.satisfied(self.state):
                return
            subjects = [n for n in predicate.subject.matches(self.state) if not predicate.holds_for(self.state, n)]
            if not subjects:
                raise OracleError(f"no object for {predicate}")
            obj = self.nearest(subjects)
            if predicate.kind == "HOLDS":
                self.acquire(obj)
            elif predicate.kind == "STATE":
                if predicate.state not in _STATE_ACTION:
                    raise OracleError(f"no action achieves {predicate}")
                self.set_state(obj, predicate.state)
            else:
                targets = [t for t in predicate.target.matches(self.state) if t != obj]
                if not targets:
                    raise OracleError(f"no target for {predicate}")
                room = self.state.room_of(obj)
                target = min(targets, key=lambda t: (self.state.room_of(t) != room, t))
                self.place(obj, target, predicate.kind)


def solve(state: State, goal: list[Predicate]) -> Trajectory:
    """Plan and execute the oracle's actions for `goal` from `state`; raises OracleError if the
    goal is not reached (every generated task must be solved)."""
    planner = _Planner(state)
    ordered = sorted(range(len(goal)), key=lambda i: (_ORDER[goal[i].kind], i))
    for i in ordered:
        planner.achieve(goal[i])
    status = goal_status(planner.state, goal)
    if not status.success:
        raise OracleError(f"goal not reached: {status.to_dict()}")
    return planner.trajectory
