"""`lhref bench table1 | table2 | brittleness | scaling`: every household method under one world, LLM and budget.

Jobs (method, split, difficulty, task index, seed) are listed in a fixed order, cut into contiguous
chunks for `--workers` processes and reassembled in order, so the figures do not depend on the
worker count or PYTHONHASHSEED (wall times aside). Budgets: `reference.baselines.episode`.
"""

from __future__ import annotations

import json
import math
import time

from reference.harness import progress

TABLE1_METHODS = ("tta", "cot", "progprompt", "llm_mcts", "llm_mcts_oracle")
TABLE1_SPLITS = (("base", "simple"), ("base", "hard"), ("novel_scene", "simple"), ("novel_scene", "hard"),
                 ("novel_object", "simple"), ("novel_object", "hard"), ("novel_task", "simple"),
                 ("novel_task", "hard"), ("novel_composition", "hard"))
TABLE2_METHODS = ("tta", "global_astar", "global_astar_oracle", "max", "freq", "g_only", "h_only")
SCALING_METHODS = ("tta", "cot", "progprompt", "llm_mcts", "global_astar")
CHUNKS_PER_WORKER = 64


def _common(parser, seeds: int = 3) -> None:
    parser.add_argument("--seeds", type=int, default=seeds, help=f"episode seeds 0..N-1 (default {seeds})")
    parser.add_argument("--limit", type=int, default=None, help="first N tasks of each split (default: all)")
    parser.add_argument("--workers", type=int, default=1,
                        help="worker processes, at most the CPU count (default 1; results do not depend on it)")
    parser.add_argument("--json", action="store_true", help='print {"rows": [...]}')
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(parser)


def _svg_option(parser) -> None:
    parser.add_argument("--svg", default=None, help="also write a bar chart of SR per method and split "
                                                    "(default: none)")


def register_bench(bench) -> None:
    p = bench.add_parser("table1", help="TTA* Table I: tta, cot, progprompt, llm_mcts on every split")
    _common(p)
    _svg_option(p)
    p.set_defaults(handler=_table1)
    p = bench.add_parser("table2", help="TTA* Table II: the ablations on hard Base")
    _common(p)
    _svg_option(p)
    p.set_defaults(handler=_table2)
    p = bench.add_parser("brittleness", help="TTA* Fig. 3 / Eq. 10 per method, with an SVG bar chart")
    _common(p)
    p.add_argument("--svg", default="brittleness.svg", help="where to write the chart (default brittleness.svg)")
    p.set_defaults(handler=_brittleness)
    p = bench.add_parser("calibration", help="the stub's calibration run: CoT on the Base split (docs/llm-stub.md)")
    _common(p, seeds=1)
    p.set_defaults(handler=_calibration)
    p = bench.add_parser("scaling", help="goals 1..6: success, LLM calls, expansions, wall time; SVG line plot")
    _common(p, seeds=1)
    p.add_argument("--svg", default="scaling.svg", help="where to write the plot (default scaling.svg)")
    p.set_defaults(handler=_scaling)


def _check(args) -> None:
    from reference.commands import CommandError

    if args.seeds < 1:
        raise CommandError("--seeds must be at least 1")
    if args.limit is not None and args.limit < 1:
        raise CommandError("--limit must be at least 1")
    if args.workers < 1:
        raise CommandError("--workers must be at least 1")
    from reference.harness.bounds import cap_workers
    args.workers = cap_workers(args.workers)
    from reference.harness import files
    from reference.harness.llm_flags import replay_input
    files.check_paths({"--record": getattr(args, "record", None), "--svg": getattr(args, "svg", None)},
                      replay_input(args.llm))
    if args.record and args.workers > 1:
        raise CommandError("--record needs --workers 1 (one process appends the calls in job order)")
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness.llms import make_llm
    from reference.llm import LLMError
    try:
        make_llm(args.llm, args.model, None, ScriptedHouseholdLLM, args.api_key_env, args.llm_timeout)  # a bad --llm: one line, now
    except LLMError as exc:
        raise CommandError(str(exc)) from None


def _job(job: tuple, llm_spec: tuple | None = None) -> dict:
    """(method, split, difficulty, index, seed[, LLM-call budget, goal correlation, horizon growth])."""
    from functools import partial

    from llm_stub.household import ScriptedHouseholdLLM
    from reference.baselines.episode import Budget
    from reference.harness import household
    from reference.harness.bench_runner import BUDGET, run_episode
    from reference.harness.llms import make_llm

    method, split, difficulty, index, seed, *extra = job
    budget = BUDGET if not extra or extra[0] is None else Budget(llm_calls=extra[0], actions=BUDGET.actions,
                                                                  expansions=BUDGET.expansions)
    stub = ScriptedHouseholdLLM if len(extra) < 3 else partial(ScriptedHouseholdLLM, extra[1], extra[2])
    factory = stub
    if llm_spec is not None:  # (--llm, --model, --record, --api-key-env, --llm-timeout)
        spec, model, record, key_env, timeout = llm_spec
        factory = lambda: make_llm(spec, model, record, stub, key_env, timeout)  # noqa: E731
    start = time.perf_counter()
    out = run_episode(method, household.task(split, difficulty, index), seed, budget, llm_factory=factory)
    return {**out, "wall_s": time.perf_counter() - start}


