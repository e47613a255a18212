"""`lhref bench dahlia-reporter`, `dahlia-reporter-calibrate` and `dahlia-sweep`: how far the DAHLIA tables can be
trusted under the scripted LLM (docs/benchmarks.md, "DAHLIA"; docs/llm-stub.md, tabletop card).

- dahlia-reporter: the perceiving reporter's verdict after every episode against ground truth at that moment, as a
  confusion table per task.
- dahlia-reporter-calibrate: the reporter's one calibration: its position tolerance (in block edges) chosen on the
  seen tasks A-J from planner-only episodes (open loop, so the states do not depend on the reporter).
- dahlia-sweep: Table III or IV while the stub's main mechanism parameter varies (no recalibration).
"""

from __future__ import annotations

import json

from reference.commands import CommandError
from reference.commands.dahlia import BENCH_ORDER, TABLE3, TABLE4, _split, bench_rates
from reference.harness import files, progress

TOLERANCE_GRID = (0.25, 0.5, 0.75, 1.0, 1.5)


def register_bench(bench_subparsers) -> None:
    rep = bench_subparsers.add_parser(
        "dahlia-reporter", help="the DAHLIA reporter's verdicts against ground truth, per task",
        description="After every episode of every run: does the reporter say done, and is the task done? "
                    "Prints a confusion table per task (TP: both done, FP: says done but is not, FN, TN).")
    _common(rep, TABLE3 + TABLE4, "full")
    rep.set_defaults(handler=_reporter)
    cal = bench_subparsers.add_parser(
        "dahlia-reporter-calibrate", help="the reporter's one calibration: its tolerance, on A-J only",
        description="Verdict accuracy on planner-only episodes of A-J for each tolerance of the grid; prints the "
                    "best (to set llm_stub/tabletop/reporter.py TOLERANCE).")
    cal.add_argument("--seeds", type=int, default=20, help="seeds per task (default 20)")
    cal.set_defaults(handler=_calibrate)
    sweep = bench_subparsers.add_parser(
        "dahlia-sweep", help="Table III/IV as the stub's novelty_power varies",
        description="Success rates of every framework for each value of the scripted LLM's main parameter "
                    "(novelty_power: 0 = the examples do not matter; 1 = calibrated), without recalibration.")
    sweep.add_argument("--table", choices=("table3", "table4"), default="table3")
    sweep.add_argument("--values", default="0,0.5,1,2", help="comma-separated novelty_power values")
    sweep.add_argument("--seeds", type=int, default=20, help="seeds per task (default 20)")
    sweep.add_argument("--json", action="store_true")
    sweep.set_defaults(handler=_sweep)


def _common(parser, tasks, variant) -> None:
    parser.add_argument("--seeds", type=int, default=20, help="seeds per task (default 20)")
    parser.add_argument("--tasks", default=",".join(tasks), help="comma-separated tasks")
    parser.add_argument("--variant", default=variant, choices=BENCH_ORDER)
    parser.add_argument("--json", action="store_true")


def _seeds(n: int) -> None:
    from reference.dahlia_examples import EXAMPLE_SEEDS
    if not 1 <= n <= EXAMPLE_SEEDS.start:
        raise CommandError(f"--seeds must be in 1..{EXAMPLE_SEEDS.start}, got {n}")


def confusion(tasks, variant: str, seeds: int, tolerance: float | None = None) -> dict[str, dict[str, int]]:
    from reference import dahlia
    from reference.harness.tabletop import TruthWorld, plan_interface, tabletop_env
    from llm_stub.tabletop import ScriptedTabletopLLM
    from reference.llm import MeteredLLM
    table = {}
    for task in tasks:
        cells = {"tp": 0, "fp": 0, "fn": 0, "tn": 0}
        for seed in range(seeds):
            env = tabletop_env(task, seed)
            world = TruthWorld(env)
            llm = MeteredLLM(ScriptedTabletopLLM(reporter_tolerance=tolerance))
            result = dahlia.run_dahlia(world, plan_interface(env.api), llm, dahlia.VARIANTS[variant],
                                       dahlia.Config(seed=seed))
            for episode, truth in zip(result.episodes, world.truth):
                says = bool(episode.report and episode.report.get("success"))
                cells[("t" if says == truth else "f") + ("p" if says else "n")] += 1
        table[task] = cells
    return table


def _reporter(args) -> int:
    _seeds(args.seeds)
    tasks = _split(args.tasks, TABLE3 + TABLE4, "task")
    table = confusion(tasks, args.variant, args.seeds)
    if args.json:
        print(json.dumps({"variant": args.variant, "seeds": args.seeds, "confusion": table}, sort_keys=True))
        return 0
    print(f"reporter verdicts after every episode, {args.variant}, seeds 0-{args.seeds - 1}")
    print(f"{'task':5s} {'TP':>4s} {'FP':>4s} {'FN':>4s} {'TN':>4s} {'accuracy':>9s}")
    for task, c in table.items():
        total = sum(c.values())
        print(f"{task:5s} {c['tp']:4d} {c['fp']:4d} {c['fn']:4d} {c['tn']:4d} {100.0 * (c['tp'] + c['tn']) / total:8.0f}%")
    return 0


def _calibrate(args) -> int:
    _seeds(args.seeds)
    best = None
    for tolerance in TOLERANCE_GRID:
        table = confusion(TABLE3, "planner-only", args.seeds, tolerance)
        right = sum(c["tp"] + c["tn"] for c in table.values())
        total = sum(sum(c.values()) for c in table.values())
        progress.line(f"tolerance {tolerance}: accuracy {100.0 * right / total:.1f}% over {total} verdicts")
        if best is None or right > best[0]:
            best = (right, tolerance)
    print(json.dumps({"tolerance": best[1]}))
    return 0


def _sweep(args) -> int:
    from llm_stub.tabletop import Mechanism, ScriptedTabletopLLM
    from reference.harness.llms import CheckedLLM
    _seeds(args.seeds)
    values = files.number_list(args.values, "--values")
    tasks = TABLE3 if args.table == "table3" else TABLE4
    out = {}
    for value in values:
        factory = lambda v=value: CheckedLLM(ScriptedTabletopLLM(mechanism=Mechanism(novelty_power=v)))  # noqa: E731
        rates = bench_rates(tasks, BENCH_ORDER, args.seeds, llm_factory=factory)
        out[str(value)] = {v: round(sum(rates[v].values()) / len(tasks), 1) for v in BENCH_ORDER}
        progress.line(f"novelty_power {value}: " + ", ".join(f"{v} {out[str(value)][v]:.1f}" for v in BENCH_ORDER))
    if args.json:
        print(json.dumps({"table": args.table, "seeds": args.seeds, "mean_sr": out}, sort_keys=True))
        return 0
    print(f"{args.table}: mean SR (%) over its tasks, seeds 0-{args.seeds - 1}, by novelty_power")
    print(f"{'power':>6s}" + "".join(f"{v:>14s}" for v in BENCH_ORDER) + "   order (best first)")
    for value, row in out.items():
        order = " > ".join(sorted(BENCH_ORDER, key=lambda v: (-row[v], BENCH_ORDER.index(v))))
        print(f"{value:>6s}" + "".join(f"{row[v]:14.1f}" for v in BENCH_ORDER) + f"   {order}")
    return 0
