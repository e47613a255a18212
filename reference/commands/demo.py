"""`lhref demo`: TTA* Fig. 2 end to end on the task tree: construct, expand, execute with backtracking."""

from __future__ import annotations

import json

from reference.commands import CommandError
from reference.harness import files


# A hard Base task on which the scripted LLM's first guess of where the wine glass is fails and the tree
# recovers through an alternative branch (tests/test_cli.py checks that this still holds).
DEMO_TASK = ("base", "hard", 36)


def register(sub) -> None:
    parser = sub.add_parser(
        "demo", help="a full TTA* episode that recovers through an alternative branch (--fig2: the task tree alone)",
        description="Runs TTA* on a hard household task with the scripted LLM: three planners' proposals are "
                    "merged into a task tree (Alg. 1), failure-prone Acquire nodes get alternative branches "
                    "(Alg. 2), and the tree is executed depth first with backtracking (Alg. 3), each subtask "
                    "solved by the LLM-proposal A* (Sec. III-B). With --fig2, the task-tree algorithms alone on "
                    "the paper's Fig. 2 example, in a scripted world where the plate is on the table. Metrics: SR "
                    "(goal reached), GCR (share of goal conditions met), Exec (share of the actions sent to the world "
                    "that were executable), prompt chars (characters of every prompt sent).")
    parser.add_argument("--fig2", action="store_true", help="the Fig. 2 task-tree example alone (no world, no LLM)")
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print the trace as one JSON object instead of text")
    parser.add_argument("--dot", metavar="FILE",
                        help="also write the executed tree as Graphviz DOT (default: none)")
    from reference.commands.tta import add_html_argument, add_svg_argument
    add_svg_argument(parser)
    add_html_argument(parser)
    parser.set_defaults(handler=_demo)


def _demo(args) -> int:
    if args.fig2 and args.html:
        raise CommandError("--html shows a TTA* episode with its A* searches; --fig2 has none (use --svg)")
    return _fig2(args) if args.fig2 else _episode(args)


def _episode(args) -> int:
    from reference.pictures.tree import render_dot
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.commands.tta import (account, check_outputs, describe, episode_trace, run_episode, write_tree_svg,
                                        write_viewer)
    from reference.harness.llms import build_llm
    from reference.harness.transcripts import RecordingLLM
    from reference.tree_json import tree_from_json

    check_outputs(args)
    llm = build_llm(args, ScriptedHouseholdLLM)
    recording = RecordingLLM(llm)
    record, result = run_episode(*DEMO_TASK, seed=0, llm=recording if args.html else llm)
    llm.check()  # a failure the search absorbed is still a failure of the run, not a result
    summary = {"task": record["id"], "goal": record["goal_text"], **result.summary(),
               "llm_calls": llm.calls, "prompt_chars": llm.prompt_chars}
    story = account(result, record)
    if args.html:
        write_viewer(args.html, episode_trace(summary, result, recording.calls), f"lhref demo: TTA* on {record['id']}")
    if args.dot:
        order = {v["id"]: i + 1 for i, v in enumerate(summary["visits"])}
        root = tree_from_json(summary["tree"])
        files.atomic_write_text(args.dot, render_dot(root, lambda node_id, node: _episode_label(node_id, node, order)))
    if args.svg:
        write_tree_svg(args.svg, summary, f"lhref demo: TTA* on {record['id']}: {record['goal_text']}")
    if args.json:
        print(json.dumps({**summary, "story": story}, sort_keys=True))
        return 0
    print(describe(summary, result))
    print()
    print("\n".join(story))
    return 0


def _episode_label(node_id: str, node, order: dict) -> str:
    text = "(root)" if node.subtask is None else f"[{node_id}] {node.subtask}"
    return f"visit {order[node_id]}: {text}" if node_id in order else text


