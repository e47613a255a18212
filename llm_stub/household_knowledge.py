"""What the scripted household LLM "knows from pre-training", as data (docs/llm-stub.md).

- Where objects usually are: the world vocabulary's commonsense priors for the object classes
  it has seen (`worlds.household.catalog.BASE_OBJECTS`); for classes it has never seen (the
  Novel Object split) only a vague prior over common places, so its first guesses are worse.
- Which room furniture is usually in, whether it opens, whether things go in or on it.
- The sentence patterns of household goals (the task families' phrasings), which it can parse
  into (verb, object, target) triples.
It never sees the apartment: only what a prompt's observation shows.
"""

from __future__ import annotations

import re

from worlds.household.catalog import BASE_OBJECTS, FURNITURE, LOCATION_PRIORS, REST_RELATION
from worlds.household.families import FAMILIES

# Commonsense rooms of furniture, most likely first (general knowledge, not any apartment's layout).
FURNITURE_ROOMS = {
    "fridge": ("kitchen",), "dishwasher": ("kitchen",), "microwave": ("kitchen",), "stove": ("kitchen",),
    "kitchen_cabinet": ("kitchen",), "kitchen_counter": ("kitchen",), "coffee_maker": ("kitchen",),
    "kitchen_table": ("kitchen", "dining_room"), "cupboard": ("kitchen", "dining_room"),
    "sink": ("kitchen", "bathroom"), "sofa": ("livingroom",), "coffee_table": ("livingroom", "dining_room"),
    "tv": ("livingroom", "bedroom"), "bookshelf": ("livingroom", "home_office", "bedroom"),
    "desk": ("home_office", "livingroom", "bedroom"), "lamp": ("livingroom", "bedroom", "home_office"),
    "side_table": ("livingroom", "bedroom"), "bed": ("bedroom",), "nightstand": ("bedroom",),
    "closet": ("bedroom",), "dresser": ("bedroom",), "wardrobe": ("bedroom",),
    "bathroom_cabinet": ("bathroom",), "bathroom_counter": ("bathroom",), "washing_machine": ("bathroom", "kitchen"),
    "toilet": ("bathroom",), "shelf": ("bathroom", "livingroom"),
}

# A model that has never seen a class guesses among the usual places almost evenly.
VAGUE_PRIOR = (("kitchen_counter", 14), ("kitchen_cabinet", 13), ("kitchen_table", 13), ("fridge", 12),
               ("coffee_table", 12), ("closet", 12), ("bathroom_cabinet", 12), ("bookshelf", 12))

OPENABLE = frozenset(name for name, (props, _) in FURNITURE.items() if "CAN_OPEN" in props)
SWITCHABLE = frozenset(name for name, (props, _) in FURNITURE.items() if "HAS_SWITCH" in props)


def knows(object_class: str) -> bool:
    return object_class in BASE_OBJECTS


def location_prior(object_class: str) -> tuple[tuple[str, int], ...]:
    """Where the model expects an object class to be, most likely first."""
    if knows(object_class):
        return LOCATION_PRIORS[BASE_OBJECTS[object_class][0]]
    return VAGUE_PRIOR


def rooms_of(furniture: str) -> tuple[str, ...]:
    return FURNITURE_ROOMS.get(furniture, ("kitchen", "livingroom", "bedroom", "bathroom"))


def put_verb(target: str) -> str:
    """PutIn for containers, PutBack (VirtualHome's 'put on') for surfaces."""
    return "PutIn" if REST_RELATION.get(target, "INSIDE") == "INSIDE" else "PutBack"


def _pattern(template: str) -> re.Pattern:
    text = re.escape(template.lower()).replace(re.escape("{obj}"), r"(?P<obj>[a-z][a-z ]*?)")
    return re.compile("^" + text + "$")


# (family name, compiled sentence pattern, relation, target, state) for every phrasing it knows
GOAL_PATTERNS = [(f.name, _pattern(f.text), f.relation, f.target, f.state) for _, f in sorted(FAMILIES.items())]


def parse_goal(goal_text: str) -> list[dict]:
    """'Put the mug on the kitchen table and switch on the tv.' -> one dict per clause it understands.

    Each: {"relation": INSIDE | ON | STATE, "object": class or None, "target": class, "state": ...}.
    Clauses it cannot match are returned as {"relation": None, "text": clause}.
    """
    text = goal_text.strip().rstrip(".").strip()
    clauses = [c.strip() for c in re.split(r",\s*(?:and\s+)?|\s+and\s+", text) if c.strip()]
    out = []
    for clause in clauses:
        lowered = clause[0].lower() + clause[1:] if clause else clause
        for _, pattern, relation, target, state in GOAL_PATTERNS:
            m = pattern.match(lowered)
            if m:
                obj = m.groupdict().get("obj")
                out.append({"relation": relation, "object": obj.replace(" ", "_") if obj else None,
                            "target": target, "state": state})
                break
        else:
            out.append({"relation": None, "text": clause})
    return out
