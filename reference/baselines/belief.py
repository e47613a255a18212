"""LLM-MCTS's world model (Zhao et al. 2023, Sec. 4: "the LLM provides a commonsense belief of the
world state ... we sample from the belief to obtain a world state for each simulation"): what the
agent remembers of what it has observed, the LLM's belief over where unseen things are, and
scene-graph documents of worlds sampled from that belief.

Everything here is built from the agent's own inputs: observation texts (the ``room:`` /
``holding:`` / ``close to:`` / ``see:`` / ``rooms:`` lines), the LLM's answers and the goal as the
agent read it. Nothing reads the true scene. A sampled world contains:
- the rooms (from the ``rooms:`` line) and every item the agent has seen, where it last saw it;
- for each class its goal reading names and it has not seen: one sampled placement from the LLM's
  belief (an object on or in a place of a class; a piece of furniture in a room the agent has not
  entered, as a node with a fresh id). Left out: places contradicted by what it saw (a surface or an
  open container it saw without the object), and the goal's own target for that object (an
  instruction to put the soap in the cabinet presupposes that it is not there yet).
Properties are what the observation shows (a thing that shows OPEN/CLOSED opens, one that shows
ON/OFF switches; what rests on or in something is grabbable), not the world's property tables.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass, field

from reference.parsing import lines_of

# Observation texts are read over ASCII too: `[0-9]` digits, space and tab white space (no Unicode table).
_REF = re.compile(r"([A-Za-z0-9_]+) \(([0-9]+)\)")
_ITEM = re.compile(r"^[ \t]*([A-Za-z0-9_]+) \(([0-9]+)\)(?: \[([A-Z_, ]+)\])?"
                   r"(?: (on|inside) ([A-Za-z0-9_]+) \(([0-9]+)\))?")
VIRTUAL_ID = 100000  # ids of things the agent only imagines (no real id is this large)
CHARACTER_ID = 99999  # the agent's own node in its belief worlds (it is not told its real id)


@dataclass
class Seen:
    cls: str
    states: tuple
    relation: str | None  # "ON" | "INSIDE" (on/inside `parent`) or None
    parent: int | None
    room: int


@dataclass
class Memory:
    """What the agent has observed so far: rooms, items with their last-seen placement, where it is."""

    rooms: dict[str, int] = field(default_factory=dict)
    items: dict[int, Seen] = field(default_factory=dict)
    visited: set = field(default_factory=set)
    room: int | None = None
    close: tuple = ()
    holding: tuple = ()  # (class, id)
    looked_in: set = field(default_factory=set)  # containers it has seen open (their content is known)

    def copy(self) -> "Memory":
        return Memory(dict(self.rooms), dict(self.items), set(self.visited), self.room, self.close, self.holding,
                      set(self.looked_in))

    def update(self, observation: str) -> None:
        see = []
        for line in lines_of(observation):
            key, _, rest = line.partition(": ")
            if key == "room":
                m = _REF.search(rest)
                self.room = int(m.group(2)) if m else None
                if self.room is not None:
                    self.visited.add(self.room)
            elif key == "rooms":
                self.rooms = {name: int(i) for name, i in _REF.findall(rest)}
            elif key == "holding":
                self.holding = () if rest == "nothing" else tuple((c, int(i)) for c, i in _REF.findall(rest))
            elif key == "close to":
                self.close = tuple(int(i) for _, i in _REF.findall(rest))
            elif key == "see":
                see = [m for part in rest.split("; ") if (m := _ITEM.match(part))]
        for _, ident in self.holding:
            self.items.pop(ident, None)
        for m in see:
            states = tuple(s.strip(" ") for s in (m.group(3) or "").split(",") if s.strip(" "))
            parent = int(m.group(6)) if m.group(6) else None
            relation = m.group(4).upper() if m.group(4) else None
            self.items[int(m.group(2))] = Seen(m.group(1), states, relation, parent, self.room)
            if "OPEN" in states:
                self.looked_in.add(int(m.group(2)))

    def text(self) -> str:
        """A summary of everything remembered, for the belief prompt."""
        lines = []
        for ident, item in sorted(self.items.items()):
            room = next((n for n, i in self.rooms.items() if i == item.room), "?")
            where = f" {item.relation.lower()} {self.items[item.parent].cls} ({item.parent})" \
                if item.parent in self.items else ""
            states = f" [{', '.join(item.states)}]" if item.states else ""
            lines.append(f"{item.cls} ({ident}){states}{where} in {room}")
        held = "; ".join(f"{c} ({i})" for c, i in self.holding) or "nothing"
        visited = ", ".join(n for n, i in sorted(self.rooms.items()) if i in self.visited) or "none"
        return "\n".join([f"rooms visited: {visited}", f"holding: {held}"] + lines)

    def classes(self) -> set:
        return {item.cls for item in self.items.values()} | {c for c, _ in self.holding}


@dataclass(frozen=True)
class Condition:
    """One goal condition as the agent read it: INSIDE / ON (object class, target class) or STATE."""

    relation: str
    obj: str | None
    target: str
    state: str | None = None


# LLM answers follow the ASCII grammar of docs/porting.md ("The grammar of LLM text"): lines at LF (one CR
# dropped), white space is space and tab, `\w` is [A-Za-z0-9_] and `\d` is [0-9] (re.ASCII).
_CONDITION = re.compile(r"^(INSIDE|ON)\([ \t]*(\w+)[ \t]*,[ \t]*(\w+)[ \t]*\)$"
                        r"|^STATE\([ \t]*(\w+)[ \t]*,[ \t]*(ON|OFF)[ \t]*\)$", re.ASCII)


def parse_conditions(text: str) -> list[Condition]:
    """``INSIDE(plate, dishwasher)`` / ``ON(mug, kitchen_table)`` / ``STATE(tv, ON)``, one per line."""
    out = []
    for line in lines_of(text):
        m = _CONDITION.match(line.strip(" \t"))
        if m and m.group(1):
            out.append(Condition(m.group(1), m.group(2), m.group(3)))
        elif m:
            out.append(Condition("STATE", None, m.group(4), m.group(5)))
    return out


_BELIEF = re.compile(r"^(\w+): (.*)$", re.ASCII)
_CHOICE = re.compile(r"^(inside|on|in) (\w+) (\d+(?:\.\d+)?)$", re.ASCII)


@dataclass
class Belief:
    """The LLM's belief: {class: [(relation INSIDE | ON | ROOM, place, weight), ...]} and what opens."""

    places: dict = field(default_factory=dict)
    opens: frozenset = frozenset()

    def get(self, cls: str, default=()):
        return self.places.get(cls, default)