def _fig2(args) -> int:
    from reference import fig2
    from reference.pictures.tree import render_ascii, render_dot
    from reference.task_tree import Status, construct, execute, expand, failure_prone_types, find_failures, leftmost_path
    from reference.tree_json import node_ids, tree_to_json
    from reference.commands.tta import check_outputs
    check_outputs(args)
    root = construct(fig2.PLANS)  # Alg. 1
    constructed = tree_to_json(root)
    is_failure_prone = failure_prone_types(fig2.FAILURE_PRONE_TYPES)
    targets: list = []
    find_failures(root, targets, is_failure_prone)
    original = {id(node) for _, node in _walk(root)}
    target_ids = [node_ids(root)[id(t)] for t in targets]  # ids on the constructed tree, as in the vectors
    expand(root, is_failure_prone, lambda t: fig2.alternatives_for(t.subtask, leftmost_path(t)))  # Alg. 2
    result = execute(root, lambda node: fig2.outcome(node.subtask))  # Alg. 3
    ids = node_ids(root)
    order = {id(node): (i + 1, ok) for i, (node, ok) in enumerate(zip(result.visits, result.outcomes))}

    if args.dot:
        files.atomic_write_text(args.dot, render_dot(root, lambda node_id, node: _dot_label(node, order)))
    if args.svg:
        from reference.pictures.tree import render_tree_svg
        visits = {ids[id(node)]: (number, ok) for node_id, node in _walk(root) if id(node) in order
                  for number, ok in [order[id(node)]]}
        inserted = {id(node) for _, node in _walk(root)} - original
        files.atomic_write_text(args.svg, render_tree_svg(root, f"TTA* Fig. 2: {fig2.TASK}", visits,
                                                          _paths_except(root, inserted)))
    if args.json:
        print(json.dumps({
            "task": fig2.TASK, "plans": fig2.PLANS, "constructed": constructed,
            "targets": target_ids, "expanded": tree_to_json(root),
            "visits": [ids[id(n)] for n in result.visits], "outcomes": result.outcomes,
            "status": result.status.value,
        }, indent=2, sort_keys=True))
        return 0

    print(f"Task: {fig2.TASK}\n")
    print("Plan proposals (three planners):")
    for i, plan in enumerate(fig2.PLANS, start=1):
        print(f"  {i}. " + " -> ".join(plan))
    print("\nTask tree (Alg. 1: identical prefixes merged):")
    print(render_ascii(construct(fig2.PLANS)))
    print(f"Failure-prone nodes (type {', '.join(fig2.FAILURE_PRONE_TYPES)}; ids on the tree above, before "
          "insertion shifts its siblings): "
          + ", ".join(f"[{i}] {t.subtask}" for t, i in zip(targets, target_ids)))
    print("\nExpanded and executed tree (Alg. 2 + Alg. 3; [node id], visit number and outcome; + marks an inserted "
          "branch):")
    print(render_ascii(root, lambda node_id, node: _annotation(node_id, node, order, original)))
    print("Visit order:")
    for i, (node, ok) in enumerate(zip(result.visits, result.outcomes), start=1):
        print(f"  visit {i:2d}: [{ids[id(node)]}] {'ok  ' if ok else 'FAIL'} {node.subtask}")
    print(f"\nStatus: {result.status.value}" + (
        f" (the plate was on the {fig2.PLATE_LOCATION}; completed subtasks were kept across backtracks)"
        if result.status is Status.SUCCESS else ""))
    return 0


def _paths_except(root, excluded: set) -> set[tuple]:
    """Subtask paths of the nodes not in ``excluded`` (ids of inserted nodes): the constructed tree's paths."""
    from reference.pictures.tree import subtask_paths
    paths, stack = set(), [((), root)]
    while stack:
        path, node = stack.pop()
        if id(node) not in excluded:
            paths.add(path)
        stack.extend((path + (child.subtask,), child) for child in node.children())
    return paths or subtask_paths(root)


def _walk(root):
    stack = [root]
    while stack:
        node = stack.pop()
        yield node.subtask, node
        stack.extend(node.children())


def _annotation(node_id: str, node, order, original) -> str:
    mark = "" if id(node) in original else "+ "
    if id(node) not in order:
        return f"{mark}[{node_id}] not visited: "
    number, ok = order[id(node)]
    return f"{mark}[{node_id}] visit {number} {'ok  ' if ok else 'FAIL'} "


def _dot_label(node, order) -> str:
    if node.subtask is None:
        return "(root)"
    if id(node) not in order:
        return node.subtask
    number, ok = order[id(node)]
    return f"{number}. {node.subtask} ({'ok' if ok else 'FAIL'})"
