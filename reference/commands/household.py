"""`lhref household exec|stats|show|fixtures` (docs/household.md, "CLI"); `lhref bench world` is in bench_world.py.

The outer ring around worlds/household: it reads files, turns the world's typed errors into
`CommandError` (one line on stderr, exit status 2) and prints JSON.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from reference.commands import CommandError
from reference.harness import files, progress


def register(subparsers) -> None:
    parser = subparsers.add_parser("household", help="the symbolic household world (VirtualHome-compatible)",
                                   description="Execute VirtualHome scripts, inspect the task splits and the oracle.")
    sub = parser.add_subparsers(dest="household_command", metavar="SUBCOMMAND", required=True)

    run = sub.add_parser("exec", help="execute a script on a scene graph and print the steps and final graph",
                         description="Execute VirtualHome script lines on a scene-graph JSON; stops at the first "
                                     "failing line unless --keep-going.")
    run.add_argument("--graph", help="scene-graph JSON file ({nodes, edges}), e.g. from `lhref household export`")
    run.add_argument("--script", help="script file, one '[Action] <name> (id)' per line (UTF-8)")
    run.add_argument("--jobs", help="JSON Lines file of {\"graph\": path, \"script\": path}; one result per line")
    run.add_argument("--char-id", type=files.int_arg, default=None, help="acting character node id (default: class 'character')")
    run.add_argument("--keep-going", action="store_true", help="continue after a failing line (it changes nothing)")
    run.add_argument("--summary", action="store_true",
                     help="print a short account per script (each line ok or FAIL, with the reason) instead of "
                          "JSON; the default when stdout is a terminal")
    run.set_defaults(handler=cmd_exec)

    stats = sub.add_parser("stats", help="split sizes, D_expert size and oracle success over every task",
                           description="Count the stored tasks per split and run the oracle over all of them.")
    stats.add_argument("--json", action="store_true", help="print one JSON object")
    stats.add_argument("--fixtures", default=None, help="fixtures directory (default: the repository's)")
    stats.set_defaults(handler=cmd_stats)

    show = sub.add_parser("show", help="print one task: goal, predicates, scene summary, oracle plan",
                          description="Show a stored task and the oracle's plan for it.")
    show.add_argument("--split", required=True, help="split (required): base, novel_scene, novel_object, "
                                                     "novel_task, novel_composition, scaling or training")
    show.add_argument("--difficulty", required=True, help="simple or hard (required; scaling: goals_1 .. goals_6)")
    show.add_argument("--task", type=files.int_arg, required=True, help="task index within the split (required)")
    show.add_argument("--json", action="store_true", help="print one JSON object")
    show.add_argument("--fixtures", default=None, help="fixtures directory (default: the repository's)")
    show.set_defaults(handler=cmd_show)

    export = sub.add_parser("export", help="write a task's initial scene graph as VirtualHome JSON",
                            description="Write the initial scene graph of one stored task as a VirtualHome "
                                        "scene-graph document ({nodes, edges}); it runs in `lhref household exec "
                                        "--graph` and in VirtualHome's own evolving_graph executor "
                                        "(EnvironmentGraph). The goal is not in the file (print it with "
                                        "`lhref household show`).")
    export.add_argument("--split", required=True, help="split (required): base, novel_scene, novel_object, "
                                                       "novel_task, novel_composition, scaling or training")
    export.add_argument("--difficulty", required=True, help="simple or hard (required; scaling: goals_1 .. goals_6)")
    export.add_argument("--task", type=files.int_arg, required=True, help="task index within the split (required)")
    export.add_argument("--out", required=True, help="JSON file to write (required; written whole or not at all)")
    export.add_argument("--fixtures", default=None, help="fixtures directory (default: the repository's)")
    export.set_defaults(handler=cmd_export)

    regen = sub.add_parser("fixtures", help="regenerate fixtures/tasks and fixtures/expert (or --check them)",
                           description="Write the task splits and D_expert deterministically; --check only compares.")
    regen.add_argument("--check", action="store_true", help="exit 1 if any stored file differs from a regeneration")
    regen.add_argument("--fixtures", default=None, help="fixtures directory (default: the repository's)")
    regen.set_defaults(handler=cmd_fixtures)


# --- exec -------------------------------------------------------------------------------------

def _read_json(path: str, what: str):
    try:
        return files.load_json(path, what)
    except files.InputError as exc:
        raise CommandError(str(exc)) from None


def _parse_script(script_path: str, state, graph_path: str) -> list:
    from worlds.household import ScriptError
    from worlds.household.script import parse_line, script_lines
    text = files.read_text(script_path, "script")
    lines = []
    for number, raw in script_lines(text):
        try:
            line = parse_line(raw, number)
        except ScriptError as exc:
            raise CommandError(f"{script_path}: {exc}") from exc
        except ValueError as exc:  # e.g. an id of thousands of digits: int() refuses it
            raise CommandError(f"{script_path}: line {number}: unreadable node id ({str(exc)[:60]})") from None
        for name, node_id in line.args:
            if not state.has_node(node_id):
                raise CommandError(f"{script_path}: line {number}: no node <{name}> ({node_id}) in {graph_path}")
        lines.append(line)
    return lines


def _execute(graph_path: str, script_path: str, char_id, keep_going: bool) -> dict:
    from worlds.household import GraphError, State
    from worlds.household.execute import run_lines
    document = _read_json(graph_path, "graph")
    try:
        state = State.from_dict(document, char_id)
    except GraphError as exc:
        raise CommandError(f"{graph_path}: {exc}") from exc
    except (TypeError, ValueError, KeyError, AttributeError) as exc:  # a graph of the wrong shape
        raise CommandError(f"{graph_path}: not a scene graph ({type(exc).__name__}: {str(exc)[:80]})") from None
    lines = _parse_script(script_path, state, graph_path)
    steps, final = run_lines(state, lines, keep_going)
    return {"steps": [{"line": s.line, "ok": s.ok, "reason": s.reason} for s in steps], "graph": final.to_dict()}


def _read_jobs(path: str) -> list[tuple[str, str]]:
    jobs = []
    for number, job in files.json_lines(path, "jobs file"):
        if not (isinstance(job, dict) and isinstance(job.get("graph"), str) and isinstance(job.get("script"), str)):
            raise CommandError(f"{path}: line {number}: expected {{\"graph\": path, \"script\": path}} with two "
                               "strings")
        jobs.append((job["graph"], job["script"]))
    return jobs


def summary_lines(result: dict, script_path: str) -> list[str]:
    """A short account of one execution for a person: each line's verdict, then where the character is."""
    steps = result["steps"]
    ok = sum(s["ok"] for s in steps)
    lines = [f"{script_path}: {ok} of {len(steps)} script lines executed"]
    for s in steps:
        lines.append(f"  {'ok  ' if s['ok'] else 'FAIL'} {s['line']}" + ("" if s["ok"] else f"  ({s['reason']})"))
    return lines