def parse_belief(text: str) -> Belief:
    """``plate: inside kitchen_cabinet 50, on kitchen_table 15`` / ``dishwasher: in kitchen 1`` /
    ``opens: dishwasher, fridge`` -> `Belief`."""
    out: dict[str, list] = {}
    opens: set = set()
    for line in lines_of(text):
        m = _BELIEF.match(line.strip(" \t"))
        if not m:
            continue
        if m.group(1) == "opens":
            opens |= {w.strip(" \t") for w in m.group(2).split(",") if w.strip(" \t")}
            continue
        for part in m.group(2).split(","):
            c = _CHOICE.match(part.strip(" \t"))
            if c and float(c.group(3)) > 0:
                relation = {"inside": "INSIDE", "on": "ON", "in": "ROOM"}[c.group(1)]
                out.setdefault(m.group(1), []).append((relation, c.group(2), float(c.group(3))))
    return Belief(out, frozenset(opens))


def _node(ident: int, cls: str, properties: list, states: list) -> dict:
    category = "Props" if "GRABBABLE" in properties else "Furniture"
    return {"id": ident, "class_name": cls, "category": category, "properties": properties, "states": states}


def _properties(item: Seen, is_object: bool) -> list:
    if is_object:
        return ["GRABBABLE", "MOVABLE"]
    props = ["SURFACES", "CONTAINERS"]
    if {"OPEN", "CLOSED"} & set(item.states):
        props.append("CAN_OPEN")
    if {"ON", "OFF"} & set(item.states):
        props.append("HAS_SWITCH")
    return props


def known_world(memory: Memory) -> dict:
    """The scene document of what the agent has observed, nothing imagined (its stopping test)."""
    return sample_world(memory, Belief(), [], random.Random(0))


