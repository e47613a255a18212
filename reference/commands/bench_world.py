"""`lhref bench world`: our household world against VirtualHome's evolving_graph, phase by phase.

Load, execute and search timed alike on the virtualhome-eval programs (worlds/household/world_bench.py),
plus the composite replay as information. Same verdicts and same final graphs are gates: when either
is false the figures are still printed, then one error line, and the exit status is 1.
Figures and the command lines that produced them: docs/benchmarks.md ("The household world").
"""

from __future__ import annotations

import json
import os
import sys

from reference.commands import CommandError
from reference.harness import files

TARGETS = {"load": 5.0, "execute": 25.0, "search": 40.0}
EXIT_GATE_FAILED = 1


def register_bench(bench) -> None:
    parser = bench.add_parser(
        "world", help="load, execute and search phases of our world against evolving_graph",
        description="Time our household world against VirtualHome's evolving_graph on the virtualhome-eval "
                    "programs, in three phases (load, execute, search) and the composite, in process CPU "
                    "time, best of N, sides interleaved, garbage collector paused for both. Fails (exit 1) "
                    "unless every verdict and every final graph agrees. Needs the interop extra "
                    "(virtualhome-eval and networkx).")
    parser.add_argument("--json", action="store_true",
                        help='print {"programs", "phases": {...}, "composite", "same_verdicts", "same_final_graphs"}')
    parser.add_argument("--limit", type=files.int_arg, default=None, help="only the first N programs")
    parser.add_argument("--repeat", type=files.int_arg, default=1, help="time each phase N times and keep each side's best")
    parser.set_defaults(handler=cmd_bench_world)


def _ratio(ours: float, theirs: float) -> float:
    return theirs / ours if ours > 0 else float("inf")


def summary(result) -> dict:
    """The --json document (shape fixed by docs/benchmarks.md)."""
    load, execute, search, composite = (p.best for p in (result.load, result.execute, result.search, result.composite))
    per_try = 1e6 / result.tries if result.tries else 0.0
    return {
        "programs": result.programs,
        "phases": {
            "load": {"ours_seconds": load[0], "evolving_graph_seconds": load[1]},
            "execute": {"ours_seconds": execute[0], "evolving_graph_seconds": execute[1]},
            "search": {"tries": result.tries, "ours_us_per_try": search[0] * per_try,
                       "evolving_graph_us_per_try": search[1] * per_try},
        },
        "composite": {"ours_seconds": composite[0], "evolving_graph_seconds": composite[1]},
        "same_verdicts": result.same_verdicts,
        "same_final_graphs": result.same_final_graphs,
    }


def _verdict(ratio: float, phase: str) -> str:
    target = TARGETS[phase]
    return f"target >= {target:g}x {'met' if ratio >= target else 'MISSED'}"


def _print_text(doc: dict, result, repeat: int, load_average) -> None:
    phases = doc["phases"]
    print(f"programs: {doc['programs']}   best of {repeat}   load average at start: "
          + " ".join(f"{x:.2f}" for x in load_average))
    for name in ("load", "execute"):
        ours, theirs = phases[name]["ours_seconds"], phases[name]["evolving_graph_seconds"]
        ratio = _ratio(ours, theirs)
        print(f"{name + ':':10s} ours {ours:.3f} s   evolving_graph {theirs:.3f} s   ratio {ratio:.1f}x   "
              f"{_verdict(ratio, name)}")
    search = phases["search"]
    ratio = _ratio(search["ours_us_per_try"], search["evolving_graph_us_per_try"])
    print(f"{'search:':10s} {search['tries']} tries   ours {search['ours_us_per_try']:.1f} us/try   "
          f"evolving_graph {search['evolving_graph_us_per_try']:.1f} us/try   ratio {ratio:.1f}x   "
          f"{_verdict(ratio, 'search')}")
    composite = doc["composite"]
    print(f"{'composite:':10s} ours {composite['ours_seconds']:.3f} s   evolving_graph "
          f"{composite['evolving_graph_seconds']:.3f} s   ratio "
          f"{_ratio(composite['ours_seconds'], composite['evolving_graph_seconds']):.1f}x   (information)")
    print(f"same verdicts: {str(doc['same_verdicts']).lower()} ({result.verdicts_compared} programs, "
          f"{result.tries} tries)   same final graphs: {str(doc['same_final_graphs']).lower()} "
          f"({result.finals_compared - len(result.final_disagreements)}/{result.finals_compared})")


def _gate_failure(result) -> str | None:
    problems = []
    if result.verdict_disagreements:
        name, what = result.verdict_disagreements[0]
        problems.append(f"{len(result.verdict_disagreements)} verdict(s) differ from evolving_graph, first {name}: {what}")
    if result.final_disagreements:
        problems.append(f"{len(result.final_disagreements)} final graph(s) differ from evolving_graph, "
                        f"first {result.final_disagreements[0]}")
    return "; ".join(problems) or None


def cmd_bench_world(args) -> int:
    if args.repeat < 1:
        raise CommandError("--repeat must be at least 1")
    if args.limit is not None and args.limit < 1:
        raise CommandError("--limit must be at least 1")
    try:
        from worlds.household import interop, world_bench
        programs = interop.load_programs(args.limit)
    except ImportError as exc:
        raise CommandError("bench world needs the interop extra: "
                           "pip install --no-deps virtualhome-eval==0.1.1 networkx") from exc
    if not programs:
        raise CommandError("no programs found in virtualhome-eval")
    load_average = os.getloadavg()
    result = world_bench.run(programs, args.repeat)
    doc = summary(result)
    if args.json:
        print(json.dumps(doc))
    else:
        _print_text(doc, result, args.repeat, load_average)
    failure = _gate_failure(result)
    if failure:
        print(f"lhref: error: bench world: {failure}", file=sys.stderr)
        return EXIT_GATE_FAILED
    return 0
