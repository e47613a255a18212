"""Preconditions and effects of the posture, perception and object-use actions, as VirtualHome's
`evolving_graph/execution.py` has them (Sit/Lie/StandUp, TurnTo/LookAt/PointAt/Watch, Drink, Eat,
Read, Cut, Pour, Type, Touch, Wipe/Wash/Rinse/Scrub, Squeeze, PlugIn/PlugOut, PutOn/PutOff,
Push/Pull/Move, Greet, Sleep/WakeUp). Most of them only check; a few change states or edges.
"""

from __future__ import annotations

from .actions_core import fail, free_hand, hand_holding, is_seated
from .scene import State

# VirtualHome SitExecutor / LieExecutor `_MAX_OCCUPANCIES` (default 1).
SIT_CAPACITY = {"couch": 4, "bed": 4, "chair": 1, "loveseat": 2, "sofa": 4, "toilet": 1,
                "pianobench": 2, "bench": 2}
LIE_CAPACITY = {"couch": 2, "bathtub": 2, "bed": 3, "loveseat": 2, "sofa": 2, "bench": 1}
SQUEEZABLE = frozenset({"cleaning_solution", "tooth_paste", "shampoo", "food_peanut_butter", "dish_soap",
                        "soap", "towel", "rag", "paper", "sponge", "food_lemon", "check"})
POUR_RECIPIENTS = frozenset({"hands_both", "sponge", "face"})


def _not_close(state: State, obj: int):
    return fail("not-close", f"{state.node(state.char)} is not close to {state.node(obj)}")


def _not_holding(state: State, obj: int):
    return fail("not-holding", f"{state.node(state.char)} is not holding {state.node(obj)}")


def sit_or_lie(state: State, obj: int, lying: bool):
    """VirtualHome Sit/LieExecutor: close, not already in that posture, SITTABLE/LIEABLE, fewer
    things ON it than its capacity. The character gets ON it (sitting also faces what it faces)."""
    node = state.node(obj)
    posture = "LYING" if lying else "SITTING"
    if not state.is_close(obj):
        return _not_close(state, obj)
    if state.has_state(state.char, posture):
        return fail("already-lying" if lying else "already-sitting", f"{state.node(state.char)} is {posture.lower()}")
    if ("LIEABLE" if lying else "SITTABLE") not in node.properties:
        return fail("not-lieable" if lying else "not-sittable", f"{node} is not {'lie' if lying else 'sitt'}able")
    capacity = (LIE_CAPACITY if lying else SIT_CAPACITY).get(node.class_name, 1)
    if len(state.sources(obj, "ON")) >= capacity:
        return fail("occupied", f"too many things on {node}")
    edit = state.edit()
    edit.add(state.char, "ON", obj)
    if not lying:
        for faced in state.targets_view(obj, "FACING"):
            edit.add(state.char, "FACING", faced)
    edit.set_states(state.char, remove=("SITTING" if lying else "LYING",), add=(posture,))
    return edit.commit()


def stand_up(state: State):
    """VirtualHome StandUpExecutor: sitting or lying; clears both (the ON edge stays, as there)."""
    if not is_seated(state):
        return fail("not-sitting", f"{state.node(state.char)} is not sitting or lying")
    edit = state.edit()
    edit.set_states(state.char, remove=("SITTING", "LYING"))
    return edit.commit()


def turn_to(state: State, obj: int):
    """VirtualHome TurnToExecutor: always possible; the character faces only the object."""
    edit = state.edit()
    edit.delete_all(state.char, ("FACING",), reverse=False)
    edit.add(state.char, "FACING", obj)
    return edit.commit()


def look_at(state: State, obj: int):
    """VirtualHome LookAtExecutor (LookAt, PointAt): the character faces it (loosely)."""
    if not state.is_facing(obj):
        return fail("not-facing", f"{state.node(state.char)} does not face {state.node(obj)}")
    return state


