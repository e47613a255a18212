"""Preconditions and effects of the movement and manipulation actions, as VirtualHome's
`evolving_graph/execution.py` has them (WalkExecutor, FindExecutor, GrabExecutor, OpenExecutor,
PutExecutor, PutBackExecutor, SwitchExecutor, DropExecutor).

Each function takes a `State` and the argument node ids and returns the successor `State` or a
`Failure`. Preconditions are checked in VirtualHome's order, before anything is edited, so a
failure changes nothing.
"""

from __future__ import annotations

from .errors import Failure
from .scene import State
from .vocabulary import HOLDS

_CLEARED_BY_WALK = ("INSIDE", "CLOSE", "FACING")
_CLEARED_BY_GRAB = ("ON", "INSIDE", "CLOSE") + HOLDS


fail = Failure  # fail(code, message): the precondition that does not hold, and why


def is_seated(state: State) -> bool:
    states = state.states_of(state.char)
    return "SITTING" in states or "LYING" in states


def hand_holding(state: State, obj: int):
    """The relation by which the character holds `obj` (VirtualHome `_find_holding_hand`)."""
    for hand in HOLDS:
        if obj in state.targets_view(state.char, hand):
            return hand
    return None


def free_hand(state: State):
    """VirtualHome `_find_free_hand`: the right hand if empty, else the left, else None."""
    for hand in HOLDS:
        if not state.targets_view(state.char, hand):
            return hand
    return None


def walk(state: State, target: int):
    """VirtualHome WalkExecutor (also Run, and Find when not close): fails only when sitting or
    lying or when the target is in no room (door checks are disabled there). The character leaves
    its INSIDE/CLOSE/FACING edges, enters the target's room and becomes close to the target, its
    containers, the body parts, what is inside an openable target and what the target stands on.
    Held objects follow the character into the new room (VirtualHome puts them in the room the
    walk started from: see docs/spec-notes.md ("Household world"))."""
    if is_seated(state):
        return fail("sitting", f"{state.node(state.char)} is sitting or lying")
    room = state.room_of(target)
    if room is None:
        return fail("no-room", f"{state.node(target)} is in no room")
    nodes = state.graph.nodes
    held = state.held()
    edit = state.edit()
    char = state.char
    # Each effect reads the state as edited so far, in VirtualHome's order of state changers:
    # e.g. deleting the character's edges first can remove the target's INSIDE edge into it.
    edit.delete_all(char, _CLEARED_BY_WALK, reverse=True)
    edit.add(char, "INSIDE", room)
    if room != target:
        for container in edit.targets(target, "INSIDE"):
            if not nodes[container].is_room:
                edit.add(char, "CLOSE", container, both=True)
        for part in state.graph.body_parts:
            edit.add(char, "CLOSE", part, both=True)
        edit.add(char, "CLOSE", target, both=True)
    for obj in held:
        edit.delete_all(obj, _CLEARED_BY_WALK, reverse=True)
    for obj in held:
        edit.add(char, "CLOSE", obj, both=True)
        edit.add(obj, "INSIDE", room)
    if "CAN_OPEN" in nodes[target].properties:
        for inner in edit.sources(target, "INSIDE"):
            edit.add(char, "CLOSE", inner, both=True)
    for surface in edit.targets(target, "ON"):
        edit.add(char, "CLOSE", surface, both=True)
    return edit.commit()


def find(state: State, target: int):
    """VirtualHome FindExecutor: when the character is close to the target (or it is worn or a
    body part, which also need closeness) it turns to it: FACING edges are dropped and CLOSE is
    added both ways; otherwise Find is a Walk to the target."""
    char = state.char
    node = state.node(target)
    close = state.is_close(target)
    if close or char in state.targets_view(target, "ON") or "BODY_PART" in node.properties:  # close, worn or a body part
        if not close:
            return fail("not-close", f"{state.node(char)} is not close to {node}")
        edit = state.edit()
        edit.delete_all(char, ("FACING",), reverse=False)
        edit.add(char, "CLOSE", target, both=True)
        return edit.commit()
    return walk(state, target)


def grab(state: State, obj: int):
    """VirtualHome GrabExecutor: GRABBABLE (or water/child), not already grabbed, close, not inside
    a closed container, a free hand. The object loses its ON/INSIDE/CLOSE/HOLDS edges (both ways),
    is held and INSIDE the character's room; where it lay is remembered for PutObjBack."""
    node = state.node(obj)
    if "GRABBABLE" not in node.properties and node.class_name not in ("water", "child"):
        return fail("not-grabbable", f"{node} is not grabbable")
    if state.grab_origin(obj) is not None or hand_holding(state, obj) is not None:
        return fail("already-held", f"{node} is already held")
    if not state.is_close(obj):
        return fail("not-close", f"{state.node(state.char)} is not close to {node}")
    if state.inside_closed(obj):
        return fail("inside-closed", f"{node} is inside a closed container")
    hand = free_hand(state)
    if hand is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    char = state.char
    room = state.room_of(char)
    origin = _first_support(state, obj)
    edit = state.edit()
    edit.delete_all(obj, _CLEARED_BY_GRAB, reverse=True)
    edit.add(char, "CLOSE", obj, both=True)
    edit.add(char, hand, obj)
    if room is not None:
        edit.add(obj, "INSIDE", room)
    if origin is not None:
        edit.add(char, "CLOSE", origin[0], both=True)
        edit.remember_grab(obj, origin)
    return edit.commit()


