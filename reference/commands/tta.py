"""`lhref tta`: one TTA* episode on a household task, with the tree, each subtask's actions and the metrics."""

from __future__ import annotations

import json

from reference.commands import CommandError
from reference.harness import files

SPLITS = "base, novel_scene, novel_object, novel_task, novel_composition, training, scaling"


def register(sub) -> None:
    parser = sub.add_parser(
        "tta", help="run TTA* on one household task and explain what happened",
        description="Plan proposals -> task tree (Alg. 1) -> expansion (Alg. 2) -> execution with backtracking "
                    "(Alg. 3), each subtask solved by the LLM-proposal A* (Sec. III-B). Prints the tree, each "
                    "subtask's actions and an account in plain words. Metrics: SR (1 when every goal condition "
                    "holds at the end), GCR (share of goal conditions that hold), Exec (share of the actions sent "
                    "to the world that were executable), LLM calls, prompt chars (characters of every prompt "
                    "sent, a proxy for tokens).")
    add_task_arguments(parser)
    parser.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed, passed to every LLM request (default 0)")
    parser.add_argument("--embedding", default="hashgram-v1", choices=("hashgram-v1", "all-MiniLM-L6-v2"),
                        help="E(.) of the cost terms (default hashgram-v1; all-MiniLM-L6-v2 needs the 'embed' extra)")
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    parser.add_argument("--trace", metavar="FILE",
                        help="write every LLM call, tried action and A* expansion (and their order) to FILE "
                             "(JSON; lhref view reads it; default: none)")
    add_svg_argument(parser)
    add_html_argument(parser)
    parser.set_defaults(handler=_tta)


def add_task_arguments(parser, default_split: str = "base") -> None:
    parser.add_argument("--split", default=default_split,
                        help=f"task split: {SPLITS} (default {default_split})")
    parser.add_argument("--difficulty", default="hard",
                        help="simple or hard (default hard); the scaling split takes goals_1 .. goals_6")
    parser.add_argument("--task", type=files.int_arg, default=0, help="task index within the split (default 0)")


def add_svg_argument(parser) -> None:
    parser.add_argument("--svg", metavar="FILE",
                        help="also write the executed task tree as an SVG picture (node ids, subtasks, visit order, "
                             "outcome colours, inserted branches dashed; default: none)")


def add_html_argument(parser) -> None:
    parser.add_argument("--html", metavar="FILE",
                        help="also write the episode viewer: one self-contained HTML page that steps through the run "
                             "(Alg. 1-3, each subtask's A* open list; open it in a browser; default: none)")


def check_outputs(args) -> None:
    """Every output path is checked before the episode runs, and no two paths (the replayed recording among
    them) may be the same file."""
    outputs = {flag: getattr(args, attr, None) for flag, attr in
               (("--record", "record"), ("--trace", "trace"), ("--svg", "svg"), ("--dot", "dot"),
                ("--html", "html"))}
    from reference.harness.llm_flags import replay_input
    files.check_paths(outputs, replay_input(getattr(args, "llm", "")))


def check_task(split: str, difficulty: str, index: int) -> dict:
    """The task record, or one line saying which splits, difficulties and indices exist."""
    from reference.harness import household

    if split == "scaling" and not difficulty.startswith("goals_"):
        raise CommandError(f"the scaling split has difficulties goals_1 .. goals_6, not {difficulty!r}")
    try:
        return household.task(split, difficulty, index)
    except household.TaskError as exc:
        raise CommandError(f"{exc}; splits: {SPLITS}") from None


def run_episode(split: str, difficulty: str, index: int, seed: int, llm, embedding: str = "hashgram-v1"):
    """Load the task, run TTA* with the given (metered) LLM, return (task record, result)."""
    from reference.harness import household, progress
    from reference.tta import run_tta

    record = check_task(split, difficulty, index)
    world, state = household.agent_world(record)
    progress.note(f"embedding D_expert ({embedding}) for the cost terms ...")
    try:
        index = household.expert_index(embedding)
    except RuntimeError as exc:  # the optional embedding is not installed
        raise CommandError(str(exc)) from None
    progress.note("running TTA* ...")
    return record, run_tta(record["goal_text"], world, state, llm, index, seed)


def _tta(args) -> int:
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness.llms import build_llm
    from reference.harness.transcripts import RecordingLLM

    check_outputs(args)
    check_task(args.split, args.difficulty, args.task)
    metered = build_llm(args, ScriptedHouseholdLLM)
    llm = RecordingLLM(metered) if args.trace or args.html else metered
    record, result = run_episode(args.split, args.difficulty, args.task, args.seed, llm, args.embedding)
    metered.check()  # a failure the search absorbed is still a failure of the run, not a result
    summary = {"task": record["id"], "goal": record["goal_text"], **result.summary(),
               "llm_calls": metered.calls, "prompt_chars": metered.prompt_chars}
    if args.trace or args.html:
        trace = episode_trace(summary, result, llm.calls)
    if args.trace:
        files.atomic_write_text(args.trace, json.dumps(trace, indent=1, sort_keys=True) + "\n")
    if args.html:
        write_viewer(args.html, trace, f"TTA* on {record['id']}")
    if args.svg:
        write_tree_svg(args.svg, summary, f"TTA* on {record['id']}: {record['goal_text']}")
    if args.json:
        print(json.dumps(summary, sort_keys=True))
    else:
        print(describe(summary, result))
        print()
        print("\n".join(account(result, record)))
    return 0