def _emit(result: dict, script_path: str, summary: bool) -> None:
    if summary:
        print("\n".join(summary_lines(result, script_path)))
    else:
        print(json.dumps(result, separators=(",", ":")))


def cmd_exec(args) -> int:
    summary = args.summary or sys.stdout.isatty()
    if args.jobs:
        if args.graph or args.script:
            raise CommandError("give either --jobs or --graph and --script")
        for graph_path, script_path in _read_jobs(args.jobs):
            _emit(_execute(graph_path, script_path, args.char_id, args.keep_going), script_path, summary)
        return 0
    if not (args.graph and args.script):
        raise CommandError("exec needs --graph and --script (or --jobs)")
    _emit(_execute(args.graph, args.script, args.char_id, args.keep_going), args.script, summary)
    return 0


# --- stats / show / fixtures ------------------------------------------------------------------

def _load(split: str, difficulty: str, root):
    from worlds.household.fixtures import load_tasks, task_file
    try:
        return load_tasks(split, difficulty, root)
    except FileNotFoundError as exc:
        raise CommandError(f"no task file for {split}/{difficulty} ({exc.filename}); run `lhref household fixtures`") from exc
    except (ValueError, RecursionError) as exc:  # bad JSON or bytes that are not UTF-8
        raise CommandError(f"{task_file(root, split, difficulty)}: not a task file ({type(exc).__name__}: "
                           f"{str(exc)[:80]})") from None


def _load_expert(root):
    from worlds.household.fixtures import load_expert
    try:
        return load_expert(root)
    except FileNotFoundError as exc:
        raise CommandError(f"no D_expert file ({exc.filename}); run `lhref household fixtures`") from exc
    except (ValueError, RecursionError) as exc:
        raise CommandError(f"{root}: D_expert is not readable ({type(exc).__name__}: {str(exc)[:80]})") from None


