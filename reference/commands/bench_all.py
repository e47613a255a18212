"""`lhref bench all [--quick]`: every speed benchmark once, each figure printed beside its target.

Each benchmark runs as its own `lhref bench ... --json` process (start-up and imports included, as a
user meets them) and the everyday commands are timed the same way, wall clock, one run each. With
``--update FILE`` the summary table between the two ``bench all`` markers of FILE (docs/benchmarks.md)
is replaced by this run's, with the commit and the date it was measured on.
"""

from __future__ import annotations

import datetime
import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass

from reference.commands import CommandError
from reference.harness import files, progress
from reference.harness.profile_split import ROOT

BEGIN, END = "<!-- bench all: begin (lhref bench all --quick --update docs/benchmarks.md) -->", "<!-- bench all: end -->"
QUICK_DAHLIA_SEEDS, FULL_DAHLIA_SEEDS = 2, 50


def register_bench(bench) -> None:
    parser = bench.add_parser(
        "all", help="every speed benchmark's short or full form, each figure beside its target",
        description="Runs the TTA* harness overhead, the household world against evolving_graph, the sandbox, "
                    "the tabletop put, DAHLIA Table III and the everyday commands (golden list, golden check, "
                    "fixtures verify, every --help: the best of 2 runs, 3 without --quick), each in a process of "
                    "its own, and prints one row per figure: "
                    "value, target, met or MISSED. Exit 0 whatever the figures (a summary, not a gate).")
    parser.add_argument("--quick", action="store_true",
                        help=f"the short forms: overhead on 10 tasks, world on 60 programs, sandbox 2 rounds, "
                             f"table3 on {QUICK_DAHLIA_SEEDS} seeds (its 50-seed time estimated from them); "
                             f"a few minutes in all (default: the full forms)")
    parser.add_argument("--json", action="store_true",
                        help='print {"rows": [{"benchmark", "figure", "value", "unit", "target", "met"}], '
                             '"commit", "date", "quick", "seconds"}')
    parser.add_argument("--update", metavar="FILE",
                        help=f"also replace the table between the lines {BEGIN!r} and {END!r} of FILE with this "
                             f"run's (docs/benchmarks.md; default: none)")
    parser.set_defaults(handler=_bench_all)


@dataclass(frozen=True)
class Row:
    benchmark: str
    figure: str
    value: float
    unit: str
    target: float
    at_most: bool = True  # the target is an upper bound (a time); else a lower bound (a speed-up)

    @property
    def met(self) -> bool:
        return self.value <= self.target if self.at_most else self.value >= self.target

    def as_dict(self) -> dict:
        return {"benchmark": self.benchmark, "figure": self.figure, "value": self.value, "unit": self.unit,
                "target": self.target, "at_most": self.at_most, "met": self.met}


def _lhref(*args: str) -> tuple[str, float]:
    """stdout and wall seconds of one `lhref` process (run from the project root)."""
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "reference", *args], capture_output=True, text=True, cwd=ROOT)
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        raise CommandError(f"`lhref {' '.join(args)}` exited {proc.returncode}: {last}")
    return proc.stdout, seconds


def _json(*args: str) -> tuple[dict, float]:
    out, seconds = _lhref(*args)
    return json.loads(out), seconds


def overhead(quick: bool) -> list[Row]:
    result, _ = _json("bench", "overhead", "--tasks", "10" if quick else "30", "--json")
    targets = result["targets_ms"]
    return [Row("overhead", "TTA* harness per LLM call", result["median_ms_per_llm_call"], "ms", targets["harness"]),
            Row("overhead", "scripted LLM per call", result["median_scripted_llm_ms_per_call"], "ms",
                targets["scripted_llm"])]


def world(quick: bool) -> list[Row]:
    from reference.commands.bench_world import TARGETS

    result, _ = _json("bench", "world", "--json", *(["--limit", "60"] if quick else []))
    phases = result["phases"]
    ratios = {"load": phases["load"]["evolving_graph_seconds"] / phases["load"]["ours_seconds"],
              "execute": phases["execute"]["evolving_graph_seconds"] / phases["execute"]["ours_seconds"],
              "search": phases["search"]["evolving_graph_us_per_try"] / phases["search"]["ours_us_per_try"]}
    return [Row("world", f"{phase} speed-up over evolving_graph", round(ratio, 1), "x", TARGETS[phase],
                at_most=False) for phase, ratio in ratios.items()]


def sandbox(quick: bool) -> list[Row]:
    result, _ = _json("bench", "sandbox", "--rounds", "2" if quick else "5", "--json")
    return [Row("sandbox", "process layer per plan, median", result["median_ms"], "ms", 15.0),
            Row("sandbox", "host CPU per plan, max", result["host_cpu_ms_max"], "ms", 5.0)]