def _chunk(work: tuple[list[tuple], tuple | None]) -> list[dict]:
    jobs, llm_spec = work
    return [_job(j, llm_spec) for j in jobs]


def run_jobs(jobs: list[tuple], workers: int, llm_spec: tuple | None = None) -> list[dict]:
    """Results in job order; contiguous chunks per worker, reassembled in order."""
    estimate = progress.Estimate(len(jobs))
    if workers == 1:
        out = []
        for i, job in enumerate(jobs):
            out.append(_job(job, llm_spec))
            progress.counter(f"episode {i + 1}/{len(jobs)}, {estimate.step()}")
        progress.end_counter()
        return out
    import multiprocessing

    # Many small chunks: a worker that finishes early takes the next one, so the run does not wait on one
    # long last chunk (episodes differ 100-fold in cost); each chunk still keeps a task's seeds together
    # for the per-process caches. Results do not depend on the chunking.
    size = max(1, math.ceil(len(jobs) / (workers * CHUNKS_PER_WORKER)))
    chunks = [jobs[i:i + size] for i in range(0, len(jobs), size)]
    out: list[dict] = []
    from reference.harness.bounds import ignore_interrupts
    with multiprocessing.get_context("spawn").Pool(workers, initializer=ignore_interrupts) as pool:
        for done, part in enumerate(pool.imap(_chunk, [(c, llm_spec) for c in chunks])):  # imap keeps the order
            out += part
            progress.counter(f"chunk {done + 1}/{len(chunks)}, {estimate.step(len(part))}")
    progress.end_counter()
    return out


def _jobs(methods, splits, seeds: int, limit: int | None) -> list[tuple]:
    from reference.harness import household

    jobs = []
    for method in methods:
        for split, difficulty in splits:
            count = len(household.tasks(split, difficulty))
            for index in range(min(count, limit) if limit else count):
                jobs += [(method, split, difficulty, index, seed) for seed in range(seeds)]
    return jobs


