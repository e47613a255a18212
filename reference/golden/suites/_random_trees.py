"""Seeded random inputs for the task_tree suites, in the household vocabulary of TTA* Fig. 2.

Plan lists share prefixes the way several planners agreeing on a trunk do; the
case name seeds the stream, so a case's input never changes when others are added.
"""

from __future__ import annotations

from reference.rng import seeded_rng
from reference.task_tree import construct, expand, failure_prone_types, find_failures
from reference.tree_json import node_ids, tree_from_json, tree_to_json

ROOMS = ["kitchen", "bedroom", "bathroom", "living_room"]
OBJECTS = ["plate", "cup", "apple", "towel", "book", "milk"]
PLACES = ["fridge", "cabinet", "table", "sink", "counter", "dishwasher", "shelf"]
APPLIANCES = ["microwave", "stove", "tv", "lamp"]


def _subtask(rng) -> str:
    kind = rng.choice(["Navigate", "Acquire", "Acquire", "Place", "Open", "SwitchOn"])
    if kind == "Navigate":
        return f"Navigate({rng.choice(ROOMS)})"
    if kind == "Acquire":
        return f"Acquire({rng.choice(OBJECTS)}, {rng.choice(PLACES)})"
    if kind == "Place":
        return f"Place({rng.choice(OBJECTS)}, {rng.choice(PLACES)})"
    if kind == "Open":
        return f"Open({rng.choice(PLACES)})"
    return f"SwitchOn({rng.choice(APPLIANCES)})"


def _plans(rng, max_plans: int) -> list[list[str]]:
    plans: list[list[str]] = []
    for _ in range(rng.randint(1, max_plans)):
        if plans and rng.random() < 0.75:  # agree with an earlier planner up to a point, then diverge
            base = rng.choice(plans)
            plan = base[: rng.randint(0, len(base))]
        else:
            plan = []
        plan += [_subtask(rng) for _ in range(rng.randint(0, 5))]
        plans.append(plan)
    return plans


def plan_list(name: str) -> list[list[str]]:
    return _plans(seeded_rng(name, "plans"), max_plans=7)


def expansion_input(name: str) -> tuple[dict, list[str], dict[str, list[list[str]]]]:
    rng = seeded_rng(name, "expansion")
    root = construct(_plans(rng, max_plans=4))
    types = ["Acquire"] if rng.random() < 0.7 else ["Acquire", "Open"]
    targets: list = []
    find_failures(root, targets, failure_prone_types(types))
    ids = node_ids(root)
    alternatives: dict[str, list[list[str]]] = {}
    for target in targets:
        if rng.random() < 0.25:
            continue  # the LLM offered nothing for this one
        alts = []
        for _ in range(rng.randint(1, 3)):
            roll = rng.random()
            if roll < 0.15:
                alts.append([target.subtask])  # duplicates the target: skipped by expand
            elif roll < 0.3 and alts:
                alts.append(list(alts[-1]))  # duplicate alternative: skipped
            else:
                alts.append([_subtask(rng) for _ in range(rng.randint(1, 3))])
        alternatives[ids[id(target)]] = alts
    return tree_to_json(root), types, alternatives


def execution_input(name: str) -> tuple[dict, dict[str, bool]]:
    rng = seeded_rng(name, "outcomes")
    tree, types, alternatives = expansion_input(name)
    root = tree_from_json(tree)
    ids = node_ids(root)
    expand(root, failure_prone_types(types), lambda node: alternatives.get(ids[id(node)], []))
    expanded = tree_to_json(root)
    outcomes: dict[str, bool] = {}
    stack = [("", expanded)]
    while stack:
        node_id, node = stack.pop()
        for i, child in enumerate(node["children"]):
            child_id = str(i) if node_id == "" else f"{node_id}.{i}"
            outcomes[child_id] = rng.random() < 0.65
            stack.append((child_id, child))
    return expanded, dict(sorted(outcomes.items()))
