"""VirtualHome's symbolic vocabulary: relations, node states, properties and script actions.

The names and arities follow VirtualHome's `evolving_graph` (`environment.py`: `Relation`,
`State`, `Property`; `scripts.py`: `Action`). They are plain strings here so that scene-graph
JSON round-trips unchanged and so that other packages can read them as data.
"""

from __future__ import annotations

# Edge relations of a scene graph (VirtualHome `Relation`; SITTING is declared there but unused).
RELATIONS = ("ON", "INSIDE", "BETWEEN", "CLOSE", "FACING", "HOLDS_RH", "HOLDS_LH", "SITTING")
HOLDS = ("HOLDS_RH", "HOLDS_LH")  # right hand first: VirtualHome `_find_free_hand`

# Node states (VirtualHome `State`).
STATES = ("CLOSED", "OPEN", "ON", "OFF", "SITTING", "DIRTY", "CLEAN", "LYING",
          "PLUGGED_IN", "PLUGGED_OUT")

# Object properties (VirtualHome `Property`, 23 of them).
PROPERTIES = ("SURFACES", "GRABBABLE", "SITTABLE", "LIEABLE", "HANGABLE", "DRINKABLE", "EATABLE",
              "RECIPIENT", "CUTTABLE", "POURABLE", "CAN_OPEN", "HAS_SWITCH", "READABLE", "LOOKABLE",
              "CONTAINERS", "CLOTHES", "PERSON", "BODY_PART", "COVER_OBJECT", "HAS_PLUG", "HAS_PAPER",
              "MOVABLE", "CREAM")

ROOM_CATEGORY = "Rooms"  # VirtualHome `_get_room_node` tests `category == 'Rooms'`

# Script actions and their number of arguments (VirtualHome `scripts.Action`). The canonical
# spelling is the one the virtualhome-eval programs use in mixed case.
ACTION_ARITY = {
    "Walk": 1, "Run": 1, "Find": 1, "Grab": 1, "Open": 1, "Close": 1, "PutBack": 2, "PutIn": 2,
    "PutObjBack": 1, "SwitchOn": 1, "SwitchOff": 1, "Sit": 1, "StandUp": 0, "Lie": 1, "Drink": 1,
    "Eat": 1, "Cut": 1, "Pour": 2, "Read": 1, "Type": 1, "Watch": 1, "LookAt": 1, "TurnTo": 1,
    "PointAt": 1, "Touch": 1, "Wipe": 1, "Wash": 1, "Rinse": 1, "Scrub": 1, "Squeeze": 1,
    "PlugIn": 1, "PlugOut": 1, "PutOn": 1, "PutOff": 1, "Drop": 1, "Release": 1, "Push": 1,
    "Pull": 1, "Move": 1, "Greet": 1, "Sleep": 0, "WakeUp": 0,
}
# VirtualHome accepts these extra spellings (`LOOKAT_SHORT`, `LOOKAT_MEDIUM`, `LOOKAT_LONG`).
ACTION_ALIASES = {"LOOKAT_SHORT": "LookAt", "LOOKAT_MEDIUM": "LookAt", "LOOKAT_LONG": "LookAt"}
ACTION_BY_UPPER = {name.upper(): name for name in ACTION_ARITY} | ACTION_ALIASES
