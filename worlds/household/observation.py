"""What an agent sees: a partial observation of the character's room (TTA* Sec. III: the agent
plans from `obs(s)`; C_state compares observation texts), and the global view the oracle uses.

Partial observation, as VirtualHome's partially observable graph for an agent: the room the
character is in, every object in that room that is not hidden inside a closed container (what is
inside an open container is visible), and what the character holds. Each visible object is
listed with its states and its ON/INSIDE placement; the text form is compact for prompts.
"""

from __future__ import annotations

from .scene import State

_PLACEMENT = ("ON", "INSIDE")
_SHOWN_STATES = ("OPEN", "CLOSED", "ON", "OFF", "DIRTY", "PLUGGED_OUT", "SITTING", "LYING")


def _visible_in_room(state: State, room: int) -> list[int]:
    """Nodes whose room is `room` and that no closed non-room container hides, sorted by id."""
    nodes = state.graph.nodes
    visible = []
    for node_id in sorted(state.sources(room, "INSIDE")):
        if node_id == state.char or nodes[node_id].category == "Characters":
            continue
        if not _hidden(state, node_id):
            visible.append(node_id)
    return visible


def _hidden(state: State, node_id: int) -> bool:
    nodes = state.graph.nodes
    seen = set()
    frontier = [node_id]
    while frontier:
        current = frontier.pop()
        for container in state.targets(current, "INSIDE"):
            if nodes[container].is_room or container in seen:
                continue
            if state.has_state(container, "CLOSED"):
                return True
            seen.add(container)
            frontier.append(container)
    return False


def _describe(state: State, node_id: int) -> dict:
    nodes = state.graph.nodes
    placed = []
    for relation in _PLACEMENT:
        for other in state.targets(node_id, relation):
            if not nodes[other].is_room:
                placed.append([relation, other])
    return {
        "id": node_id,
        "class_name": nodes[node_id].class_name,
        "states": [s for s in state.states_of(node_id) if s in _SHOWN_STATES],
        "placement": sorted(placed),
    }


def observe_partial(state: State) -> dict:
    """The agent's observation as plain data (JSON-ready, deterministic order)."""
    room = state.room_of(state.char)
    held = list(state.held())
    visible = _visible_in_room(state, room) if room is not None else []
    visible_set = set(visible)
    return {
        "room": None if room is None else {"id": room, "class_name": state.node(room).class_name},
        "holding": [_describe(state, h) for h in held],
        "close": sorted(n for n in state.targets(state.char, "CLOSE") if n in visible_set),
        "visible": [_describe(state, n) for n in visible if n not in held],
    }


def observe_global(state: State) -> dict:
    """Every room with its visible and hidden content (the oracle's global observation)."""
    rooms = []
    for room in sorted(state.graph.rooms):
        content = sorted(n for n in state.sources(room, "INSIDE") if n != state.char)
        rooms.append({"id": room, "class_name": state.node(room).class_name,
                      "objects": [_describe(state, n) for n in content]})
    return {"character_room": state.room_of(state.char), "holding": list(state.held()), "rooms": rooms}


def _label(obs_item: dict, names: dict) -> str:
    text = f"{obs_item['class_name']} ({obs_item['id']})"
    if obs_item["states"]:
        text += " [" + ", ".join(obs_item["states"]) + "]"
    where = [f"{rel.lower()} {names.get(other, other)} ({other})" for rel, other in obs_item["placement"]]
    if where:
        text += " " + ", ".join(where)
    return text


def render_text(observation: dict) -> str:
    """The compact prompt text of a partial observation, e.g.
    `room: kitchen (1)` / `holding: plate (12)` / `see: fridge (7) [CLOSED]; apple (9) inside fridge (7)`."""
    names = {item["id"]: item["class_name"] for item in observation["visible"] + observation["holding"]}
    room = observation["room"]
    lines = [f"room: {room['class_name']} ({room['id']})" if room else "room: none"]
    lines.append("holding: " + ("; ".join(_label(h, names) for h in observation["holding"]) or "nothing"))
    close_names = [f"{names.get(n, n)} ({n})" for n in observation["close"]]
    lines.append("close to: " + ("; ".join(close_names) or "nothing"))
    lines.append("see: " + ("; ".join(_label(v, names) for v in observation["visible"]) or "nothing"))
    return "\n".join(lines)
