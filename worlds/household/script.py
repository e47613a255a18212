"""VirtualHome script lines: `[PutIn] <plate> (12) <dishwasher> (7)`.

Grammar as VirtualHome's `scripts.parse_script_line`: the action must match `^\\[(\\w+)\\]` and
each argument `<(.+?)>\\s*\\((.+?)\\)`. The instance is a node id; the program files of
virtualhome-eval write `(1.229)` for node 229 (`eval_utils.reformat_actions` keeps the part after
the last dot), which we accept too. Action names are case-insensitive (`[WALK]`, `[Walk]`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .errors import ScriptError
from .vocabulary import ACTION_ARITY, ACTION_BY_UPPER

_ACTION = re.compile(r"^\[(\w+)\]")
_ARGUMENT = re.compile(r"<(.+?)>\s*\((.+?)\)")
_INSTANCE = re.compile(r"^(?:\d+\.)?(\d+)$")


@dataclass(frozen=True, slots=True)
class ScriptLine:
    """One parsed action: canonical action name and (class_name, node id) arguments."""

    action: str
    args: tuple  # ((class_name, node_id), ...)
    ids: tuple = field(init=False, repr=False, compare=False)  # the node ids alone (a search reads them per try)

    def __post_init__(self) -> None:
        object.__setattr__(self, "ids", tuple(node for _, node in self.args))

    def __str__(self) -> str:
        return f"[{self.action}]" + "".join(f" <{name}> ({node})" for name, node in self.args)


def parse_line(text: str, line: int = 1) -> ScriptLine:
    """Parse one script line; raises `ScriptError` (codes bad-syntax, unknown-action, wrong-arity)."""
    if not isinstance(text, str):
        raise ScriptError(line, "bad-syntax", "script line must be a string")
    stripped = text.strip()
    match = _ACTION.match(stripped)
    if not match:
        raise ScriptError(line, "bad-syntax", f"expected '[Action] <name> (id)', got {stripped!r}")
    action = ACTION_BY_UPPER.get(match.group(1).upper())
    if action is None:
        raise ScriptError(line, "unknown-action", f"unknown action {match.group(1)!r}")
    rest = stripped[match.end():]
    args = []
    position = 0
    for arg in _ARGUMENT.finditer(rest):
        if rest[position:arg.start()].strip():
            raise ScriptError(line, "bad-syntax", f"unexpected text {rest[position:arg.start()].strip()!r}")
        position = arg.end()
        instance = _INSTANCE.match(arg.group(2).strip())
        if not instance:
            raise ScriptError(line, "bad-syntax", f"instance {arg.group(2)!r} is not a node id")
        args.append((arg.group(1).strip().lower().replace(" ", "_"), int(instance.group(1))))
    if rest[position:].strip():
        raise ScriptError(line, "bad-syntax", f"unexpected text {rest[position:].strip()!r}")
    if len(args) != ACTION_ARITY[action]:
        raise ScriptError(line, "wrong-arity",
                          f"[{action}] takes {ACTION_ARITY[action]} argument(s), got {len(args)}")
    return ScriptLine(action, tuple(args))


def script_lines(text: str) -> list[tuple[int, str]]:
    """The action lines of a script file with their 1-based line numbers. As VirtualHome's
    `read_script`, lines without '[' (titles, descriptions) and '#' comments are skipped."""
    out = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if line and "[" in line and not line.startswith("#"):
            out.append((number, line))
    return out


def parse_script(text: str) -> list[ScriptLine]:
    """Parse a whole script; the first malformed line raises `ScriptError` naming its line number."""
    return [parse_line(line, number) for number, line in script_lines(text)]
