"""What the scripted household LLM knows before it reads a prompt: its own "pre-training", as data.

Nothing here is read from the household world: the tables are the model's commonsense, written
for it and documented in docs/llm-stub.md ("What it knows"). They are close to the world's
sampling priors (both describe ordinary homes) but deliberately not equal: other weights, places
the world never uses (a plate in the sink, milk in the microwave), places it does not think of.

- `OBJECT_KINDS`: the everyday object classes it has seen, by kind. A class outside this table is
  "novel": it guesses the kind from general word roots (`WORD_KINDS`) and then trusts the kind's
  prior only half (mixed with `VAGUE_PRIOR`); with no root it has only the vague prior.
- `LOCATION_PRIORS`: where each kind usually is, most likely first.
- `FURNITURE_ROOMS`, `OPENABLE`, `SURFACES`: which room furniture is in, what opens, what one puts
  things on (everything else one puts things in).
- `BASE_PHRASINGS`: the household goal sentences it has seen often (the base task families); a
  clause in another phrasing is read by general patterns (`GENERAL_PATTERNS`), which it gets wrong
  more often (`llm_stub.household.P_GENERAL_MISREAD`).
It never sees the apartment: only what a prompt's observation shows.
"""

from __future__ import annotations

import re
from functools import lru_cache

# The object classes it knows, by kind (its own list; a model knows what a plate is).
OBJECT_KINDS = {
    "plate": "tableware", "bowl": "tableware", "mug": "tableware", "wine_glass": "tableware",
    "cutlery_fork": "tableware", "salmon": "cold_food", "chicken": "cold_food", "milk": "cold_food",
    "juice": "cold_food", "pudding": "cold_food", "chips": "dry_food", "cereal": "dry_food",
    "cupcake": "dry_food", "bread_slice": "dry_food", "apple": "fruit", "bananas": "fruit",
    "clothes_shirt": "clothes", "clothes_pants": "clothes", "towel": "toiletry", "soap": "toiletry",
    "toothbrush": "toiletry", "book": "leisure", "remote_control": "leisure", "cellphone": "leisure",
    "pillow": "leisure",
}

# Word roots from which it guesses the kind of a class it has not seen (general knowledge of words).
WORD_KINDS = (
    ("glass", "tableware"), ("dish", "tableware"), ("cup", "tableware"), ("spoon", "tableware"),
    ("clothes", "clothes"), ("jacket", "clothes"), ("sock", "clothes"),
    ("soap", "toiletry"), ("sponge", "toiletry"), ("shampoo", "toiletry"),
    ("cake", "dry_food"), ("cracker", "dry_food"), ("cookie", "dry_food"),
    ("magazine", "leisure"), ("newspaper", "leisure"),
)

# Where things usually are, by kind: its commonsense, most likely first (weights are relative).
LOCATION_PRIORS = {
    "tableware": (("kitchen_cabinet", 50), ("dishwasher", 20), ("kitchen_table", 15), ("kitchen_counter", 10),
                  ("cupboard", 5), ("sink", 5)),
    "cold_food": (("fridge", 80), ("kitchen_counter", 10), ("kitchen_table", 5), ("microwave", 5)),
    "dry_food": (("kitchen_cabinet", 45), ("kitchen_counter", 25), ("cupboard", 15), ("kitchen_table", 15)),
    "fruit": (("kitchen_table", 35), ("kitchen_counter", 30), ("fridge", 30), ("coffee_table", 5)),
    "clothes": (("closet", 45), ("wardrobe", 20), ("dresser", 20), ("bed", 10), ("washing_machine", 5)),
    "toiletry": (("bathroom_cabinet", 50), ("bathroom_counter", 35), ("sink", 10), ("shelf", 5)),
    "leisure": (("coffee_table", 30), ("bookshelf", 30), ("sofa", 15), ("desk", 10), ("nightstand", 10),
                ("side_table", 5)),
}

# A model that has never seen a class guesses among the usual places almost evenly.
VAGUE_PRIOR = (("kitchen_counter", 14), ("kitchen_cabinet", 13), ("kitchen_table", 13), ("fridge", 12),
               ("coffee_table", 12), ("closet", 12), ("bathroom_cabinet", 12), ("bookshelf", 12))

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

# Furniture one opens before putting something in or taking something out.
OPENABLE = frozenset({"fridge", "dishwasher", "microwave", "kitchen_cabinet", "stove", "nightstand", "closet",
                      "dresser", "bathroom_cabinet", "washing_machine", "cupboard", "wardrobe"})
# Furniture one puts things on (PutBack, VirtualHome's "put on"); anything else one puts things in.
SURFACES = frozenset({"kitchen_counter", "kitchen_table", "sofa", "coffee_table", "bookshelf", "desk", "bed",
                      "bathroom_counter", "side_table", "shelf"})

# Goal phrasings it has seen many times: (sentence, relation, target, state).
BASE_PHRASINGS = (
    ("put the {obj} in the fridge", "INSIDE", "fridge", None),
    ("put the {obj} in the dishwasher", "INSIDE", "dishwasher", None),
    ("put the {obj} in the microwave", "INSIDE", "microwave", None),
    ("put the {obj} away in the kitchen cabinet", "INSIDE", "kitchen_cabinet", None),
    ("put the {obj} on the kitchen table", "ON", "kitchen_table", None),
    ("put the {obj} in the closet", "INSIDE", "closet", None),
    ("put the {obj} in the bathroom cabinet", "INSIDE", "bathroom_cabinet", None),
    ("bring the {obj} to the coffee table", "ON", "coffee_table", None),
    ("switch on the tv", "STATE", "tv", "ON"),
)