def put(quick: bool) -> list[Row]:
    result, _ = _json("bench", "tabletop", "--json")
    return [Row("tabletop", "put_first_on_second, median", result["median_ms_per_put"], "ms", 20.0)]


def table3(quick: bool) -> list[Row]:
    seeds = QUICK_DAHLIA_SEEDS if quick else FULL_DAHLIA_SEEDS
    _, seconds = _json("bench", "table3", "--seeds", str(seeds), "--json")
    figure = "Table III, 50 seeds" + (f" (estimated from {seeds})" if seeds != FULL_DAHLIA_SEEDS else "")
    return [Row("table3", figure, round(seconds * FULL_DAHLIA_SEEDS / seeds, 1), "s", 600.0)]


def everyday(quick: bool) -> list[Row]:
    rows = []
    for args, target in ((("golden", "list"), 2.0), (("golden", "check"), 10.0), (("fixtures", "verify"), 30.0)):
        _, seconds = _lhref(*args)
        rows.append(Row("everyday", f"lhref {' '.join(args)}", round(seconds, 2), "s", target))
    tries = 2 if quick else 3  # best of: a start-up time is noisy, its least is the command's own
    helps = [(path, min(_lhref(*path, "--help")[1] for _ in range(tries))) for path in command_paths()]
    slowest, seconds = max(helps, key=lambda item: (item[1], item[0]))
    rows.append(Row("everyday", f"--help of all {len(helps)} commands, slowest (lhref {' '.join(slowest)})",
                    round(seconds, 2), "s", 0.5))
    return rows


BENCHMARKS = (overhead, world, sandbox, put, table3, everyday)


def command_paths() -> list[tuple[str, ...]]:
    """Every command's words: (), ("tta",), ("bench", "table1"), ..., in the parser's order."""
    from reference.cli import build_parser, subcommands

    def walk(parser, path: tuple[str, ...]) -> list[tuple[str, ...]]:
        return [path] + [p for name, child in subcommands(parser) for p in walk(child, (*path, name))]

    return walk(build_parser(), ())


def _commit() -> str:
    try:
        proc = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT,
                              timeout=10)
        # the measured code only: the page this command rewrites does not make the figures another commit's
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "reference", "worlds", "llm_stub", "fixtures",
                                "pyproject.toml"], capture_output=True, text=True, cwd=ROOT, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    commit = proc.stdout.strip() if proc.returncode == 0 else "unknown"
    return commit + (" with uncommitted changes" if dirty and commit != "unknown" else "")


def markdown(rows: list[Row], commit: str, date: str, quick: bool, seconds: float) -> str:
    lines = [BEGIN, "",
             f"`lhref bench all{' --quick' if quick else ''}` at commit {commit}, {date}, {seconds:.0f} s in all "
             f"(one run each; load average {os.getloadavg()[0]:.1f} when it ended):", "",
             "| benchmark | figure | value | target | |", "| --- | --- | --- | --- | --- |"]
    for row in rows:
        bound = "<=" if row.at_most else ">="
        lines.append(f"| {row.benchmark} | {row.figure} | {row.value:g} {row.unit} | {bound} {row.target:g} "
                     f"{row.unit} | {'met' if row.met else '**MISSED**'} |")
    lines += ["", END]
    return "\n".join(lines)


def update(path: str, table: str) -> None:
    text = files.read_text(path, "benchmarks page")
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise CommandError(f"{path}: needs one line {BEGIN!r} and, after it, one line {END!r}")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    files.atomic_write_text(path, head + table + tail)


def _bench_all(args) -> int:
    if args.update:
        files.check_output_path(args.update, "benchmarks page")
    start = time.perf_counter()
    rows: list[Row] = []
    for i, benchmark in enumerate(BENCHMARKS):
        progress.counter(f"{benchmark.__name__} ({i + 1}/{len(BENCHMARKS)})")
        rows += benchmark(args.quick)
    progress.end_counter()
    seconds = time.perf_counter() - start
    commit, date = _commit(), datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    if args.update:
        update(args.update, markdown(rows, commit, date, args.quick, seconds))
    if args.json:
        print(json.dumps({"rows": [r.as_dict() for r in rows], "commit": commit, "date": date, "quick": args.quick,
                          "seconds": round(seconds, 1)}, sort_keys=True))
    else:
        width = max(len(f"{r.benchmark}: {r.figure}") for r in rows)
        for r in rows:
            bound = "<=" if r.at_most else ">="
            print(f"{r.benchmark + ': ' + r.figure:<{width}}  {r.value:>9g} {r.unit:<2}  target {bound} "
                  f"{r.target:g} {r.unit}  {'met' if r.met else 'MISSED'}")
        print(f"{sum(r.met for r in rows)} of {len(rows)} targets met, {seconds:.0f} s (commit {commit}, {date})")
    return 0
