"""`lhref bench table1-cpu`: the CPU time `lhref bench table1 --seeds 3` needs, estimated on a sample.

Wall time on a shared machine says little about the code; CPU time (user + sys of this process,
`resource.getrusage`) does. For every Table I method and split it runs `run_episode` on N tasks spread
evenly over the split (indices k * size // N) with seeds 0..S-1, and scales each (method, split)
cell's CPU seconds per episode by the split's size times S: the full command's CPU time, to be divided
by the worker count for the wall time on an idle machine.
"""

from __future__ import annotations

import json
import resource


def register_bench(bench) -> None:
    p = bench.add_parser("table1-cpu", help="CPU seconds of `bench table1`, estimated on N tasks per split")
    p.add_argument("--tasks", type=int, default=6, help="tasks per split, spread over it (default 6)")
    p.add_argument("--seeds", type=int, default=3, help="episode seeds 0..N-1 (default 3, as table1)")
    p.add_argument("--json", action="store_true", help='print {"rows": [...], "total_cpu_s": ...}')
    p.set_defaults(handler=_handler)


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def estimate(tasks: int, seeds: int) -> dict:
    """{"rows": [{"method", "split", "difficulty", "cpu_per_episode", "episodes", "cpu_s"}], "total_cpu_s"}."""
    from reference.commands.bench_household import TABLE1_METHODS, TABLE1_SPLITS
    from reference.harness import household
    from reference.harness.bench_runner import run_episode

    household.expert_index()  # built once per worker in the real run: not an episode's cost
    rows = []
    for method in TABLE1_METHODS:
        for split, difficulty in TABLE1_SPLITS:
            size = len(household.tasks(split, difficulty))
            picks = sorted({k * size // tasks for k in range(tasks)})
            start = _cpu()
            for index in picks:
                for seed in range(seeds):
                    run_episode(method, household.task(split, difficulty, index), seed)
            per = (_cpu() - start) / (len(picks) * seeds)
            rows.append({"method": method, "split": split, "difficulty": difficulty,
                         "cpu_per_episode": round(per, 5), "episodes": size * seeds,
                         "cpu_s": round(per * size * seeds, 1)})
    return {"rows": rows, "total_cpu_s": round(sum(r["cpu_s"] for r in rows), 1)}


def _handler(args) -> int:
    from reference.commands import CommandError

    if args.tasks < 1 or args.seeds < 1:
        raise CommandError("--tasks and --seeds must be at least 1")
    result = estimate(args.tasks, args.seeds)
    if args.json:
        print(json.dumps(result, sort_keys=True))
        return 0
    print("| method | split | difficulty | CPU s/episode | episodes | CPU s |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in result["rows"]:
        print(f"| {r['method']} | {r['split']} | {r['difficulty']} | {r['cpu_per_episode']:.4f} | {r['episodes']} "
              f"| {r['cpu_s']:.1f} |")
    per_method: dict[str, float] = {}
    for r in result["rows"]:
        per_method[r["method"]] = per_method.get(r["method"], 0.0) + r["cpu_s"]
    for method, cpu in per_method.items():
        print(f"{method}: {cpu:.0f} CPU s")
    print(f"total: {result['total_cpu_s']:.0f} CPU s (about {result['total_cpu_s'] / 120:.1f} min with 2 workers "
          "on an idle machine)")
    return 0
