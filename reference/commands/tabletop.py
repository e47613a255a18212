"""`lhref tabletop scene|render|oracle` and `lhref bench tabletop`: the 2D tabletop world on the command line.

The world is `worlds.tabletop` (LoHoRavens frame, DAHLIA Table I API, tasks A-J
and G1-G10 of DAHLIA Fig. 3); see docs/tabletop.md.
"""

from __future__ import annotations

import json
import statistics
import time

from reference.commands import CommandError
from reference.harness import files, progress

BENCH_SEEDS = 5


def register(subparsers) -> None:
    parser = subparsers.add_parser("tabletop", help="the 2D pymunk tabletop: render scenes, run the task oracles",
                                   description="The LoHoRavens-style tabletop world with DAHLIA's API.")
    sub = parser.add_subparsers(dest="tabletop_command", metavar="SUBCOMMAND", required=True)

    scene = sub.add_parser("scene", help="print a task's instruction and what the camera sees",
                           description="Print the instruction, its parameters and the camera's structured view "
                                       "of TASK under SEED (--after-oracle: after the scripted oracle ran).")
    scene.add_argument("--task", required=True, help="task label (required): A-J or G1-G10")
    scene.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed (default 0)")
    scene.add_argument("--after-oracle", action="store_true", help="show the scene after the oracle")
    scene.add_argument("--json", action="store_true", help="print machine-readable JSON")
    scene.set_defaults(handler=_scene)

    render = sub.add_parser("render", help="write a top-down PNG of a task's scene",
                            description="Write the initial scene of TASK under SEED as a PNG "
                                        "(--after-oracle: the scene after the scripted oracle ran).")
    render.add_argument("--task", required=True, help="task label (required): A-J or G1-G10")
    render.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed (default 0)")
    render.add_argument("--out", required=True, help="PNG file to write (required); a labelled SVG (legend of names "
                                                                   "and ids, stack levels, the task) goes beside it")
    render.add_argument("--after-oracle", action="store_true", help="render the final scene after the oracle")
    render.set_defaults(handler=_render)

    oracle = sub.add_parser("oracle", help="run each task's scripted oracle over seeds and report success",
                            description="Run the scripted oracle of each task on seeds 0..N-1 and print the "
                                        "success rate and the final state hash of every seed.")
    oracle.add_argument("--tasks", default="all", help="'all' (the default) or a comma-separated list such as A,B,G1")
    oracle.add_argument("--seeds", type=files.int_arg, default=50, help="number of seeds per task (default 50)")
    oracle.add_argument("--json", action="store_true", help="print machine-readable JSON")
    oracle.set_defaults(handler=_oracle)


def register_bench(bench_subparsers) -> None:
    bench = bench_subparsers.add_parser("tabletop", help="milliseconds per put_first_on_second, settling included",
                                        description=f"Time every put_first_on_second of the oracles of all tasks "
                                                    f"on seeds 0..{BENCH_SEEDS - 1} and print the median.")
    bench.add_argument("--json", action="store_true", help="print machine-readable JSON")
    bench.set_defaults(handler=_bench)


def _tasks(spec: str) -> list[str]:
    from worlds.tabletop import TASK_NAMES
    if spec == "all":
        return list(TASK_NAMES)
    names = [s.strip() for s in spec.split(",") if s.strip()]
    unknown = [n for n in names if n not in TASK_NAMES]
    if not names or unknown:
        raise CommandError(f"unknown task {', '.join(unknown) or repr(spec)}; expected 'all' or some of "
                           f"{','.join(TASK_NAMES)}")
    return names


def _env(task: str, seed: int):
    from reference.harness.tabletop import tabletop_env
    return tabletop_env(task, seed)


def _episode(args):
    """The environment of --task/--seed, after the oracle when --after-oracle is given."""
    _tasks(args.task)
    if args.seed < 0:
        raise CommandError(f"--seed must be non-negative, got {args.seed}")
    env = _env(args.task, args.seed)
    if args.after_oracle:
        env.run_oracle()
    return env


def _scene(args) -> int:
    env = _episode(args)
    report = {"task": args.task, "seed": args.seed, "instruction": env.instruction,
              "params": env.episode.params, "scene": env.scene()}
    if args.json:
        print(json.dumps(report, sort_keys=True))
        return 0
    print(env.instruction)
    if report["params"]:
        print("parameters: " + ", ".join(f"{k} = {v}" for k, v in sorted(report["params"].items())))
    for obj in report["scene"]["objects"]:
        x, y, z = obj["position"]
        print(f"  {obj['name']:40s} at ({x:.3f}, {y:.3f}, {z:.3f}) level {obj['level']}")
    return 0


def _render(args) -> int:
    write_render(args.out, lambda: _episode(args), f"tabletop {args.task} seed {args.seed}")
    return 0


def write_render(out, make_env, title: str) -> None:
    """The PNG at ``out`` (what the reporter sees) and a labelled SVG beside it (for people)."""
    from pathlib import Path

    from reference.pictures.scene import render_scene_svg

    out = Path(out)
    if out.suffix.lower() == ".svg":
        raise CommandError(f"{out}: give the PNG's path; the labelled SVG is written beside it as {out.stem}.svg")
    svg = out.with_suffix(".svg")
    files.check_output_path(out, "render file")
    files.check_output_path(svg, "render file's SVG")
    env = make_env()
    files.atomic_write_bytes(out, env.render_png())
    files.atomic_write_text(svg, render_scene_svg(env.scene()["objects"], env.instruction, title))


def _oracle(args) -> int:
    tasks = _tasks(args.tasks)
    if args.seeds < 1:
        raise CommandError(f"--seeds must be at least 1, got {args.seeds}")
    report = {}
    for task in tasks:
        hashes, successes = [], 0
        for seed in range(args.seeds):
            env = _env(task, seed)
            env.run_oracle()
            successes += env.success()
            hashes.append(env.state_hash())
        report[task] = {"success_rate": successes / args.seeds, "state_hashes": hashes}
        progress.line(f"{task}: {successes}/{args.seeds}")
    if args.json:
        print(json.dumps(report, sort_keys=False))
    else:
        for task, row in report.items():
            print(f"{task:4s} success {row['success_rate']:.2f}")
    return 0


def _bench(args) -> int:
    from worlds.tabletop import TASK_NAMES
    timings: list[float] = []
    for task in TASK_NAMES:
        for seed in range(BENCH_SEEDS):
            env = _env(task, seed)
            api = env.api
            put = api.put_first_on_second

            def timed(obj1, obj2, _put=put):
                start = time.perf_counter()
                _put(obj1, obj2)
                timings.append((time.perf_counter() - start) * 1000.0)
            api.put_first_on_second = timed
            env.run_oracle()
    result = {"median_ms_per_put": round(statistics.median(timings), 3)}
    if args.json:
        print(json.dumps(result))
    else:
        print(f"median {result['median_ms_per_put']} ms per put over {len(timings)} puts")
    return 0
