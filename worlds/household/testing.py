"""Small hand-made scenes for tests and examples (importable by ports and variants that want to
check themselves against the same fixtures).

`tiny_scene()` is a two-room VirtualHome graph with one of everything the actions need: a
closed fridge with a plate and milk inside, a kitchen table with an apple, a knife and bread,
a chair, a sofa with a mug, a book and a shirt, a tv, a lamp that is unplugged, a bed; the character
starts in the living room.
"""

from __future__ import annotations

CHAR, KITCHEN, LIVINGROOM = 1, 2, 3
FRIDGE, TABLE, CHAIR, SOFA, TV, LAMP, BED = 10, 11, 12, 13, 14, 15, 16
PLATE, APPLE, MUG, BOOK, KNIFE, SHIRT, BREAD, MILK = 100, 101, 102, 103, 104, 105, 106, 107

_FURNITURE = (
    (FRIDGE, "fridge", KITCHEN, ("CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"), ("CLOSED", "OFF", "PLUGGED_IN")),
    (TABLE, "kitchen_table", KITCHEN, ("SURFACES",), ()),
    (CHAIR, "chair", KITCHEN, ("SITTABLE", "MOVABLE"), ()),
    (SOFA, "sofa", LIVINGROOM, ("SURFACES", "SITTABLE", "LIEABLE", "MOVABLE"), ()),
    (TV, "tv", LIVINGROOM, ("HAS_SWITCH", "LOOKABLE", "HAS_PLUG"), ("OFF", "PLUGGED_IN")),
    (LAMP, "lamp", LIVINGROOM, ("HAS_SWITCH", "HAS_PLUG"), ("OFF", "PLUGGED_OUT")),
    (BED, "bed", LIVINGROOM, ("SURFACES", "SITTABLE", "LIEABLE"), ()),
)
_OBJECTS = (
    (PLATE, "plate", "INSIDE", FRIDGE, ("SURFACES", "GRABBABLE", "RECIPIENT", "MOVABLE"), ("CLEAN",)),
    (APPLE, "apple", "ON", TABLE, ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE"), ()),
    (MUG, "mug", "ON", SOFA, ("GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE"), ("DIRTY",)),
    (BOOK, "book", "ON", SOFA, ("GRABBABLE", "READABLE", "HAS_PAPER", "MOVABLE"), ()),
    (KNIFE, "cutlery_knife", "ON", TABLE, ("GRABBABLE", "MOVABLE"), ()),
    (SHIRT, "clothes_shirt", "ON", SOFA, ("GRABBABLE", "CLOTHES", "MOVABLE"), ()),
    (BREAD, "bread_slice", "ON", TABLE, ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE"), ()),
    (MILK, "milk", "INSIDE", FRIDGE, ("GRABBABLE", "DRINKABLE", "POURABLE", "MOVABLE"), ()),
)


def tiny_scene() -> dict:
    """A fresh copy of the two-room test scene (VirtualHome scene-graph JSON)."""
    def node(node_id, class_name, category, properties=(), states=()):
        return {"id": node_id, "class_name": class_name, "category": category,
                "properties": list(properties), "states": list(states), "prefab_name": None, "bounding_box": None}

    nodes = [node(CHAR, "character", "Characters"), node(KITCHEN, "kitchen", "Rooms"),
             node(LIVINGROOM, "livingroom", "Rooms")]
    edges = [{"from_id": CHAR, "relation_type": "INSIDE", "to_id": LIVINGROOM}]
    for node_id, class_name, room, properties, states in _FURNITURE:
        nodes.append(node(node_id, class_name, "Furniture", properties, states))
        edges.append({"from_id": node_id, "relation_type": "INSIDE", "to_id": room})
    room_of = {f[0]: f[2] for f in _FURNITURE}
    for node_id, class_name, relation, dest, properties, states in _OBJECTS:
        nodes.append(node(node_id, class_name, "Props", properties, states))
        edges.append({"from_id": node_id, "relation_type": relation, "to_id": dest})
        edges.append({"from_id": node_id, "relation_type": "INSIDE", "to_id": room_of[dest]})
        edges.append({"from_id": node_id, "relation_type": "CLOSE", "to_id": dest})
        edges.append({"from_id": dest, "relation_type": "CLOSE", "to_id": node_id})
    edges.append({"from_id": CHAIR, "relation_type": "FACING", "to_id": TABLE})
    return {"nodes": nodes, "edges": edges}