def sample_world(memory: Memory, belief: Belief, conditions: list[Condition], rng: random.Random) -> dict:
    """One scene-graph document sampled from the agent's memory and the LLM's belief."""
    rooms = {i: name for name, i in memory.rooms.items()}
    objects = {c.obj for c in conditions if c.obj} | {item.cls for item in memory.items.values() if item.parent}
    objects |= {c for c, _ in memory.holding}
    nodes = [{"id": CHARACTER_ID, "class_name": "character", "category": "Characters", "properties": [],
              "states": []}]
    edges = []
    for ident, name in sorted(rooms.items()):
        nodes.append({"id": ident, "class_name": name, "category": "Rooms", "properties": [], "states": []})
    for ident, item in sorted(memory.items.items()):
        nodes.append(_node(ident, item.cls, _properties(item, item.cls in objects), list(item.states)))
        if item.room in rooms:
            edges.append((ident, "INSIDE", item.room))
        if item.parent in memory.items:
            edges.append((ident, item.relation, item.parent))
    here = memory.room if memory.room in rooms else next(iter(sorted(rooms)), None)
    if here is not None:
        edges.append((CHARACTER_ID, "INSIDE", here))
    for cls, ident in memory.holding:
        nodes.append(_node(ident, cls, ["GRABBABLE", "MOVABLE"], []))
        edges.append((CHARACTER_ID, "HOLDS_RH" if not any(e[1] == "HOLDS_RH" for e in edges) else "HOLDS_LH", ident))
        if here is not None:
            edges.append((ident, "INSIDE", here))
    for ident in memory.close:
        if ident in memory.items:
            edges += [(CHARACTER_ID, "CLOSE", ident), (ident, "CLOSE", CHARACTER_ID)]
    known = memory.classes()
    unseen_rooms = sorted(i for i in rooms if i not in memory.visited)
    next_id = [VIRTUAL_ID]
    imagined: dict[str, int] = {}

    def hiding(i: int) -> bool:
        """A seen place that could still hide something: closed and never seen open."""
        return "CLOSED" in memory.items[i].states and i not in memory.looked_in

    def furniture(cls: str, to_hide: bool = False) -> int | None:
        """A node of furniture class ``cls``: a seen one (that could hide an object, if ``to_hide``),
        one imagined already, or a new one in an unseen room."""
        seen = sorted(i for i, item in memory.items.items() if item.cls == cls)
        if seen:
            usable = [i for i in seen if hiding(i)] if to_hide else seen
            return rng.choice(usable) if usable else None
        if cls in imagined:
            return imagined[cls]
        choices = [(p, w) for rel, p, w in belief.get(cls, []) if rel == "ROOM" and memory.rooms.get(p) in unseen_rooms]
        if not choices:
            return None
        room = memory.rooms[rng.choices([p for p, _ in choices], weights=[w for _, w in choices])[0]]
        ident = imagined[cls] = next_id[0]
        next_id[0] += 1
        opens = cls in belief.opens
        props = ["SURFACES", "CONTAINERS"] + (["CAN_OPEN"] if opens else []) + \
            (["HAS_SWITCH"] if any(c.relation == "STATE" and c.target == cls for c in conditions) else [])
        states = (["CLOSED"] if opens else []) + (["OFF"] if "HAS_SWITCH" in props else [])
        nodes.append(_node(ident, cls, props, states))
        edges.append((ident, "INSIDE", room))
        return ident

    for c in conditions:
        if c.target not in known:
            furniture(c.target)
    for c in conditions:
        if not c.obj or c.obj in known:
            continue
        places = []
        for relation, place, weight in belief.get(c.obj, []):
            if relation == "ROOM" or (relation == c.relation and place == c.target):
                continue  # an instruction to put it there presupposes that it is not there yet
            seen = [i for i, item in memory.items.items() if item.cls == place]
            if seen and not any(hiding(i) for i in seen):
                continue  # every such place it has seen, and looked at: the object is not there
            places.append((relation, place, weight))
        if not places:
            continue
        relation, place, _ = places[rng.choices(range(len(places)), weights=[w for *_, w in places])[0]]
        where = furniture(place, to_hide=True)
        if where is None:
            continue
        ident = next_id[0]
        next_id[0] += 1
        nodes.append(_node(ident, c.obj, ["GRABBABLE", "MOVABLE"], []))
        room = next((t for f, r, t in edges if f == where and r == "INSIDE" and t in rooms), None)
        edges += [(ident, relation, where)] + ([(ident, "INSIDE", room)] if room is not None else [])
        known = known | {c.obj}
    return {"nodes": nodes, "edges": [{"from_id": f, "relation_type": r, "to_id": t} for f, r, t in edges]}