# General sentence shapes for phrasings it has not seen: (regex, relation, state).
GENERAL_PATTERNS = (
    (re.compile(r"^(?:switch|turn) on the (?P<target>[a-z][a-z ]*)$"), "STATE", "ON"),
    (re.compile(r"^put the (?P<obj>[a-z][a-z ]*?) (?:away )?in(?:to|side)? the (?P<target>[a-z][a-z ]*)$"),
     "INSIDE", None),
    (re.compile(r"^(?:put|place|bring) the (?P<obj>[a-z][a-z ]*?) (?:on(?:to)?|to) the (?P<target>[a-z][a-z ]*)$"),
     "ON", None),
)

# What it confuses a target with when it misreads an unfamiliar phrasing (similar names and uses).
NEAR_TARGETS = {
    "washing_machine": "dishwasher", "bookshelf": "shelf", "kitchen_counter": "kitchen_table",
    "bathroom_counter": "bathroom_cabinet", "lamp": "tv", "shelf": "bookshelf", "kitchen_table": "kitchen_counter",
    "bathroom_cabinet": "bathroom_counter", "dishwasher": "kitchen_cabinet", "tv": "lamp",
}


def kind_of(object_class: str) -> str | None:
    """The kind it knows, else the kind it guesses from a word root, else None."""
    if object_class in OBJECT_KINDS:
        return OBJECT_KINDS[object_class]
    return next((kind for root, kind in WORD_KINDS if root in object_class), None)


def knows(object_class: str) -> bool:
    return object_class in OBJECT_KINDS


def location_prior(object_class: str) -> tuple[tuple[str, int], ...]:
    """Where the model expects an object class to be, most likely first."""
    if knows(object_class):
        return LOCATION_PRIORS[OBJECT_KINDS[object_class]]
    kind = kind_of(object_class)
    if kind is None:
        return VAGUE_PRIOR
    mixed: dict[str, float] = {}  # half trust in a guessed kind: its prior mixed with the vague one
    for table in (LOCATION_PRIORS[kind], VAGUE_PRIOR):
        total = sum(w for _, w in table)
        for place, w in table:
            mixed[place] = mixed.get(place, 0.0) + 50.0 * w / total
    ranked = sorted(mixed.items(), key=lambda pw: (-pw[1], pw[0]))
    return tuple((p, max(1, round(w))) for p, w in ranked)


def siblings(object_class: str) -> list[str]:
    """Other classes it knows of the same kind (all it knows when it cannot tell the kind)."""
    kind = kind_of(object_class)
    return sorted(c for c, k in OBJECT_KINDS.items() if c != object_class and (kind is None or k == kind))


def rooms_of(furniture: str) -> tuple[str, ...]:
    return FURNITURE_ROOMS.get(furniture, ("kitchen", "livingroom", "bedroom", "bathroom"))


def put_verb(target: str) -> str:
    """PutIn for containers, PutBack (VirtualHome's 'put on') for surfaces."""
    return "PutBack" if target in SURFACES else "PutIn"


def _pattern(template: str) -> re.Pattern:
    text = re.escape(template.lower()).replace(re.escape("{obj}"), r"(?P<obj>[a-z][a-z ]*?)")
    return re.compile("^" + text + "$")


KNOWN_PATTERNS = [(_pattern(text), relation, target, state) for text, relation, target, state in BASE_PHRASINGS]


def _clause(relation: str, obj: str | None, target: str, state: str | None, general: bool) -> dict:
    return {"relation": relation, "object": obj.replace(" ", "_") if obj else None,
            "target": target.replace(" ", "_"), "state": state, "general": general}


def parse_goal(goal_text: str) -> list[dict]:
    """'Put the mug on the kitchen table and switch on the tv.' -> one dict per clause it reads.

    Each: {"relation": INSIDE | ON | STATE, "object": class or None, "target": class, "state": ...,
    "general": read by a general pattern (an unfamiliar phrasing)}. Clauses it cannot read at all
    are returned as {"relation": None, "text": clause}.
    """
    return [dict(clause) for clause in _parse_goal(goal_text)]  # fresh dicts: callers may change them


@lru_cache(maxsize=1024)  # every sample of every request reads the goal again: parse each text once
def _parse_goal(goal_text: str) -> tuple[dict, ...]:
    text = goal_text.strip().rstrip(".").strip()
    clauses = [c.strip() for c in re.split(r",\s*(?:and\s+)?|\s+and\s+", text) if c.strip()]
    out = []
    for clause in clauses:
        lowered = clause.lower()
        known = next(((m, r, t, s) for p, r, t, s in KNOWN_PATTERNS if (m := p.match(lowered))), None)
        if known:
            m, relation, target, state = known
            out.append(_clause(relation, m.groupdict().get("obj"), target, state, False))
            continue
        general = next(((m, r, s) for p, r, s in GENERAL_PATTERNS if (m := p.match(lowered))), None)
        if general:
            m, relation, state = general
            out.append(_clause(relation, m.groupdict().get("obj"), m.group("target"), state, True))
        else:
            out.append({"relation": None, "text": clause})
    return tuple(out)
