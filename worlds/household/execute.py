"""Executing script lines: the dispatch from action name to its precondition/effect function, and
script replay with VirtualHome's stop-at-first-failure rule (`ScriptExecutor.execute`).
"""

from __future__ import annotations

from . import actions_body as body
from . import actions_core as core
from .errors import Failure, ScriptError
from .scene import State
from .script import ScriptLine, parse_line, script_lines

# action name -> function(state, *node ids) -> State | Failure   (VirtualHome `_action_executors`)
DISPATCH = {
    "Walk": core.walk, "Run": core.walk, "Find": core.find, "Grab": core.grab,
    "Open": lambda s, o: core.open_or_close(s, o, closing=False),
    "Close": lambda s, o: core.open_or_close(s, o, closing=True),
    "PutBack": lambda s, o, d: core.put(s, o, d, "ON"),
    "PutIn": lambda s, o, d: core.put(s, o, d, "INSIDE"),
    "PutObjBack": core.put_obj_back,
    "SwitchOn": lambda s, o: core.switch(s, o, on=True),
    "SwitchOff": lambda s, o: core.switch(s, o, on=False),
    "Drop": core.drop, "Release": core.drop,
    "Sit": lambda s, o: body.sit_or_lie(s, o, lying=False),
    "Lie": lambda s, o: body.sit_or_lie(s, o, lying=True),
    "StandUp": body.stand_up, "TurnTo": body.turn_to,
    "LookAt": body.look_at, "PointAt": body.look_at, "Watch": body.watch,
    "Drink": body.drink, "Read": body.read, "Eat": body.eat, "Cut": body.cut, "Pour": body.pour,
    "Type": body.type_on, "Touch": body.touch,
    "Wipe": lambda s, o: body.clean(s, o, needs_tool=True),
    "Wash": lambda s, o: body.clean(s, o, needs_tool=False),
    "Rinse": lambda s, o: body.clean(s, o, needs_tool=False),
    "Scrub": lambda s, o: body.clean(s, o, needs_tool=False),
    "Squeeze": body.squeeze,
    "PlugIn": lambda s, o: body.plug(s, o, plug_in=True),
    "PlugOut": lambda s, o: body.plug(s, o, plug_in=False),
    "PutOn": body.put_on, "PutOff": body.put_off,
    "Push": lambda s, o: body.move(s, o, "Push"), "Pull": lambda s, o: body.move(s, o, "Pull"),
    "Move": lambda s, o: body.move(s, o, "Move"),
    "Greet": body.greet, "Sleep": body.rest, "WakeUp": body.rest,
}


def apply(state: State, line: ScriptLine):
    """Execute one parsed line: the successor State, or a Failure (and `state` is unchanged)."""
    ids = line.ids
    node_ids = state.graph.node_ids
    for node_id in ids:
        if node_id not in node_ids:
            name = line.args[ids.index(node_id)][0]
            return Failure("unknown-object", f"no node <{name}> ({node_id}) in the scene")
    return DISPATCH[line.action](state, *ids)


def attempt(state: State, action) -> tuple[bool, State, Failure | None]:
    """One action given as a script line (text) or a ScriptLine: (ok, new state, reason), the
    reason a typed `Failure` (a str "code: message" with `.code`). Malformed text is a failure with
    code bad-syntax / unknown-action / wrong-arity; on any failure the state returned is `state`."""
    if isinstance(action, str):
        try:
            action = parse_line(action)
        except ScriptError as exc:
            return False, state, Failure(exc.code, str(exc).split(": ", 1)[1])
    if not isinstance(action, ScriptLine):
        return False, state, Failure("bad-syntax", f"not a script line: {action!r}")
    result = apply(state, action)
    if isinstance(result, Failure):
        return False, state, result
    return True, result, None


class Step:
    """One replayed line: `line` (its text), `ok`, and `reason` (the `Failure`, None when ok).
    The text is rendered from the parsed `script_line` when first read: a replay whose caller
    wants only verdicts, as a search does, never renders it."""

    __slots__ = ("script_line", "ok", "reason", "_text")

    def __init__(self, script_line: ScriptLine, ok: bool, reason: Failure | None):
        self.script_line = script_line
        self.ok = ok
        self.reason = reason
        self._text = None

    @property
    def line(self) -> str:
        if self._text is None:
            self._text = str(self.script_line)
        return self._text

    def _fields(self) -> tuple:
        return (self.line, self.ok, self.reason)

    def __eq__(self, other) -> bool:
        return self._fields() == other._fields() if isinstance(other, Step) else NotImplemented

    def __hash__(self) -> int:
        return hash(self._fields())

    def __repr__(self) -> str:
        return f"Step(line={self.line!r}, ok={self.ok!r}, reason={self.reason!r})"


def run_lines(state: State, lines: list[ScriptLine], keep_going: bool = False) -> tuple[list[Step], State]:
    """Replay parsed lines. Stops at the first failing line as VirtualHome does, unless `keep_going`
    (a failed line changes nothing and the next one runs on the same state)."""
    steps = []
    for line in lines:
        result = apply(state, line)
        if isinstance(result, Failure):
            steps.append(Step(line, False, result))
            if not keep_going:
                break
        else:
            steps.append(Step(line, True, None))
            state = result
    return steps, state


def run_script_text(state: State, text: str, keep_going: bool = False) -> tuple[list[Step], State]:
    """Parse a whole script (raising ScriptError on the first malformed line), then replay it."""
    lines = [parse_line(line, number) for number, line in script_lines(text)]
    return run_lines(state, lines, keep_going)
