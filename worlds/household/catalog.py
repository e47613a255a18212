"""Household vocabulary as data: furniture and object classes with their VirtualHome properties,
and commonsense location priors. The scripted LLM reads these as its "pre-training knowledge";
the generators read them to furnish apartments and place objects.

Properties follow virtualhome-eval's `resources/properties_data.json` where the class exists
there; classes it lacks get the properties of their nearest VirtualHome relative.

Location priors encode TTA* Sec. III-A's premise that objects are usually, not always, where
common sense puts them ("a plate may also appear in a cabinet or on a table"): the first entry is
the most likely place, later entries are rarer; weights are relative.
"""

from __future__ import annotations

# class -> (properties, initial states)
FURNITURE = {
    "fridge": (("CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"), ("CLOSED", "OFF", "PLUGGED_IN")),
    "dishwasher": (("CAN_OPEN", "HAS_SWITCH", "CONTAINERS"), ("CLOSED", "OFF")),
    "microwave": (("CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"), ("CLOSED", "OFF", "PLUGGED_IN")),
    "kitchen_cabinet": (("SURFACES", "CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "kitchen_counter": (("SURFACES",), ()),
    "kitchen_table": (("SURFACES",), ()),
    "stove": (("SURFACES", "CAN_OPEN", "HAS_SWITCH", "CONTAINERS"), ("CLOSED", "OFF")),
    "sink": (("RECIPIENT", "CONTAINERS"), ()),
    "coffee_maker": (("HAS_SWITCH", "CONTAINERS", "HAS_PLUG"), ("OFF", "PLUGGED_IN")),
    "sofa": (("SURFACES", "SITTABLE", "LIEABLE", "MOVABLE"), ()),
    "coffee_table": (("SURFACES", "MOVABLE"), ()),
    "tv": (("HAS_SWITCH", "LOOKABLE", "HAS_PLUG"), ("OFF", "PLUGGED_IN")),
    "bookshelf": (("SURFACES", "CONTAINERS"), ()),
    "desk": (("SURFACES", "MOVABLE"), ()),
    "lamp": (("HAS_SWITCH", "HAS_PLUG"), ("OFF", "PLUGGED_IN")),
    "bed": (("SURFACES", "SITTABLE", "LIEABLE"), ()),
    "nightstand": (("SURFACES", "CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "closet": (("CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "dresser": (("CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "bathroom_cabinet": (("SURFACES", "CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "bathroom_counter": (("SURFACES",), ()),
    "washing_machine": (("RECIPIENT", "CAN_OPEN", "HAS_SWITCH", "CONTAINERS", "HAS_PLUG"), ("CLOSED", "OFF", "PLUGGED_IN")),
    "toilet": (("SITTABLE", "CONTAINERS"), ()),
    # furniture that only the unseen apartments have
    "cupboard": (("CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "wardrobe": (("CAN_OPEN", "CONTAINERS"), ("CLOSED",)),
    "side_table": (("SURFACES", "MOVABLE"), ()),
    "shelf": (("SURFACES",), ()),
}

# How an object rests at a location class: INSIDE containers, ON surfaces.
REST_RELATION = {
    "fridge": "INSIDE", "dishwasher": "INSIDE", "microwave": "INSIDE", "kitchen_cabinet": "INSIDE",
    "kitchen_counter": "ON", "kitchen_table": "ON", "stove": "INSIDE", "sink": "INSIDE",
    "coffee_maker": "INSIDE", "sofa": "ON", "coffee_table": "ON", "bookshelf": "ON", "desk": "ON",
    "bed": "ON", "nightstand": "INSIDE", "closet": "INSIDE", "dresser": "INSIDE",
    "bathroom_cabinet": "INSIDE", "bathroom_counter": "ON", "washing_machine": "INSIDE",
    "toilet": "INSIDE", "cupboard": "INSIDE", "wardrobe": "INSIDE", "side_table": "ON", "shelf": "ON",
}

# Object kinds -> commonsense location priors [(location class, weight)], most likely first.
LOCATION_PRIORS = {
    "tableware": (("kitchen_cabinet", 60), ("dishwasher", 20), ("kitchen_table", 12), ("cupboard", 8),
                  ("kitchen_counter", 5), ("fridge", 3)),
    "cold_food": (("fridge", 70), ("kitchen_counter", 15), ("kitchen_table", 10), ("kitchen_cabinet", 5)),
    "dry_food": (("kitchen_cabinet", 55), ("cupboard", 20), ("kitchen_counter", 25), ("kitchen_table", 15),
                 ("fridge", 5)),
    "fruit": (("kitchen_table", 40), ("fridge", 30), ("kitchen_counter", 25), ("coffee_table", 5)),
    "clothes": (("closet", 50), ("wardrobe", 30), ("dresser", 20), ("bed", 20), ("sofa", 10)),
    "toiletry": (("bathroom_cabinet", 60), ("bathroom_counter", 30), ("shelf", 10), ("sink", 5)),
    "leisure": (("coffee_table", 35), ("bookshelf", 25), ("sofa", 20), ("side_table", 15),
                ("nightstand", 10), ("desk", 10)),
}

# object class -> (kind, properties)
BASE_OBJECTS = {
    "plate": ("tableware", ("SURFACES", "GRABBABLE", "RECIPIENT", "MOVABLE")),
    "bowl": ("tableware", ("GRABBABLE", "RECIPIENT", "MOVABLE")),
    "mug": ("tableware", ("GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE")),
    "wine_glass": ("tableware", ("GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE")),
    "cutlery_fork": ("tableware", ("GRABBABLE", "MOVABLE")),
    "salmon": ("cold_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "chicken": ("cold_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "milk": ("cold_food", ("GRABBABLE", "DRINKABLE", "POURABLE", "CAN_OPEN", "MOVABLE")),
    "juice": ("cold_food", ("GRABBABLE", "DRINKABLE", "POURABLE", "MOVABLE")),
    "pudding": ("cold_food", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "chips": ("dry_food", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "cereal": ("dry_food", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "cupcake": ("dry_food", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "bread_slice": ("dry_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "apple": ("fruit", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "bananas": ("fruit", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "clothes_shirt": ("clothes", ("GRABBABLE", "HANGABLE", "CLOTHES", "MOVABLE")),
    "clothes_pants": ("clothes", ("GRABBABLE", "HANGABLE", "CLOTHES", "MOVABLE")),
    "towel": ("toiletry", ("GRABBABLE", "COVER_OBJECT", "MOVABLE")),
    "soap": ("toiletry", ("GRABBABLE", "MOVABLE", "CREAM")),
    "toothbrush": ("toiletry", ("GRABBABLE", "RECIPIENT", "MOVABLE")),
    "book": ("leisure", ("GRABBABLE", "READABLE", "HAS_PAPER", "MOVABLE")),
    "remote_control": ("leisure", ("GRABBABLE", "HAS_SWITCH", "MOVABLE")),
    "cellphone": ("leisure", ("GRABBABLE", "HAS_SWITCH", "HAS_PLUG", "MOVABLE")),
    "pillow": ("leisure", ("GRABBABLE", "MOVABLE")),
}

# Unseen object classes (the Novel Object split): same kinds, new names.
NOVEL_OBJECTS = {
    "water_glass": ("tableware", ("GRABBABLE", "RECIPIENT", "POURABLE", "MOVABLE")),
    "dish_bowl": ("tableware", ("GRABBABLE", "RECIPIENT", "MOVABLE")),
    "cutlets": ("cold_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "pie": ("cold_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "poundcake": ("dry_food", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "crackers": ("dry_food", ("GRABBABLE", "EATABLE", "MOVABLE")),
    "peach": ("fruit", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "lime": ("fruit", ("GRABBABLE", "EATABLE", "CUTTABLE", "MOVABLE")),
    "clothes_jacket": ("clothes", ("GRABBABLE", "HANGABLE", "CLOTHES", "MOVABLE")),
    "clothes_skirt": ("clothes", ("GRABBABLE", "HANGABLE", "CLOTHES", "MOVABLE")),
    "hairproduct": ("toiletry", ("GRABBABLE", "MOVABLE", "CREAM")),
    "washing_sponge": ("toiletry", ("GRABBABLE", "MOVABLE")),
    "magazine": ("leisure", ("GRABBABLE", "READABLE", "HAS_PAPER", "MOVABLE")),
    "candle": ("leisure", ("GRABBABLE", "MOVABLE")),
}

ALL_OBJECTS = {**BASE_OBJECTS, **NOVEL_OBJECTS}


def location_prior(object_class: str) -> tuple:
    """The commonsense locations of an object class, most likely first: ((location, weight), ...)."""
    return LOCATION_PRIORS[ALL_OBJECTS[object_class][0]]