def _first_support(state: State, obj: int):
    """VirtualHome `_find_first_node_from(node, [ON, INSIDE, CLOSE])`: the first non-room node the
    object is ON, else INSIDE, else CLOSE to, in evolving_graph's candidate order (`_virtualhome_order`)."""
    nodes = state.graph.nodes
    for relation in ("ON", "INSIDE", "CLOSE"):
        for candidate in _virtualhome_order(state, obj, relation):
            if not nodes[candidate].is_room:
                return (candidate, relation)
    return None


def _virtualhome_order(state: State, node_id: int, relation: str) -> list:
    """The order in which evolving_graph's `get_nodes_from` lists targets: a Python set of node ids
    holding the edges added since loading, updated with the loaded ones. Iterating a set of ints
    depends only on the ids (int hashes are not salted), so this is the same under every
    PYTHONHASHSEED. It only decides which of several supports Grab remembers (and so where
    PutObjBack returns an object and which node becomes close); see docs/spec-notes.md ("Household world")."""
    base = state.graph.base_targets(node_id, relation)
    current = state.targets_view(node_id, relation)
    if current is base:  # untouched since loading: no added edges, the loaded ones in their order
        return list(set(current))
    base_set = set(base)
    ordered = {t for t in current if t not in base_set}
    ordered.update(current)  # the loaded ones after (re-adding a member changes no set)
    return list(ordered)


def open_or_close(state: State, obj: int, closing: bool):
    """VirtualHome OpenExecutor: CAN_OPEN (or a desk/window), close, a free hand to open, CLOSED to
    open / OPEN to close, and not switched ON to open. Swaps the OPEN/CLOSED state."""
    node = state.node(obj)
    if "CAN_OPEN" not in node.properties and node.class_name not in ("desk", "window"):
        return fail("not-openable", f"{node} can not be opened")
    if not state.is_close(obj):
        return fail("not-close", f"{state.node(state.char)} is not close to {node}")
    if not closing and free_hand(state) is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    needed = "OPEN" if closing else "CLOSED"
    if not state.has_state(obj, needed):
        return fail("already-closed" if closing else "already-open", f"{node} is not {needed.lower()}")
    if not closing and state.has_state(obj, "ON"):
        return fail("switched-on", f"{node} is still on")
    edit = state.edit()
    edit.set_states(obj, remove=(needed,), add=("CLOSED" if closing else "OPEN",))
    return edit.commit()


def check_put(state: State, obj: int, dest: int, relation: str):
    """VirtualHome `_check_puttable`: holding the object, close to the destination, and for INSIDE
    a destination that is open or cannot be opened. Returns a Failure or None."""
    if hand_holding(state, obj) is None:
        return fail("not-holding", f"{state.node(state.char)} is not holding {state.node(obj)}")
    if not state.is_close(dest):
        return fail("not-close", f"{state.node(state.char)} is not close to {state.node(dest)}")
    if relation == "INSIDE":
        if "CAN_OPEN" in state.node(dest).properties and not state.has_state(dest, "OPEN"):
            return fail("already-closed", f"{state.node(dest)} is not open")
    return None


def put(state: State, obj: int, dest: int, relation: str):
    """VirtualHome PutExecutor (PutBack = ON, PutIn = INSIDE): releases the object onto or into the
    destination; the character and the object become close to it."""
    failure = check_put(state, obj, dest, relation)
    if failure is not None:
        return failure
    return _release_onto(state, obj, dest, relation)


def _release_onto(state: State, obj: int, dest: int, relation: str) -> State:
    char = state.char
    edit = state.edit()
    for hand in HOLDS:
        edit.delete(char, hand, obj)
    edit.add(char, "CLOSE", dest, both=True)
    edit.add(obj, "CLOSE", dest, both=True)
    edit.add(obj, relation, dest)
    edit.forget_grab(obj)
    return edit.commit()


def put_obj_back(state: State, obj: int):
    """VirtualHome PutBackExecutor (PutObjBack): puts a grabbed object back where Grab found it.
    Fails when Grab recorded no origin. When the put check fails VirtualHome still yields the
    unchanged state, i.e. the action succeeds as a no-op; we keep that verdict."""
    origin = state.grab_origin(obj)
    if origin is None:
        return fail("not-grabbed", f"{state.node(obj)} was not grabbed")
    dest, relation = origin
    if check_put(state, obj, dest, relation) is not None:
        return state
    return _release_onto(state, obj, dest, relation)


def switch(state: State, obj: int, on: bool):
    """VirtualHome SwitchExecutor: HAS_SWITCH, close, in the opposite state, and (to switch on)
    not PLUGGED_OUT. Swaps ON/OFF."""
    node = state.node(obj)
    if "HAS_SWITCH" not in node.properties:
        return fail("no-switch", f"{node} has no switch")
    if not state.is_close(obj):
        return fail("not-close", f"{state.node(state.char)} is not close to {node}")
    needed = "OFF" if on else "ON"
    if not state.has_state(obj, needed):
        return fail("already-on" if on else "already-off", f"{node} is not {needed.lower()}")
    if on and state.has_state(obj, "PLUGGED_OUT"):
        return fail("unplugged", f"{node} is unplugged")
    edit = state.edit()
    edit.set_states(obj, remove=(needed,), add=("ON" if on else "OFF",))
    return edit.commit()


def drop(state: State, obj: int):
    """VirtualHome DropExecutor (Drop, Release): holding it; it lands INSIDE the character's room."""
    if hand_holding(state, obj) is None:
        return fail("not-holding", f"{state.node(state.char)} is not holding {state.node(obj)}")
    room = state.room_of(state.char)
    edit = state.edit()
    for hand in HOLDS:
        edit.delete(state.char, hand, obj)
    if room is not None:
        edit.add(obj, "INSIDE", room)
    edit.forget_grab(obj)
    return edit.commit()
