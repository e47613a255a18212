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
from pathlib import Path
from xml.sax.saxutils import escape

from reference import metrics
from reference.commands import CommandError
from reference.commands import bench_household as household_bench

BUDGET_METHODS = ("tta", "cot", "progprompt", "llm_mcts", "global_astar", "llm_mcts_oracle")
SENSITIVITY_CORRELATIONS = ("independent", "episode")
COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22",
           "#17becf", "#000000")


def register(sub) -> None:
    """No top-level command; this module only adds benchmarks."""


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
    return (args.llm, args.model, str(args.record) if args.record else None, args.api_key_env)


def budget_rows(jobs: list[tuple], results: list[dict]) -> list[dict]:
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
    Path(args.svg).write_text(line_chart_svg(table, title), encoding="utf-8")
    if args.json:
        print(json.dumps({"rows": table, "svg": args.svg}, sort_keys=True))
        return 0
    print(f"{'method':17} {'budget':>7} {'SR':>7} {'calls':>8} {'samples':>8}")
    for r in table:
        print(f"{r['method']:17} {r['budget']:7d} {r['sr']:7.2f} {r['llm_calls']:8.1f} {r['samples']:8.1f}")
    print(f"chart: {args.svg}")
    return 0


def _sensitivity(args) -> int:
    from llm_stub.household import HORIZON_GROWTH
    from reference.harness.bench_runner import METHODS

    household_bench._check(args)
    growths = [0.0, HORIZON_GROWTH, 2 * HORIZON_GROWTH] if args.growths is None else \
        [float(g) for g in args.growths.split(",")]
    if any(not g >= 0 for g in growths):
        raise CommandError("--growths must be non-negative numbers")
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


def line_chart_svg(rows: list[dict], title: str, width: int = 720, height: int = 440) -> str:
    """SR (%) against the budget (log scale), one labelled line per method, axes, ticks and a legend."""
    left, right, top, bottom = 70, 190, 50, 60
    budgets = sorted({r["budget"] for r in rows})
    methods = list(dict.fromkeys(r["method"] for r in rows))
    import math

    lo, hi = math.log(budgets[0]), math.log(budgets[-1]) if budgets[-1] > budgets[0] else math.log(budgets[0]) + 1

    def x(b: float) -> float:
        return left + (math.log(b) - lo) / (hi - lo) * (width - left - right)

    def y(sr: float) -> float:
        return top + (100.0 - sr) / 100.0 * (height - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2:.0f}" y="24" text-anchor="middle" font-size="15">{escape(title)}</text>']
    for sr in range(0, 101, 20):
        out.append(f'<line x1="{left}" y1="{y(sr):.1f}" x2="{width - right}" y2="{y(sr):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 8}" y="{y(sr) + 4:.1f}" text-anchor="end">{sr}</text>')
    for b in budgets:
        out.append(f'<line x1="{x(b):.1f}" y1="{height - bottom}" x2="{x(b):.1f}" y2="{height - bottom + 5}" '
                   'stroke="black"/>')
        out.append(f'<text x="{x(b):.1f}" y="{height - bottom + 20}" text-anchor="middle">{b}</text>')
    out.append(f'<line x1="{left}" y1="{height - bottom}" x2="{width - right}" y2="{height - bottom}" stroke="black"/>')
    out.append(f'<line x1="{left}" y1="{top}" x2="{left}" y2="{height - bottom}" stroke="black"/>')
    out.append(f'<text x="{(left + width - right) / 2:.0f}" y="{height - 15}" text-anchor="middle">'
               'LLM-call budget per task (log scale)</text>')
    out.append(f'<text x="18" y="{(top + height - bottom) / 2:.0f}" text-anchor="middle" '
               f'transform="rotate(-90 18 {(top + height - bottom) / 2:.0f})">success rate SR (%)</text>')
    for k, method in enumerate(methods):
        colour = COLOURS[k % len(COLOURS)]
        points = sorted((r["budget"], r["sr"]) for r in rows if r["method"] == method)
        path = " ".join(f"{x(b):.1f},{y(sr):.1f}" for b, sr in points)
        out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for b, sr in points:
            out.append(f'<circle cx="{x(b):.1f}" cy="{y(sr):.1f}" r="3" fill="{colour}"/>')
        ly = top + 10 + 20 * k
        out.append(f'<line x1="{width - right + 15}" y1="{ly}" x2="{width - right + 40}" y2="{ly}" '
                   f'stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{width - right + 46}" y="{ly + 4}">{escape(method)}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"