def watch(state: State, obj: int):
    """VirtualHome WatchExecutor: LOOKABLE, same room, facing, (seated: directly facing unless a
    computer), not inside a closed container."""
    node = state.node(obj)
    if "LOOKABLE" not in node.properties:
        return fail("not-lookable", f"{node} is not lookable")
    if state.room_of(obj) != state.room_of(state.char):
        return fail("other-room", f"{node} is not in the character's room")
    if not state.is_facing(obj):
        return fail("not-facing", f"{state.node(state.char)} does not face {node}")
    if node.class_name != "computer" and is_seated(state) and obj not in state.targets_view(state.char, "FACING"):
        return fail("not-facing", f"{state.node(state.char)} is not facing {node} while seated")
    if state.inside_closed(obj):
        return fail("inside-closed", f"{node} is inside a closed container")
    return state


def drink(state: State, obj: int):
    """VirtualHome DrinkExecutor: DRINKABLE or RECIPIENT, and held."""
    if not {"DRINKABLE", "RECIPIENT"} & state.node(obj).properties:
        return fail("not-drinkable", f"{state.node(obj)} is not drinkable")
    if hand_holding(state, obj) is None:
        return _not_holding(state, obj)
    return state


def read(state: State, obj: int):
    """VirtualHome ReadExecutor: READABLE and held."""
    if "READABLE" not in state.node(obj).properties:
        return fail("not-readable", f"{state.node(obj)} is not readable")
    if hand_holding(state, obj) is None:
        return _not_holding(state, obj)
    return state


def eat(state: State, obj: int):
    """VirtualHome EatExecutor: close, and EATABLE itself or something EATABLE is ON it."""
    if not state.is_close(obj):
        return _not_close(state, obj)
    if "EATABLE" in state.node(obj).properties:
        return state
    if any("EATABLE" in state.node(n).properties for n in state.sources(obj, "ON")):
        return state
    return fail("not-eatable", f"{state.node(obj)} is not eatable")


def cut(state: State, obj: int):
    """VirtualHome CutExecutor: a free hand, close, EATABLE and CUTTABLE, holding a knife."""
    if free_hand(state) is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    if not state.is_close(obj):
        return _not_close(state, obj)
    properties = state.node(obj).properties
    if "EATABLE" not in properties:
        return fail("not-eatable", f"{state.node(obj)} is not eatable")
    if "CUTTABLE" not in properties:
        return fail("not-cuttable", f"{state.node(obj)} is not cuttable")
    if not any("knife" in state.node(h).class_name for h in state.held()):
        return fail("no-knife", f"{state.node(state.char)} is not holding a knife")
    return state


def pour(state: State, obj: int, dest: int):
    """VirtualHome PourExecutor: POURABLE or DRINKABLE source, a RECIPIENT destination, holding the
    source, close to the destination. The source goes INSIDE it; poured water leaves the hand."""
    if not {"POURABLE", "DRINKABLE"} & state.node(obj).properties:
        return fail("not-pourable", f"{state.node(obj)} is not pourable")
    if "RECIPIENT" not in state.node(dest).properties and state.node(dest).class_name not in POUR_RECIPIENTS:
        return fail("not-recipient", f"{state.node(dest)} is not a recipient")
    if hand_holding(state, obj) is None:
        return _not_holding(state, obj)
    if not state.is_close(dest):
        return _not_close(state, dest)
    edit = state.edit()
    edit.add(obj, "INSIDE", dest)
    if state.node(obj).class_name == "water":
        for hand in ("HOLDS_RH", "HOLDS_LH"):
            edit.delete(state.char, hand, obj)
    return edit.commit()


def type_on(state: State, obj: int):
    """VirtualHome TypeExecutor: close, and a keyboard or something with a switch."""
    if not state.is_close(obj):
        return _not_close(state, obj)
    if state.node(obj).class_name != "keyboard" and "HAS_SWITCH" not in state.node(obj).properties:
        return fail("not-typeable", f"{state.node(obj)} has no switch")
    return state


def touch(state: State, obj: int):
    """VirtualHome TouchExecutor: close and not inside a closed container."""
    if not state.is_close(obj):
        return _not_close(state, obj)
    if state.inside_closed(obj):
        return fail("inside-closed", f"{state.node(obj)} is inside a closed container")
    return state