def rows(jobs: list[tuple], results: list[dict], seeds: int) -> list[dict]:
    """One row per (method, split, difficulty): SR / GCR / Exec in % as mean and std over seeds, costs per task."""
    from reference import metrics
    groups: dict[tuple, list[tuple]] = {}
    for job, result in zip(jobs, results):
        groups.setdefault(job[:3], []).append((job[4], result))
    out = []
    for (method, split, difficulty), items in groups.items():
        row = {"method": method, "split": split, "difficulty": difficulty, "tasks": len(items) // seeds}
        for name, key in (("sr", "success"), ("gcr", "gcr"), ("exec", "exec")):
            per_seed = [100.0 * metrics.mean([float(r[key]) for s, r in items if s == seed]) for seed in range(seeds)]
            row[name], row[name + "_std"] = round(metrics.mean(per_seed), 2), round(metrics.std(per_seed), 2)
        for key in ("llm_calls", "samples", "prompt_chars", "expansions", "tried", "snapshot_tried",
                    "simulated_tried", "attempts"):
            row[key] = round(metrics.mean([float(r[key]) for _, r in items]), 2)
        row["wall_s"] = round(metrics.mean([r["wall_s"] for _, r in items]), 4)
        out.append(row)
    return out


def _print(table: list[dict], as_json: bool, extra: dict | None = None) -> None:
    if as_json:
        print(json.dumps({"rows": table, **(extra or {})}, sort_keys=True))
        return
    print(f"{'method':19} {'split':18} {'diff':8} {'SR':>14} {'GCR':>14} {'Exec':>14} {'calls':>7} {'samples':>8} "
          f"{'real':>6} {'snap':>6} {'sim':>6}")
    for r in table:
        cell = lambda k: f"{r[k]:6.2f} ±{r[k + '_std']:5.2f}"  # noqa: E731
        print(f"{r['method']:19} {r['split']:18} {r['difficulty']:8} {cell('sr'):>14} {cell('gcr'):>14} "
              f"{cell('exec'):>14} {r['llm_calls']:7.1f} {r['samples']:8.1f} {r['tried']:6.1f} "
              f"{r['snapshot_tried']:6.1f} {r['simulated_tried']:6.1f}")


def _run(args, methods, splits) -> list[dict]:
    _check(args)
    jobs = _jobs(methods, splits, args.seeds, args.limit)
    return rows(jobs, run_jobs(jobs, args.workers, llm_spec(args)), args.seeds)


def llm_spec(args) -> tuple:
    """What a worker needs to build the LLM of --llm/--model/--record/--api-key-env/--llm-timeout."""
    return (args.llm, args.model, str(args.record) if args.record else None, args.api_key_env, args.llm_timeout)


def _table1(args) -> int:
    table = _run(args, TABLE1_METHODS, TABLE1_SPLITS)
    _sr_chart(args, table, "TTA* Table I")
    _print(table, args.json)
    return 0


def _table2(args) -> int:
    table = _run(args, TABLE2_METHODS, (("base", "hard"),))
    _sr_chart(args, table, "TTA* Table II (hard Base)")
    _print(table, args.json)
    return 0


def _sr_chart(args, table: list[dict], title: str) -> None:
    """SR per (split, difficulty) group and method, when --svg asks for it."""
    if not args.svg:
        return
    from reference.harness import files
    from reference.pictures.charts import grouped_bar_chart
    groups = list(dict.fromkeys(f"{r['split']}/{r['difficulty']}" for r in table))
    sr = {(r["method"], f"{r['split']}/{r['difficulty']}"): r["sr"] for r in table}
    series = [(m, [sr.get((m, g)) for g in groups]) for m in dict.fromkeys(r["method"] for r in table)]
    files.atomic_write_text(args.svg, grouped_bar_chart(groups, series, f"{title}: SR over {args.seeds} seed(s)",
                                                        "success rate (%)", "split / difficulty"))


def _calibration(args) -> int:
    _print(_run(args, ("cot",), (("base", "simple"), ("base", "hard"))), args.json)
    return 0


def brittleness(table: list[dict]) -> dict[str, float | None]:
    """Eq. 10 per method: SR_1 = Base simple, SR_i = Base hard."""
    from reference import metrics
    sr = {(r["method"], r["difficulty"]): r["sr"] for r in table}
    out = {}
    for method in dict.fromkeys(r["method"] for r in table):
        value = metrics.brittleness(sr[(method, "simple")], sr[(method, "hard")])
        out[method] = None if math.isnan(value) else round(value, 2)
    return out


def _brittleness(args) -> int:
    from reference.harness import files
    from reference.pictures.charts import bar_chart

    table = _run(args, TABLE1_METHODS, (("base", "simple"), ("base", "hard")))
    values = brittleness(table)
    files.atomic_write_text(args.svg, bar_chart(list(values.items()), "TTA* Fig. 3: brittleness (Eq. 10), Base simple "
                                                "-> hard", "brittleness (% of SR lost)"))
    if args.json:
        print(json.dumps({"rows": table, "brittleness": values, "svg": args.svg}, sort_keys=True))
    else:
        _print(table, False)
        for method, value in values.items():
            print(f"brittleness {method:12} {'undefined' if value is None else f'{value:.2f}%'}")
        print(f"chart: {args.svg}")
    return 0


def slope(xs: list[float], ys: list[float]) -> float:
    """Least-squares slope of ys on xs (growth per added goal)."""
    from reference import metrics
    mx, my = metrics.mean(xs), metrics.mean(ys)
    den = math.fsum((x - mx) ** 2 for x in xs)
    return math.fsum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den else 0.0


def _scaling(args) -> int:
    from reference.harness import files
    from reference.pictures.charts import line_chart

    splits = tuple(("scaling", f"goals_{g}") for g in range(1, 7))
    table = _run(args, SCALING_METHODS, splits)
    fits = {}
    for method in SCALING_METHODS:
        mine = [r for r in table if r["method"] == method]
        goals = [float(r["difficulty"].split("_")[1]) for r in mine]
        fits[method] = {k: round(slope(goals, [r[k] for r in mine]), 3) for k in ("sr", "llm_calls", "expansions",
                                                                                   "wall_s")}
    series = [(m, [r["llm_calls"] for r in table if r["method"] == m]) for m in SCALING_METHODS]
    files.atomic_write_text(args.svg, line_chart(series, list(range(1, 7)), "LLM calls per task as goals are added "
                                                 "(scaling split)", "LLM calls per task (mean)", "goals in the task"))
    if args.json:
        print(json.dumps({"rows": table, "slope_per_goal": fits, "svg": args.svg}, sort_keys=True))
    else:
        _print(table, False)
        for method, fit in fits.items():
            print(f"slope per added goal {method:12} SR {fit['sr']:+.2f} pts, LLM calls {fit['llm_calls']:+.1f}, "
                  f"expansions {fit['expansions']:+.1f}, wall {fit['wall_s']:+.4f} s")
        print(f"plot (LLM calls per task vs goals): {args.svg}")
    return 0