def episode_trace(summary: dict, result, calls: list) -> dict:
    """What `--trace` writes and the viewer reads: the summary, every LLM call, each visit's A* events."""
    return {**summary, "llm": calls,
            "search": [{"id": r.node_id, "subtask": r.subtask, "expansions": r.expansions, "tries": r.tries,
                        "events": r.events} for r in result.runs]}


def write_viewer(path, trace: dict, title: str, where: str = "--html") -> None:
    """The episode viewer's page of a TTA* trace (`reference.pictures.viewer`); errors start with ``where``."""
    from reference.pictures.viewer import episode_page
    from reference.pictures.viewer_tta import ViewerError, tta_episode

    try:
        document = tta_episode(trace)
    except ViewerError as exc:
        raise CommandError(f"{where}: {exc}") from None
    files.atomic_write_text(path, episode_page(document, title, trace["goal"]))


def write_tree_svg(path, summary: dict, title: str) -> None:
    from reference.pictures.tree import render_tree_svg, subtask_paths
    from reference.task_tree import construct
    from reference.tree_json import tree_from_json

    visits = {v["id"]: (i + 1, v["ok"]) for i, v in enumerate(summary["visits"])}
    root = tree_from_json(summary["tree"])
    original = subtask_paths(construct(summary["plans"]))
    svg = render_tree_svg(root, title, visits, original, fold=lambda node_id, node: node_id not in visits)
    files.atomic_write_text(path, svg)


def describe(summary: dict, result) -> str:
    """The human report: goal, plans, the executed tree, each subtask's actions, the metrics.

    Nodes are named by one scheme throughout: their id in brackets (``[0.1]`` = second child of the
    first child of the root); the visit number says when Alg. 3 entered them."""
    from reference.pictures.tree import render_ascii
    from reference.tree_json import tree_from_json

    order = {v["id"]: (i + 1, v["ok"]) for i, v in enumerate(summary["visits"])}
    root = tree_from_json(summary["tree"])

    def mark(node_id, node):
        if node_id not in order:
            return f"[{node_id}] not visited: "
        number, ok = order[node_id]
        return f"[{node_id}] visit {number} {'ok' if ok else 'FAILED'}: "

    lines = [f"Task {summary['task']}: {summary['goal']}", "", "Plan proposals:"]
    lines += [f"  {i}. " + " -> ".join(p) for i, p in enumerate(summary["plans"], start=1)]
    lines += ["", "Task tree ([node id] visit number and outcome; branches never entered are folded):",
              render_ascii(root, mark, lambda node_id, node: node_id not in order)]
    lines.append("Subtasks, in visit order:")
    for number, run in enumerate(result.runs, start=1):
        lines.append(f"  visit {number} [{run.node_id}] {run.subtask}: {'ok' if run.ok else 'FAILED'} ({run.reason}; "
                     f"{run.valid}/{run.tried} tried actions executable)")
        lines += [f"      {a}" for a in run.actions]
        if not run.ok and run.tries:
            tried = [t.get("action", str(t)) if isinstance(t, dict) else str(t) for t in run.tries]
            lines.append("      actions tried: " + (", ".join(dict.fromkeys(tried)) or "none"))
    lines.append("")
    lines.append(f"SR {int(summary['success'])}  GCR {summary['gcr']:.2f}  Exec {summary['exec']:.2f}  "
                 f"LLM calls {summary['llm_calls']}  prompt chars {summary['prompt_chars']}")
    lines.append("(SR: goal reached; GCR: share of goal conditions met; Exec: share of actions sent to the world "
                 "that were executable; prompt chars: characters of all prompts sent)")
    return "\n".join(lines)


def account(result, record: dict) -> list[str]:
    """What happened, in plain words, read off the trace: subtasks run, failures and why, backtracks, the goal."""
    words = []
    done = [r for r in result.runs if r.ok]
    failed = [r for r in result.runs if not r.ok]
    words.append(f"TTA* entered {len(result.runs)} subtask(s): {len(done)} succeeded, {len(failed)} failed.")
    for run, following in zip(result.runs, result.runs[1:] + [None]):
        if run.ok:
            continue
        words.append(f"The subtask [{run.node_id}] {run.subtask} failed: its A* search stopped ({run.reason}) "
                     f"without reaching the subtask's goal, after trying {run.tried} action(s).")
        if following is None:
            words.append("No branch was left to try, so the episode ended there.")
        elif following.node_id.rpartition(".")[0] == run.node_id.rpartition(".")[0]:
            words.append(f"TTA* backtracked to the alternative branch [{following.node_id}] {following.subtask} "
                         "right beside it" + (", which succeeded." if following.ok else ", which failed too."))
        else:
            words.append(f"TTA* backtracked up the tree and continued with [{following.node_id}] "
                         f"{following.subtask}.")
    if failed:
        words.append("Subtasks completed before a backtrack were kept, not redone.")
    if result.success:
        words.append("The task was accomplished: every goal condition holds.")
    else:
        unmet = unmet_clauses(result, record)
        words.append(f"The task was not accomplished (goal conditions met: {result.gcr:.0%})."
                     + (f" Not holding: {'; '.join(unmet)}." if unmet else ""))
    return words


def unmet_clauses(result, record: dict) -> list[str]:
    """The goal predicates that do not hold in the final state (read after the episode, for the report only)."""
    from worlds.household.tasks import task_world

    world = task_world(record)
    state = result.final_state
    if state is None:  # replay the executed actions from the start to reach the final state
        state = world.reset()
        for action in result.actions:
            ok, next_state, _ = world.attempt(state, action)
            state = next_state if ok else state
    return [str(p) for p in world.goal if not p.satisfied(state)]
