"""`lhref bench table5` and `lhref bench kitchen-oracle`: DAHLIA Table V on our kitchen scenes.

Table V reports SR per CALVIN and Franka Kitchen subtask for DAHLIA (planner-only)
and DAHLIA (ours, the full loop). We run both variants with the scripted LLM over
seeds 0..N-1 and score ground truth (`KitchenEnv.success()`) after the loop ends.
`kitchen-oracle` measures the scripted oracle skills on the same scenes.
"""

from __future__ import annotations

import json

from reference.commands import CommandError
from reference.harness import progress

CALVIN = ("lift_block", "rotate_block", "turn_on_switch", "open_slide_door", "open_drawer")
FRANKA = ("microwave", "kettle", "light", "top_burner", "bottom_burner", "slider_cabinet", "hinge_cabinet")
SUITES = {"calvin": CALVIN, "franka_kitchen": FRANKA}
VARIANTS = {"planner_only": "planner-only", "full": "full"}  # JSON key -> dahlia variant
# DAHLIA Table V (SR %): (planner-only, ours)
PAPER = {"lift_block": (100, 100), "rotate_block": (94, 98), "turn_on_switch": (96, 100), "open_slide_door": (100, 100),
         "open_drawer": (100, 100), "microwave": (98, 100), "kettle": (100, 100), "light": (98, 100),
         "top_burner": (90, 96), "bottom_burner": (90, 98), "slider_cabinet": (100, 100), "hinge_cabinet": (96, 98)}


def register_bench(bench_subparsers) -> None:
    bench = bench_subparsers.add_parser(
        "table5", help="DAHLIA Table V: SR per CALVIN / Franka Kitchen subtask, planner-only vs full",
        description="Success rate over seeds 0..N-1 for each subtask of DAHLIA Table V, planner-only and full, "
                    "scripted LLM, scored on the final state.")
    bench.add_argument("--seeds", type=int, default=50, help="seeds per subtask (default 50)")
    bench.add_argument("--tasks", default=",".join(CALVIN + FRANKA), help="comma-separated subtasks (default all)")
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(bench)
    bench.add_argument("--json", action="store_true", help='print {"calvin": {task: {"planner_only": sr, "full": sr}}, '
                                                           '"franka_kitchen": {...}}')
    bench.add_argument("--svg", metavar="FILE", help="also write a bar chart of SR per subtask, ours beside the "
                                                     "paper's (default: none)")
    bench.set_defaults(handler=_table5)
    oracle = bench_subparsers.add_parser(
        "kitchen-oracle", help="SR of the scripted oracle skills on the Table V subtasks",
        description="Runs each subtask's oracle (public kitchen API only) on seeds 0..N-1 and prints its SR (%).")
    oracle.add_argument("--seeds", type=int, default=50, help="seeds per subtask (default 50)")
    oracle.add_argument("--json", action="store_true", help="print {task: sr}")
    oracle.set_defaults(handler=_oracle)


def _tasks(spec: str) -> list[str]:
    allowed = CALVIN + FRANKA
    items = [s.strip() for s in spec.split(",") if s.strip()]
    bad = [s for s in items if s not in allowed]
    if not items or bad:
        raise CommandError(f"unknown subtask {', '.join(bad) or repr(spec)}; expected some of {','.join(allowed)}")
    return [t for t in allowed if t in items]


def _check_seeds(seeds: int) -> None:
    if seeds < 1:
        raise CommandError(f"--seeds must be at least 1, got {seeds}")


def table5_rates(tasks, seeds: int, report=None, llm_factory=None) -> dict:
    """{"calvin": {task: {"planner_only": sr, "full": sr}}, "franka_kitchen": {...}} over seeds 0..seeds-1 (SR %)."""
    from reference.harness.kitchen import run_episode
    from reference.harness.tabletop import make_llm
    llm_factory = llm_factory or (lambda: make_llm("scripted"))
    result: dict[str, dict] = {}
    estimate = progress.Estimate(sum(t in tasks for names in SUITES.values() for t in names) * len(VARIANTS) * seeds)
    for suite, names in SUITES.items():
        for task in (t for t in names if t in tasks):
            cell = {}
            for key, variant in VARIANTS.items():
                wins = sum(run_episode(task, seed, variant, llm_factory())[1] for seed in range(seeds))
                cell[key] = round(100.0 * wins / seeds, 1)
                if report:
                    report(f"{variant} {task}: {wins}/{seeds} ({estimate.step(seeds)})")
            result.setdefault(suite, {})[task] = cell
    return result


def _table5(args) -> int:
    _check_seeds(args.seeds)
    tasks = _tasks(args.tasks)
    from reference.harness import files
    from reference.harness.llm_flags import replay_input
    files.check_paths({"--record": args.record, "--svg": args.svg}, replay_input(args.llm))
    from reference.harness.tabletop import make_llm
    make_llm(args.llm, args.model, None, args.api_key_env, args.llm_timeout,
             text_only=args.llm_text_only)  # a bad --llm: one line before anything runs
    from reference.harness.llms import CheckedFactory
    # every episode's LLM is checked before the next starts and before a progress line: a dead server or a
    # replay miss ends the command with one line instead of being scored as failed episodes
    factory = CheckedFactory(lambda: make_llm(args.llm, args.model, args.record, args.api_key_env, args.llm_timeout,
                                              text_only=args.llm_text_only))

    def report(line: str) -> None:
        factory.check()
        progress.line(line)

    rates = table5_rates(tasks, args.seeds, report, factory)
    factory.check()
    if args.svg:
        from reference.pictures.charts import grouped_bar_chart
        cells = {task: cell for suite in rates.values() for task, cell in suite.items()}
        names = list(cells)
        series = [(f"{v} (ours)", [cells[t][k] for t in names]) for k, v in VARIANTS.items()]
        series += [(f"{v} (paper)", [float(PAPER[t][i]) for t in names]) for i, v in enumerate(VARIANTS.values())]
        files.atomic_write_text(args.svg, grouped_bar_chart(names, series, f"DAHLIA Table V: SR per subtask over "
                                                                           f"{args.seeds} seed(s)",
                                                            "success rate (%)", "subtask"))
    if args.json:
        print(json.dumps(rates, sort_keys=True))
        return 0
    print(f"SR (%) over {args.seeds} seeds, LLM {args.llm}; DAHLIA Table V in brackets")
    for suite, cells in rates.items():
        print(f"{'CALVIN' if suite == 'calvin' else 'Franka Kitchen':18s}{'planner-only':>16s}{'full':>12s}")
        for task, cell in cells.items():
            po, full = PAPER[task]
            print(f"  {task:16s}{cell['planner_only']:>10.0f} [{po:>3d}]{cell['full']:>6.0f} [{full:>3d}]")
        mean = {k: sum(c[k] for c in cells.values()) / len(cells) for k in VARIANTS}
        print(f"  {'overall':16s}{mean['planner_only']:>10.2f}{'':6s}{mean['full']:>6.2f}")
    return 0


def _oracle(args) -> int:
    _check_seeds(args.seeds)
    from worlds.tabletop.kitchen_env import KitchenEnv
    rates = {}
    for task in CALVIN + FRANKA:
        wins = 0
        for seed in range(args.seeds):
            env = KitchenEnv()
            env.reset(task, seed)
            env.run_oracle()
            wins += env.success()
        rates[task] = round(100.0 * wins / args.seeds, 1)
    if args.json:
        print(json.dumps(rates, sort_keys=True))
    else:
        for task, sr in rates.items():
            print(f"{task:16s}{sr:6.1f}")
    return 0
