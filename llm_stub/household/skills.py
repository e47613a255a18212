"""The scripted household LLM's skill model: the next actions it would propose for a subtask.

Given a subtask, the parsed observation and the history, `next_actions` ranks the
script lines a sensible model would write next (best first); `remaining_steps`
is its estimate of how many actions are still needed after one of them. Both
read only the prompt's observation: a model that has not looked into a closed
cabinet does not know what is inside.
"""

from __future__ import annotations

from llm_stub.household.knowledge import OPENABLE, location_prior, put_verb, rooms_of
from llm_stub.household.text import Item, Observation


def line(verb: str, *items: tuple[str, int]) -> str:
    return " ".join([f"[{verb}]"] + [f"<{cls}> ({i})" for cls, i in items])


def _room_walks(obs: Observation, wanted_rooms: tuple[str, ...], history: list[str]) -> list[str]:
    """Walks to the rooms where something usually is, then to rooms not yet visited."""
    here = obs.room[0] if obs.room else None
    ordered = [r for r in wanted_rooms if r in obs.rooms and r != here]
    visited = {h.split("<")[1].split(">")[0] for h in history if h.startswith("[Walk]") and "<" in h}
    ordered += [r for r in sorted(obs.rooms) if r != here and r not in ordered and r not in visited]
    return [line("Walk", (r, obs.rooms[r])) for r in ordered]


def _approach(obs: Observation, item: Item, act: str) -> str:
    return act if item.id in obs.close else line("Walk", (item.cls, item.id))


def acquire(obs: Observation, obj: str, hint: str | None, history: list[str]) -> list[str]:
    """Acquire(obj[, loc]): grab it if seen; else open or visit the likely places, the hint first."""
    if len(obs.holding) >= 2:
        return []
    seen = obs.of_class(obj)
    if seen:
        item = seen[0]
        return [_approach(obs, item, line("Grab", (item.cls, item.id)))] + [
            line("Walk", (other.cls, other.id)) for other in seen[1:]]
    places = ([hint] if hint else []) + [p for p, _ in location_prior(obj) if p != hint]
    proposals = []
    for place in places:
        for container in obs.of_class(place):
            if place in OPENABLE and "CLOSED" in container.states:
                proposals.append(_approach(obs, container, line("Open", (container.cls, container.id))))
    rooms = tuple(r for place in places for r in rooms_of(place))
    proposals += _room_walks(obs, rooms, history)
    return _unique(proposals)


def place(obs: Observation, obj: str, target: str, history: list[str]) -> list[str]:
    """Place(obj, target): go to the target, open it if it is closed, put the object in or on it."""
    held = obs.held_id(obj)
    if held is None:
        return acquire(obs, obj, None, history)  # a model asked to place what it lacks fetches it first
    proposals = []
    for item in obs.of_class(target):
        if item.id not in obs.close:
            proposals.append(line("Walk", (item.cls, item.id)))
        elif target in OPENABLE and "CLOSED" in item.states:
            proposals.append(line("Open", (item.cls, item.id)))
        else:
            proposals.append(line(put_verb(target), (obj, held), (item.cls, item.id)))
    proposals += _room_walks(obs, rooms_of(target), history)
    return _unique(proposals)


def operate(obs: Observation, verb: str, target: str, history: list[str]) -> list[str]:
    """Open / Close / SwitchOn / SwitchOff(target): go there, then act."""
    proposals = [_approach(obs, item, line(verb, (item.cls, item.id))) for item in obs.of_class(target)]
    return _unique(proposals + _room_walks(obs, rooms_of(target), history))


def navigate(obs: Observation, place_name: str, history: list[str]) -> list[str]:
    if place_name in obs.rooms:
        return [line("Walk", (place_name, obs.rooms[place_name]))]
    proposals = [line("Walk", (item.cls, item.id)) for item in obs.of_class(place_name)]
    return _unique(proposals + _room_walks(obs, rooms_of(place_name), history))


def next_actions(kind: str, args: list[str], obs: Observation, history: list[str]) -> list[str]:
    """The ranked next actions for a subtask (empty when it has no idea)."""
    if kind == "Acquire" and args:
        return acquire(obs, args[0], args[1] if len(args) > 1 else None, history)
    if kind == "Place" and len(args) == 2:
        return place(obs, args[0], args[1], history)
    if kind in ("Open", "Close", "SwitchOn", "SwitchOff") and args:
        return operate(obs, kind, args[0], history)
    if kind == "Navigate" and args:
        return navigate(obs, args[0], history)
    return []


def goal_step(clauses: list[dict], obs: Observation, history: list[str]) -> tuple[str, list[str], int] | None:
    """For a whole goal (no subtask): the subtask it is working on now, as (kind, args, clauses left after it).

    A clause counts as done once the history shows the put or the switch that achieves it.
    """
    pending = []
    for clause in clauses:
        if clause["relation"] is None:
            continue
        target = clause["target"]
        if clause["relation"] == "STATE":
            done = any(h.startswith("[SwitchOn]") and f"<{target}>" in h for h in history)
            step = ("SwitchOn", [target])
        else:
            obj = clause["object"]
            done = any(h.startswith(("[PutIn]", "[PutBack]")) and f"<{obj}>" in h and f"<{target}>" in h
                       for h in history)
            step = ("Place", [obj, target]) if obs.holds(obj) else ("Acquire", [obj])
        if not done:
            pending.append(step)
    if not pending:
        return None
    kind, args = pending[0]
    return kind, args, len(pending) - 1


def remaining_steps(kind: str, args: list[str], obs: Observation, action: str) -> int:
    """How many actions the model thinks are still needed after ``action`` (an optimistic count)."""
    verb = action.split("]")[0].lstrip("[")
    target_cls = action.split("<")[1].split(">")[0] if "<" in action else ""
    if kind == "Navigate" or kind in ("Open", "Close", "SwitchOn", "SwitchOff"):
        return 0 if verb == kind or (kind == "Navigate" and verb == "Walk") else 1
    if kind == "Acquire":
        if verb == "Grab":
            return 0
        if verb == "Open":
            return 1
        if verb == "Walk":
            return 1 if args and target_cls == args[0] else 3 if target_cls in {r for r in obs.rooms} else 2
    if kind == "Place":
        if verb in ("PutIn", "PutBack"):
            return 0
        needs_open = len(args) == 2 and args[1] in OPENABLE
        if verb == "Open":
            return 1
        if verb == "Walk":
            if target_cls in obs.rooms:
                return 3 if needs_open else 2
            return 2 if needs_open else 1
        if verb == "Grab":
            return 3
    return 3


def _unique(items: list[str]) -> list[str]:
    out: list[str] = []
    for item in items:
        if item not in out:
            out.append(item)
    return out