def clean(state: State, obj: int, needs_tool: bool):
    """VirtualHome WipeExecutor (needs something in hand) and WashExecutor (Wash, Rinse, Scrub):
    close; the object becomes CLEAN."""
    if not state.is_close(obj):
        return _not_close(state, obj)
    if needs_tool and not state.held():
        return fail("empty-hands", f"{state.node(state.char)} holds nothing to wipe with")
    edit = state.edit()
    edit.set_states(obj, remove=("DIRTY",), add=("CLEAN",))
    return edit.commit()


def squeeze(state: State, obj: int):
    """VirtualHome SqueezeExecutor: a free hand, close, clothes or a squeezable class."""
    if free_hand(state) is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    if not state.is_close(obj):
        return _not_close(state, obj)
    node = state.node(obj)
    if "CLOTHES" not in node.properties and node.class_name not in SQUEEZABLE:
        return fail("not-squeezable", f"{node} can not be squeezed")
    return state


def plug(state: State, obj: int, plug_in: bool):
    """VirtualHome PlugExecutor: HAS_PLUG, close, a free hand, in the opposite plug state. (Unplugging
    a switched-on device is reported there but not refused; we keep that.)"""
    node = state.node(obj)
    if "HAS_PLUG" not in node.properties:
        return fail("no-plug", f"{node} has no plug")
    if not state.is_close(obj):
        return _not_close(state, obj)
    if free_hand(state) is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    needed = "PLUGGED_OUT" if plug_in else "PLUGGED_IN"
    if not state.has_state(obj, needed):
        return fail("already-plugged-in" if plug_in else "already-plugged-out", f"{node} is not {needed.lower()}")
    edit = state.edit()
    edit.set_states(obj, remove=(needed,), add=("PLUGGED_IN" if plug_in else "PLUGGED_OUT",))
    return edit.commit()


def put_on(state: State, obj: int):
    """VirtualHome PutOnExecutor: holding clothes; they go ON the character and leave the hand."""
    if hand_holding(state, obj) is None:
        return _not_holding(state, obj)
    if "CLOTHES" not in state.node(obj).properties:
        return fail("not-clothes", f"{state.node(obj)} is not clothes")
    edit = state.edit()
    edit.add(obj, "ON", state.char)
    for hand in ("HOLDS_RH", "HOLDS_LH"):
        edit.delete(state.char, hand, obj)
    return edit.commit()


def put_off(state: State, obj: int):
    """VirtualHome PutOffExecutor: clothes worn (ON the character) come off."""
    if state.char not in state.targets_view(obj, "ON"):
        return fail("not-worn", f"{state.node(obj)} is not on {state.node(state.char)}")
    if "CLOTHES" not in state.node(obj).properties:
        return fail("not-clothes", f"{state.node(obj)} is not clothes")
    edit = state.edit()
    edit.delete(obj, "ON", state.char)
    return edit.commit()


def move(state: State, obj: int, action: str):
    """VirtualHome MoveExecutor (Push, Pull, Move): movable (Push accepts anything; chairs and
    curtains always), close, not inside a closed container, a free hand. No effect."""
    node = state.node(obj)
    if ("MOVABLE" not in node.properties and action != "Push" and node.class_name != "button"
            and node.class_name not in ("chair", "curtain")):
        return fail("not-movable", f"{node} is not movable")
    if not state.is_close(obj):
        return _not_close(state, obj)
    if state.inside_closed(obj):
        return fail("inside-closed", f"{node} is inside a closed container")
    if free_hand(state) is None:
        return fail("hands-full", f"{state.node(state.char)} has no free hand")
    return state


def greet(state: State, obj: int):
    """VirtualHome GreetExecutor: the object is a PERSON."""
    if "PERSON" not in state.node(obj).properties:
        return fail("not-person", f"{state.node(obj)} is not a person")
    return state


def rest(state: State):
    """VirtualHome Sleep/WakeUpExecutor: the character is lying or sitting."""
    if not is_seated(state):
        return fail("not-sitting", f"{state.node(state.char)} is not lying or sitting")
    return state
