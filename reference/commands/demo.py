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


# A hard Base task on which the scripted LLM's first guess of where the plate is fails and the tree
# recovers through an alternative branch (tests/test_cli.py checks that this still holds).
DEMO_TASK = ("base", "hard", 16)


def register(sub) -> None:
    parser = sub.add_parser(
        "demo", help="a full TTA* episode that recovers through an alternative branch (--fig2: the task tree alone)",
        description="Runs TTA* on a hard household task with the scripted LLM: three planners' proposals are "
                    "merged into a task tree (Alg. 1), failure-prone Acquire nodes get alternative branches "
                    "(Alg. 2), and the tree is executed depth first with backtracking (Alg. 3), each subtask "
                    "solved by the LLM-proposal A* (Sec. III-B). With --fig2, the task-tree algorithms alone on "
                    "the paper's Fig. 2 example, in a scripted world where the plate is on the table.")
    parser.add_argument("--fig2", action="store_true", help="the Fig. 2 task-tree example alone (no world, no LLM)")
    from reference.harness.llms import add_llm_arguments
    add_llm_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the trace as one JSON object instead of text")
    parser.add_argument("--dot", type=Path, metavar="FILE", help="also write the executed tree as Graphviz DOT")
    parser.set_defaults(handler=_demo)


def _demo(args) -> int:
    return _fig2(args) if args.fig2 else _episode(args)


def _episode(args) -> int:
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.commands import CommandError
    from reference.commands.tta import describe, run_episode
    from reference.harness.llms import build_llm
    from reference.llm import LLMError
    from reference.tree_format import tree_from_json

    try:
        llm = build_llm(args, ScriptedHouseholdLLM)
        record, result = run_episode(*DEMO_TASK, seed=0, llm=llm)
    except LLMError as exc:
        raise CommandError(str(exc)) from None
    summary = {"task": record["id"], "goal": record["goal_text"], **result.summary(),
               "llm_calls": llm.calls, "prompt_chars": llm.prompt_chars}
    story = recovery_story(result)
    if args.dot:
        order = {v["id"]: i + 1 for i, v in enumerate(summary["visits"])}
        root = tree_from_json(summary["tree"])
        args.dot.write_text(render_dot(root, lambda node_id, node: node.subtask if node_id not in order else
                                       f"{order[node_id]}. {node.subtask}"), encoding="utf-8")
    if args.json:
        print(json.dumps({**summary, "story": story}, sort_keys=True))
        return 0
    print(describe(summary, result))
    print()
    print("\n".join(story))
    return 0


def recovery_story(result) -> list[str]:
    """What happened, in plain words, read off the trace."""
    words = []
    for failed, following in zip(result.runs, result.runs[1:]):
        if failed.ok:
            continue
        words.append(f"The subtask {failed.subtask} failed: its A* search stopped ({failed.reason}) without reaching "
                     f"the subtask's goal.")
        if following.node_id.rpartition(".")[0] == failed.node_id.rpartition(".")[0]:
            words.append(f"TTA* backtracked to the alternative branch {following.subtask} right beside it"
                         + (", which succeeded." if following.ok else ", which failed too."))
        else:
            words.append(f"TTA* backtracked up the tree and continued with {following.subtask}.")
    words.append("Subtasks completed before a backtrack were kept, not redone. " +
                 ("The task was accomplished: every goal condition holds." if result.success else
                  f"The task was not accomplished (goal conditions met: {result.gcr:.0%})."))
    return words


def _fig2(args) -> int:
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
