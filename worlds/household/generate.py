"""Seeded generators: apartments with objects placed by commonsense priors, and tasks.

Every random choice comes from `rng_for(seed, component)`, a `random.Random` seeded by SHA-256 of
the seed and a fixed component name, so output is identical under any PYTHONHASHSEED. Iteration
over data is always in a fixed (declared or sorted) order.

A task record is compact JSON: the apartment name, the object placements, the furniture that
starts open, the start room, and the goal. `build_scene(task)` rebuilds the full VirtualHome
scene graph from it, deterministically (ids: character 1, rooms from 2, furniture from 10,
objects from 100 in record order). The record order of the objects is a seeded shuffle of goal
objects and distractors together (its own stream, `ids:<task id>`), so an object's id says nothing
about whether the goal names it (`FIXTURE_VERSION` 2; in version 1 the goal objects came first, in
goal order, and held ids 100, 101, ...).
"""

from __future__ import annotations

import hashlib
import random

from .catalog import ALL_OBJECTS, FURNITURE, LOCATION_PRIORS, REST_RELATION
from .families import FAMILIES, Family
from .layouts import ALL_APARTMENTS

CHARACTER_ID = 1
FIRST_ROOM_ID = 2
FIRST_FURNITURE_ID = 10
FIRST_OBJECT_ID = 100
OPEN_PROBABILITY = 0.1  # a container left open now and then
FIXTURE_VERSION = 2  # of the stored task records (fixtures/tasks/VERSION); 2: object ids shuffled


