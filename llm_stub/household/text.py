"""Reading a household prompt the way a language model would: its labelled sections and the observation text.

The scripted household LLM gets nothing but the request; this module turns the
text of the prompt (`reference.prompts`) and the world's compact observation
(``room: ...`` / ``holding: ...`` / ``close to: ...`` / ``see: ...`` /
``rooms: ...``) into plain data. Anything it cannot read is simply absent, as
it would be for a model that skims past it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache

_ITEM = re.compile(r"^\s*([A-Za-z0-9_]+) \((\d+)\)(?: \[([A-Z_, ]+)\])?(?: (on|inside) ([A-Za-z0-9_]+) \((\d+)\))?")
_REF = re.compile(r"([A-Za-z0-9_]+) \((\d+)\)")
_SECTION = re.compile(r"^(Goal|Subtask|Style|Next action): (.*)$", re.MULTILINE)


@dataclass(frozen=True)
class Item:
    cls: str
    id: int
    states: frozenset
    relation: str | None = None  # "on" | "inside": where it rests, if shown
    parent: int | None = None


@dataclass
class Observation:
    room: tuple[str, int] | None = None
    rooms: dict[str, int] = field(default_factory=dict)
    holding: list[tuple[str, int]] = field(default_factory=list)
    close: set[int] = field(default_factory=set)
    visible: dict[int, Item] = field(default_factory=dict)

    def of_class(self, cls: str) -> list[Item]:
        return [item for _, item in sorted(self.visible.items()) if item.cls == cls]

    def holds(self, cls: str) -> bool:
        return any(c == cls for c, _ in self.holding)

    def held_id(self, cls: str) -> int | None:
        return next((i for c, i in self.holding if c == cls), None)


# A request's n samples, and the future requests of one expansion, read the same texts: each reading
# below is computed once per text (bounded caches) and handed out as a fresh object callers may change.
_READINGS = 1024


def sections(text: str) -> dict[str, str]:
    """The one-line sections (``Goal:``, ``Subtask:``, ``Style:``, ``Next action:``) of a prompt."""
    return dict(_sections(text))


@lru_cache(maxsize=_READINGS)
def _sections(text: str) -> dict[str, str]:
    return {m.group(1): m.group(2).strip() for m in _SECTION.finditer(text)}


@lru_cache(maxsize=_READINGS)
def block(text: str, label: str) -> str:
    """A multi-line section: the lines after ``label:`` up to the next ``Label:`` line."""
    lines = text.splitlines()
    out, inside = [], False
    for line in lines:
        if line.startswith(label + ":"):
            inside = True
            continue
        if inside and re.match(r"^[A-Z][A-Za-z ]*:( |$)", line) and not line.startswith(("room:", "rooms:")):
            break
        if inside:
            out.append(line)
    return "\n".join(out).strip()


def history(text: str) -> list[str]:
    """The script lines of ``Actions so far:`` (the instruction after the block is not one of them)."""
    return list(_history(text))


@lru_cache(maxsize=_READINGS)
def _history(text: str) -> tuple[str, ...]:
    return tuple(line.strip() for line in block(text, "Actions so far").splitlines() if line.strip().startswith("["))


def observation(text: str) -> Observation:
    """Parse the compact observation text (also accepts it embedded in a whole prompt)."""
    read = _observation(text)
    return Observation(read.room, dict(read.rooms), list(read.holding), set(read.close), dict(read.visible))


@lru_cache(maxsize=_READINGS)
def _observation(text: str) -> Observation:
    obs = Observation()
    for line in text.splitlines():
        key, _, rest = line.partition(": ")
        if key == "room":
            m = _REF.search(rest)
            obs.room = (m.group(1), int(m.group(2))) if m else None
        elif key == "rooms":
            obs.rooms = {name: int(i) for name, i in _REF.findall(rest)}
        elif key == "holding":
            obs.holding = [] if rest == "nothing" else [(name, int(i)) for name, i in _REF.findall(rest)]
        elif key == "close to":
            obs.close = {int(i) for _, i in _REF.findall(rest)}
        elif key == "see":
            for part in rest.split("; "):
                m = _ITEM.match(part)
                if not m:
                    continue
                states = frozenset(s.strip() for s in (m.group(3) or "").split(",") if s.strip())
                parent = int(m.group(6)) if m.group(6) else None
                obs.visible[int(m.group(2))] = Item(m.group(1), int(m.group(2)), states, m.group(4), parent)
    return obs


def subtask_parts(subtask: str) -> tuple[str, list[str]]:
    """``Acquire(plate, kitchen_cabinet)`` -> ("Acquire", ["plate", "kitchen_cabinet"]); class.id refs keep the class."""
    name, _, rest = subtask.partition("(")
    args = [a.strip().split(".")[0] for a in rest.rstrip(")").split(",") if a.strip()]
    return name.strip(), args
