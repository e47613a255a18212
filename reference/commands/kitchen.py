"""`lhref kitchen scene|run`: the kitchen subtasks of DAHLIA Table V on the command line (docs/tabletop.md).

`scene` prints a subtask's instruction and the camera's view (blocks, fixtures with
their joint readings, the kettle); `run` runs DAHLIA's loop on one subtask and seed
and scores ground truth afterwards. `lhref bench table5` is in `table5.py`.
"""

from __future__ import annotations

import contextlib
import json

from reference.commands import CommandError
from reference.commands.table5 import CALVIN, FRANKA
from reference.commands.dahlia import episode_account, plural
from reference.dahlia_variants import MAX_EPISODES, VARIANTS
from reference.harness import files
from reference.harness.llm_flags import replay_input


def register(subparsers) -> None:
    parser = subparsers.add_parser("kitchen", help="the CALVIN / Franka Kitchen subtasks of DAHLIA Table V",
                                   description="Articulated fixtures on the tabletop and the twelve subtasks of "
                                               "DAHLIA Table V.")
    sub = parser.add_subparsers(dest="kitchen_command", metavar="SUBCOMMAND", required=True)
    scene = sub.add_parser("scene", help="print a subtask's instruction and what the camera sees",
                           description="Print the instruction and the camera's view of TASK under SEED.")
    _common(scene)
    scene.add_argument("--after-oracle", action="store_true", help="show the scene after the scripted oracle")
    scene.add_argument("--render", metavar="PNG", help="also write the scene as a PNG, with a labelled SVG beside it "
                                                    "(default: none)")
    scene.set_defaults(handler=_scene)
    run = sub.add_parser("run", help="run DAHLIA's planner/reporter loop on one subtask",
                         description="DAHLIA Sec. III on a kitchen subtask; ground truth is scored after the loop.")
    _common(run)
    run.add_argument("--variant", default="full", choices=sorted(VARIANTS), help="framework (default full)")
    run.add_argument("--max-episodes", type=files.int_arg, default=MAX_EPISODES,
                     help=f"most planner/reporter episodes before giving up (default {MAX_EPISODES})")
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(run)
    run.add_argument("--render", metavar="DIR", help="write before/after PNGs of every episode into DIR, built aside "
                                                   "and moved in when the run ends (default: none)")
    run.set_defaults(handler=_run)


KITCHEN_TASKS = CALVIN + FRANKA


def _common(parser) -> None:
    parser.add_argument("--task", required=True, help="subtask (required): " + ", ".join(KITCHEN_TASKS))
    parser.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _scene(args) -> int:
    from reference.commands.tabletop import write_render
    from reference.harness.kitchen import kitchen_env

    def scene_env():
        env = kitchen_env(args.task, args.seed)
        if args.after_oracle:
            env.run_oracle()
        return env

    if args.render:
        write_render(args.render, scene_env, f"kitchen {args.task} seed {args.seed}")
    env = scene_env()
    data = {"task": args.task, "seed": args.seed, "instruction": env.instruction, "params": env.episode.params,
            "success": env.success(), "scene": env.scene()}
    if args.json:
        print(json.dumps(data, sort_keys=True))
        return 0
    print(f"{args.task} seed {args.seed}: {env.instruction}")
    for rec in data["scene"]["objects"]:
        extra = {k: rec[k] for k in ("q", "limits", "on", "held") if k in rec}
        print(f"  {rec['name']:40s} at {rec['position']}" + (f"  {extra}" if extra else ""))
    print(f"success: {data['success']}")
    return 0


def _run(args) -> int:
    from reference import dahlia
    from reference.harness.kitchen import kitchen_env, run_episode
    from reference.harness.tabletop import make_llm
    if args.max_episodes < 1:
        raise CommandError(f"--max-episodes must be at least 1, got {args.max_episodes}")
    kitchen_env(args.task, args.seed)  # bad task / seed: one-line error before anything runs
    files.check_paths({"--record": args.record, "--render": args.render}, replay_input(args.llm),
                      folders=frozenset({"--render"}))
    llm = make_llm(args.llm, args.model, args.record, args.api_key_env, args.llm_timeout,
                   text_only=args.llm_text_only)
    with contextlib.ExitStack() as stack:
        render = stack.enter_context(files.StagedDir(args.render)) if args.render else None
        result, success, env = run_episode(args.task, args.seed, args.variant, llm,
                                           dahlia.Config(max_episodes=args.max_episodes, seed=args.seed),
                                           render_dir=render)
        llm.check()  # a dead server or a replay miss is an error, not a failed episode
    if args.json:
        print(json.dumps({"task": args.task, "seed": args.seed, "variant": args.variant,
                          "instruction": env.instruction, "success": success,
                          "reported_success": result.reported_success,
                          "episodes": [e.as_dict() for e in result.episodes], "llm_calls": llm.calls}, sort_keys=True))
        return 0
    print(f"{args.task} seed {args.seed} ({args.variant}): {env.instruction}")
    for i, e in enumerate(result.episodes, start=1):
        print("\n" + "\n".join(episode_account(i, e)))
    print(f"\nground truth: task {'done' if success else 'not done'} "
          f"(the reporter said {'done' if result.reported_success else 'not done'}); {plural(llm.calls, 'LLM call')}")
    return 0