def stable_seed(*parts) -> int:
    digest = hashlib.sha256("\x1f".join(str(p) for p in parts).encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big")


def rng_for(seed, component: str) -> random.Random:
    return random.Random(stable_seed(seed, component))


# --- apartments -------------------------------------------------------------------------------

def furniture_ids(apartment: str) -> list[tuple[int, str, int]]:
    """(furniture id, class, room id) for an apartment, in layout order."""
    out = []
    next_id = FIRST_FURNITURE_ID
    for room_index, (_, furniture) in enumerate(ALL_APARTMENTS[apartment]):
        for class_name in furniture:
            out.append((next_id, class_name, FIRST_ROOM_ID + room_index))
            next_id += 1
    return out


def room_ids(apartment: str) -> list[tuple[int, str]]:
    return [(FIRST_ROOM_ID + i, room) for i, (room, _) in enumerate(ALL_APARTMENTS[apartment])]


def _node(node_id: int, class_name: str, category: str, properties, states) -> dict:
    return {"id": node_id, "class_name": class_name, "category": category,
            "properties": list(properties), "states": list(states), "prefab_name": None, "bounding_box": None}


def build_scene(task: dict) -> dict:
    """The VirtualHome scene-graph document of a task record."""
    apartment = task["apartment"]
    rooms = room_ids(apartment)
    room_by_class = {name: node_id for node_id, name in rooms}
    furniture = furniture_ids(apartment)
    room_of_furniture = {fid: rid for fid, _, rid in furniture}
    opened = set(task.get("open", ()))
    nodes = [_node(CHARACTER_ID, "character", "Characters", (), ())]
    edges = [{"from_id": CHARACTER_ID, "relation_type": "INSIDE", "to_id": room_by_class[task["start_room"]]}]
    for node_id, name in rooms:
        nodes.append(_node(node_id, name, "Rooms", (), ("CLEAN",)))
    for fid, class_name, rid in furniture:
        properties, states = FURNITURE[class_name]
        if fid in opened:
            states = tuple("OPEN" if s == "CLOSED" else s for s in states)
        nodes.append(_node(fid, class_name, "Furniture", properties, states))
        edges.append({"from_id": fid, "relation_type": "INSIDE", "to_id": rid})
    for offset, (class_name, relation, dest) in enumerate(task["objects"]):
        oid = FIRST_OBJECT_ID + offset
        nodes.append(_node(oid, class_name, "Props", ALL_OBJECTS[class_name][1], ("CLEAN",)))
        edges.append({"from_id": oid, "relation_type": relation, "to_id": dest})
        edges.append({"from_id": oid, "relation_type": "INSIDE", "to_id": room_of_furniture[dest]})
        edges.append({"from_id": oid, "relation_type": "CLOSE", "to_id": dest})
        edges.append({"from_id": dest, "relation_type": "CLOSE", "to_id": oid})
    return {"nodes": nodes, "edges": edges}


# --- placing objects --------------------------------------------------------------------------

def place_object(rng: random.Random, object_class: str, furniture: list, avoid=()) -> tuple[str, int]:
    """Sample where an object lies: a location class from its commonsense prior (restricted to the
    furniture present), then an instance of it. `avoid` lists furniture ids it must not be at."""
    present = {}
    for fid, class_name, _ in furniture:
        if fid not in avoid:
            present.setdefault(class_name, []).append(fid)
    prior = [(loc, w) for loc, w in LOCATION_PRIORS[ALL_OBJECTS[object_class][0]] if loc in present]
    if not prior:
        raise ValueError(f"no place for {object_class}")
    location = rng.choices([loc for loc, _ in prior], weights=[w for _, w in prior])[0]
    return REST_RELATION[location], rng.choice(present[location])


def placeable(object_class: str, apartment: str) -> bool:
    present = {c for _, c, _ in furniture_ids(apartment)}
    return any(loc in present for loc, _ in LOCATION_PRIORS[ALL_OBJECTS[object_class][0]])


# --- tasks ------------------------------------------------------------------------------------

def _feasible(family: Family, apartment: str, objects: tuple) -> list:
    """Object classes this family can ask for here (empty list for state families if feasible)."""
    present = {c for _, c, _ in furniture_ids(apartment)}
    if family.target not in present:
        return None
    if family.relation == "STATE":
        return []
    candidates = [o for o in objects if ALL_OBJECTS[o][0] in family.kinds and placeable(o, apartment)]
    return candidates or None


def _goal_text(parts: list[str]) -> str:
    text = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return text[0].upper() + text[1:] + "."


def make_task(task_id: str, seed, apartments: tuple, objects: tuple, families: tuple, n_goals: int) -> dict:
    """Sample one task: apartment, `n_goals` goals from distinct families and subjects, goal
    objects and distractors placed by the priors; no goal holds in the initial scene."""
    rng = rng_for(seed, f"task:{task_id}")
    apartment = rng.choice(sorted(apartments))
    furniture = furniture_ids(apartment)
    usable = [(f, c) for f in families if (c := _feasible(FAMILIES[f], apartment, objects)) is not None]
    picked, used_objects, goals, texts = [], [], [], []
    pool = list(usable)
    while len(picked) < n_goals and pool:
        family_name, candidates = pool.pop(rng.randrange(len(pool)))
        family = FAMILIES[family_name]
        if family.relation == "STATE":
            goals.append({"kind": "STATE", "subject": family.target, "state": family.state})
            texts.append(family.text)
        else:
            free = [c for c in candidates if c not in used_objects]
            if not free:
                continue
            obj = rng.choice(free)
            used_objects.append(obj)
            goals.append({"kind": family.relation, "subject": obj, "target": family.target})
            texts.append(family.text.format(obj=obj.replace("_", " "), target=family.target.replace("_", " ")))
        picked.append(family_name)
    if len(picked) < n_goals:
        raise ValueError(f"{task_id}: only {len(picked)} feasible goals in {apartment}")
    distractor_pool = [o for o in objects if o not in used_objects and placeable(o, apartment)]
    distractors = rng.sample(distractor_pool, min(len(distractor_pool), rng.randint(3, 7)))
    placements = []
    for obj in used_objects + distractors:
        goal = next((g for g in goals if g["subject"] == obj), None)
        avoid = [fid for fid, c, _ in furniture if goal is not None and c == goal["target"]]
        relation, dest = place_object(rng, obj, furniture, avoid)
        placements.append([obj, relation, dest])
    rng_for(seed, f"ids:{task_id}").shuffle(placements)  # ids independent of the goal (and of its order)
    opened = [fid for fid, c, _ in furniture if "CAN_OPEN" in FURNITURE[c][0] and rng.random() < OPEN_PROBABILITY]
    start_room = rng.choice([name for _, name in room_ids(apartment)])
    return {"id": task_id, "apartment": apartment, "start_room": start_room, "objects": placements,
            "open": opened, "families": picked, "goal": goals, "goal_text": _goal_text(texts)}
