"""`lhref bench sandbox`: the per-plan overhead of the process layer over typical DAHLIA plans (docs/sandbox.md).

The plans are DAHLIA's curriculum examples (Sec. III-B.4), each on the scene it
was written for, with the LMPs of the scripted LLM. Each plan runs on a fresh
scene once in-process (the interpreter layer only) and once in a child process
(both layers); the overhead of a plan is the difference of the two wall times,
and the figures are the median and 95th percentile over all runs. The host's CPU per
plan (`SandboxResult.host_cpu_seconds`: the host thread's CPU from checking the plan
to its result, outside the provided callables: the sandbox's own cost) is reported for
the runs in a child process as its median and maximum, and so is the CPU inside the
callables (the world's physics, the scripted LLM: the plan's work, not the sandbox's).
"""

from __future__ import annotations

import json
import statistics
import time


def register_bench(bench_subparsers) -> None:
    bench = bench_subparsers.add_parser(
        "sandbox", help="per-plan overhead of the sandbox's process layer (targets: median <= 15 ms, host CPU "
                        "per plan < 5 ms)",
        description="Runs DAHLIA's curriculum plans on their scenes in-process and in a child process and reports "
                    "the per-plan overhead of the process layer (median and 95th percentile) and the host's CPU per "
                    "plan in the child-process runs (median and maximum), in milliseconds.")
    bench.add_argument("--rounds", type=int, default=5, help="runs of every plan in each mode (default 5)")
    bench.add_argument("--json", action="store_true",
                       help='print {"plans", "median_ms", "p95_ms", "host_cpu_ms_median", "host_cpu_ms_max", '
                            '"callable_cpu_ms_median", "callable_cpu_ms_max"}')
    bench.set_defaults(handler=_bench_sandbox)


def _timed(example, isolation: str) -> tuple[float, float, float]:
    """(wall seconds, the sandbox's host CPU seconds, the callables' CPU seconds) of one curriculum plan."""
    from llm_stub.tabletop import ScriptedTabletopLLM
    from reference import dahlia
    from reference.harness.tabletop import plan_interface, tabletop_env
    from reference.sandbox import run_plan

    env = tabletop_env(*example.scene)
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(ScriptedTabletopLLM(), interface, seed=0)
    code = example.render()
    start = time.perf_counter()
    outcome = run_plan(code, {**interface.callables, **lmps.callables()}, set(interface.action_names),
                       error_types=interface.error_types + (dahlia.LMPError,), isolation=isolation)
    elapsed = time.perf_counter() - start
    if outcome.status != "ok":
        raise RuntimeError(f"curriculum plan {example.title!r} did not run cleanly: {outcome.reason}")
    return elapsed, outcome.host_cpu_seconds, outcome.callable_cpu_seconds


def measure(rounds: int) -> dict:
    from reference.commands import CommandError
    from reference.dahlia_examples import CURRICULUM

    if rounds < 1:
        raise CommandError(f"--rounds must be at least 1, got {rounds}")
    _timed(CURRICULUM[0], "process")  # starts the fork server: a once-per-process cost, not a per-plan one
    overheads, host_cpu, callable_cpu = [], [], []
    for _ in range(rounds):
        for example in CURRICULUM:
            wall, cpu, in_callables = _timed(example, "process")
            overheads.append(wall - _timed(example, "in-process")[0])
            host_cpu.append(cpu)
            callable_cpu.append(in_callables)
    ordered = sorted(overheads)
    p95 = ordered[min(len(ordered) - 1, max(0, round(0.95 * len(ordered)) - 1))]
    return {"plans": len(overheads), "median_ms": round(1000 * statistics.median(overheads), 2),
            "p95_ms": round(1000 * p95, 2), "host_cpu_ms_median": round(1000 * statistics.median(host_cpu), 2),
            "host_cpu_ms_max": round(1000 * max(host_cpu), 2),
            "callable_cpu_ms_median": round(1000 * statistics.median(callable_cpu), 2),
            "callable_cpu_ms_max": round(1000 * max(callable_cpu), 2)}


def _bench_sandbox(args) -> int:
    figures = measure(args.rounds)
    if args.json:
        print(json.dumps(figures, sort_keys=True))
    else:
        print(f"process-layer overhead over {figures['plans']} plan runs: median {figures['median_ms']} ms, "
              f"p95 {figures['p95_ms']} ms (target: median <= 15 ms); host CPU per plan: median "
              f"{figures['host_cpu_ms_median']} ms, max {figures['host_cpu_ms_max']} ms (target: max < 5 ms)")
    return 0