def cmd_stats(args) -> int:
    from worlds.household.fixtures import default_root, split_names
    from worlds.household.oracle import OracleError, solve
    root = Path(args.fixtures) if args.fixtures else default_root()
    sizes, success = {}, {}
    loaded = {name: _load(*name, root) for name in split_names()}  # every file read before a line is printed
    expert = len(_load_expert(root))
    for split, difficulty in split_names():
        tasks = loaded[(split, difficulty)]
        key = f"{split}/{difficulty}"
        sizes[key] = len(tasks)
        solved = 0
        for task in tasks:
            world = _task_world(task)
            try:
                solve(world.initial, list(world.goal))
                solved += 1
            except OracleError:
                pass
        success[key] = solved / len(tasks) if tasks else 0.0
        progress.line(f"{key}: {len(tasks)} tasks, oracle {solved}/{len(tasks)}")
    result = {"splits": sizes, "expert_trajectories": expert, "oracle_success": success}
    if args.json:
        print(json.dumps(result, sort_keys=False))
    else:
        for key in sizes:
            print(f"{key:28s} {sizes[key]:5d} tasks  oracle success {success[key]:.4f}")
        print(f"D_expert: {expert} trajectories")
    return 0


def _scene_summary(task: dict) -> list[str]:
    from worlds.household.generate import build_scene
    document = build_scene(task)
    names = {n["id"]: n["class_name"] for n in document["nodes"]}
    lines = [f"apartment {task['apartment']}, character starts in the {task['start_room']}"]
    for class_name, relation, dest in task["objects"]:
        lines.append(f"  {class_name} {relation.lower()} {names[dest]} ({dest})")
    if task["open"]:
        lines.append("  open: " + ", ".join(f"{names[i]} ({i})" for i in task["open"]))
    return lines


def _task(args) -> dict:
    """The stored task named by --split/--difficulty/--task (and --fixtures), checked."""
    from worlds.household.fixtures import default_root, known_split, split_names
    if not known_split(args.split, args.difficulty):
        raise CommandError(f"unknown split/difficulty {args.split}/{args.difficulty}; "
                           f"known: {', '.join(f'{s}/{d}' for s, d in split_names())}")
    tasks = _load(args.split, args.difficulty, Path(args.fixtures) if args.fixtures else default_root())
    if not 0 <= args.task < len(tasks):
        raise CommandError(f"--task must be in 0..{len(tasks) - 1} for {args.split}/{args.difficulty}")
    return tasks[args.task]


def _task_world(task: dict):
    from worlds.household import GraphError
    from worlds.household.tasks import task_world
    try:
        return task_world(task)
    except (KeyError, TypeError, ValueError, GraphError) as exc:  # a hand-edited task record
        raise CommandError(f"task {task.get('id', '?') if isinstance(task, dict) else '?'}: not a valid task record "
                           f"({type(exc).__name__}: {str(exc)[:80]})") from None


def scene_document(task: dict) -> dict:
    """The task's initial scene graph, VirtualHome's scene-graph JSON (as `State.to_dict` writes it)."""
    return _task_world(task).reset().to_dict()


def cmd_export(args) -> int:
    files.check_output_path(args.out, "--out file")
    document = scene_document(_task(args))
    files.atomic_write_text(args.out, json.dumps(document, indent=1, sort_keys=True) + "\n")
    progress.note(f"{args.out}: {len(document['nodes'])} nodes, {len(document['edges'])} edges")
    return 0


def cmd_show(args) -> int:
    from worlds.household.oracle import OracleError, solve
    task = _task(args)
    world = _task_world(task)
    try:
        trajectory = solve(world.initial, list(world.goal))
    except OracleError as exc:
        raise CommandError(f"the oracle failed on {task['id']}: {exc}") from exc
    if args.json:
        print(json.dumps({"task": task, "goal_predicates": [str(p) for p in world.goal],
                          "plan": trajectory.actions,
                          "segments": [{"subtask": s, "start": a, "end": b} for s, a, b in trajectory.segments]}))
        return 0
    print(f"task {task['id']}: {task['goal_text']}")
    print("goal: " + "; ".join(str(p) for p in world.goal))
    print("scene:")
    print("\n".join(_scene_summary(task)))
    print("oracle plan:")
    for subtask, start, end in trajectory.segments:
        print(f"  {subtask}")
        for action in trajectory.actions[start:end]:
            print(f"    {action}")
    return 0


def cmd_fixtures(args) -> int:
    from worlds.household.fixtures import check_all, default_root, render_all
    root = Path(args.fixtures) if args.fixtures else default_root()
    if args.check:
        differing = check_all(root)
        for rel in differing:
            print(f"differs: {rel}")
        return 1 if differing else 0
    rendered = sorted(render_all().items())  # everything generated before the first file is replaced
    for rel, text in rendered:
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        files.atomic_write_text(path, text)
        print(path)
    return 0
