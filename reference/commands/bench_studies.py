"""`lhref bench budget | sensitivity`: the household cost comparison and the stub-assumption study.

- budget: each method on one split with each task's LLM-call budget capped at each value (every
  request counts one, whatever it asks for; `reference.harness.metering`); SR and mean calls and
  samples per cap, and an SVG chart of SR against the cap.
- sensitivity: every method on hard Base across the scripted LLM's two free assumptions, the
  goal-reading correlation and the horizon growth (docs/llm-stub.md), so a conclusion can be
  checked for whether it survives them.
Jobs run through `bench_household.run_jobs`: the figures do not depend on `--workers`.
"""

from __future__ import annotations

import json
import math

from reference.commands import CommandError
from reference.commands import bench_household as household_bench
from reference.harness import files

BUDGET_METHODS = ("tta", "cot", "progprompt", "llm_mcts", "global_astar", "llm_mcts_oracle")
SENSITIVITY_CORRELATIONS = ("independent", "episode")


def _positive_ints(text: str) -> list[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise CommandError(f"--budgets must be comma-separated integers, not {text!r}") from None
    if not values or any(v < 1 for v in values):
        raise CommandError("--budgets needs at least one value, each at least 1")
    return sorted(set(values))


def register_bench(bench) -> None:
    p = bench.add_parser("budget", help="SR and LLM calls of each household method under capped LLM-call budgets, "
                                        "with an SVG chart")
    household_bench._common(p, seeds=1)
    p.add_argument("--split", default="base", help="split (default base)")
    p.add_argument("--difficulty", default="hard", help="difficulty (default hard)")
    p.add_argument("--budgets", default="25,50,100,200,400", help="LLM-call caps per task (default 25,50,100,200,400)")
    p.add_argument("--svg", default="budget.svg", help="where to write the chart (default budget.svg)")
    p.set_defaults(handler=_budget)
    p = bench.add_parser("sensitivity", help="every household method on hard Base across the stub's goal-reading "
                                             "correlation and horizon growth")
    household_bench._common(p, seeds=1)
    p.add_argument("--growths", default=None, help="horizon growth values (default: 0, calibrated, 2 x calibrated)")
    p.set_defaults(handler=_sensitivity)


def _known(split: str, difficulty: str) -> None:
    from reference.harness import household

    try:
        household.tasks(split, difficulty)
    except household.TaskError as exc:
        raise CommandError(str(exc)) from None


def _tasks(split, difficulty, limit):
    from reference.harness import household

    count = len(household.tasks(split, difficulty))
    return range(min(count, limit) if limit else count)


def _llm_spec(args) -> tuple:
    return household_bench.llm_spec(args)


def budget_rows(jobs: list[tuple], results: list[dict]) -> list[dict]:
    from reference import metrics
    groups: dict[tuple, list[dict]] = {}
    for job, result in zip(jobs, results):
        groups.setdefault((job[0], job[5]), []).append(result)
    return [{"method": m, "budget": b, "sr": round(100.0 * metrics.mean([float(r["success"]) for r in rs]), 2),
             "llm_calls": round(metrics.mean([float(r["llm_calls"]) for r in rs]), 2),
             "samples": round(metrics.mean([float(r["samples"]) for r in rs]), 2)} for (m, b), rs in groups.items()]


def _budget(args) -> int:
    household_bench._check(args)
    _known(args.split, args.difficulty)
    caps = _positive_ints(args.budgets)
    jobs = [(m, args.split, args.difficulty, i, seed, cap) for m in BUDGET_METHODS for cap in caps
            for i in _tasks(args.split, args.difficulty, args.limit) for seed in range(args.seeds)]
    table = budget_rows(jobs, household_bench.run_jobs(jobs, args.workers, _llm_spec(args)))
    title = f"SR against the LLM-call budget per task ({args.split}/{args.difficulty})"
    files.atomic_write_text(args.svg, budget_chart(table, title))
    if args.json:
        print(json.dumps({"rows": table, "svg": args.svg}, sort_keys=True))
        return 0
    print(f"{'method':17} {'budget':>7} {'SR':>7} {'calls':>8} {'samples':>8}")
    for r in table:
        print(f"{r['method']:17} {r['budget']:7d} {r['sr']:7.2f} {r['llm_calls']:8.1f} {r['samples']:8.1f}")
    print(f"chart: {args.svg}")
    return 0


def _sensitivity(args) -> int:
    from reference import metrics
    from llm_stub.household.error_model import HORIZON_GROWTH
    from reference.harness.bench_runner import METHODS

    household_bench._check(args)
    growths = [0.0, HORIZON_GROWTH, 2 * HORIZON_GROWTH] if args.growths is None else \
        files.number_list(args.growths, "--growths")
    jobs = [(m, "base", "hard", i, seed, None, c, g) for m in METHODS for c in SENSITIVITY_CORRELATIONS
            for g in growths for i in _tasks("base", "hard", args.limit) for seed in range(args.seeds)]
    results = household_bench.run_jobs(jobs, args.workers, _llm_spec(args))
    groups: dict[tuple, list[dict]] = {}
    for job, result in zip(jobs, results):
        groups.setdefault((job[0], job[6], job[7]), []).append(result)
    table = [{"method": m, "correlation": c, "horizon_growth": g,
              "sr": round(100.0 * metrics.mean([float(r["success"]) for r in rs]), 2),
              "llm_calls": round(metrics.mean([float(r["llm_calls"]) for r in rs]), 2)}
             for (m, c, g), rs in groups.items()]
    if args.json:
        print(json.dumps({"rows": table}, sort_keys=True))
        return 0
    print(f"{'method':20} {'correlation':12} {'growth':>7} {'SR':>7} {'calls':>8}")
    for r in table:
        print(f"{r['method']:20} {r['correlation']:12} {r['horizon_growth']:7.3f} {r['sr']:7.2f} {r['llm_calls']:8.1f}")
    return 0


def budget_chart(rows: list[dict], title: str) -> str:
    """SR (%) against the budget on a log scale, one labelled line per method."""
    from reference.pictures.charts import line_chart
    budgets = sorted({r["budget"] for r in rows})
    methods = list(dict.fromkeys(r["method"] for r in rows))
    sr = {(r["method"], r["budget"]): r["sr"] for r in rows}
    series = [(m, [sr[m, b] for b in budgets]) for m in methods]
    return line_chart(series, [math.log2(b) for b in budgets], title, "success rate SR (%)",
                      "LLM-call budget per task (log scale)", [str(b) for b in budgets])
