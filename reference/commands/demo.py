"""`lhref demo`: TTA* Fig. 2 end to end on the task tree: construct, expand, execute with backtracking."""

from __future__ import annotations

import json
from pathlib import Path

from reference import examples
from reference.task_tree import (
    Status,
    construct,
    execute,
    expand,
    failure_prone_types,
    find_failures,
    leftmost_path,
)
from reference.tree_format import node_ids, render_ascii, render_dot, tree_to_json


def register(sub) -> None:
    parser = sub.add_parser(
        "demo", help="TTA* Fig. 2: build, expand and execute a task tree with backtracking",
        description="Builds a task tree from three plan proposals (TTA* Alg. 1), gives the failure-prone "
                    "Acquire nodes alternative branches (Alg. 2) and executes it depth first with backtracking "
                    "(Alg. 3) in a scripted world where the plate is on the table, not in the fridge.")
    parser.add_argument("--json", action="store_true", help="print the trace as one JSON object instead of text")
    parser.add_argument("--dot", type=Path, metavar="FILE", help="also write the executed tree as Graphviz DOT")
    parser.set_defaults(handler=_demo)


def _demo(args) -> int:
    root = construct(examples.PLANS)  # Alg. 1
    constructed = tree_to_json(root)
    is_failure_prone = failure_prone_types(examples.FAILURE_PRONE_TYPES)
    targets: list = []
    find_failures(root, targets, is_failure_prone)
    original = {id(node) for _, node in _walk(root)}
    target_ids = [node_ids(root)[id(t)] for t in targets]  # ids on the constructed tree, as in the vectors
    expand(root, is_failure_prone, lambda t: examples.alternatives_for(t.subtask, leftmost_path(t)))  # Alg. 2
    result = execute(root, lambda node: examples.outcome(node.subtask))  # Alg. 3
    ids = node_ids(root)
    order = {id(node): (i + 1, ok) for i, (node, ok) in enumerate(zip(result.visits, result.outcomes))}

    if args.dot:
        args.dot.write_text(render_dot(root, lambda node_id, node: _dot_label(node, order)), encoding="utf-8")
    if args.json:
        print(json.dumps({
            "task": examples.TASK, "plans": examples.PLANS, "constructed": constructed,
            "targets": target_ids, "expanded": tree_to_json(root),
            "visits": [ids[id(n)] for n in result.visits], "outcomes": result.outcomes,
            "status": result.status.value,
        }, indent=2, sort_keys=True))
        return 0

    print(f"Task: {examples.TASK}\n")
    print("Plan proposals (three planners):")
    for i, plan in enumerate(examples.PLANS, start=1):
        print(f"  {i}. " + " -> ".join(plan))
    print("\nTask tree (Alg. 1: identical prefixes merged):")
    print(render_ascii(construct(examples.PLANS)))
    print(f"Failure-prone nodes (type {', '.join(examples.FAILURE_PRONE_TYPES)}): "
          + ", ".join(f"{t.subtask} [{i}]" for t, i in zip(targets, target_ids)))
    print("\nExpanded and executed tree (Alg. 2 + Alg. 3; [visit#] outcome, + marks an inserted branch):")
    print(render_ascii(root, lambda node_id, node: _annotation(node, order, original)))
    print("Visit order:")
    for i, (node, ok) in enumerate(zip(result.visits, result.outcomes), start=1):
        print(f"  {i:2d}. {'ok  ' if ok else 'FAIL'} {node.subtask}  [{ids[id(node)]}]")
    print(f"\nStatus: {result.status.value}" + (
        f" (the plate was on the {examples.PLATE_LOCATION}; completed subtasks were kept across backtracks)"
        if result.status is Status.SUCCESS else ""))
    return 0


def _walk(root):
    stack = [root]
    while stack:
        node = stack.pop()
        yield node.subtask, node
        stack.extend(node.children())


def _annotation(node, order, original) -> str:
    mark = "" if id(node) in original else "+ "
    if id(node) not in order:
        return f"{mark}[  ] ---- "
    number, ok = order[id(node)]
    return f"{mark}[{number:2d}] {'ok  ' if ok else 'FAIL'} "


def _dot_label(node, order) -> str:
    if node.subtask is None:
        return "(root)"
    if id(node) not in order:
        return node.subtask
    number, ok = order[id(node)]
    return f"{number}. {node.subtask} ({'ok' if ok else 'FAIL'})"
