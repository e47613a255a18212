"""`lhref bench overhead`: the TTA* harness's own time per LLM call (everything but the LLM)."""

from __future__ import annotations

import json
import statistics
import time

from reference.harness import files, progress


def register_bench(bench) -> None:
    parser = bench.add_parser("overhead", help="TTA* harness time per LLM call, the LLM's own time excluded",
                              description="Runs TTA* on hard Base tasks with the scripted LLM, times the LLM calls "
                                          "apart, and reports the median over episodes of (episode time - LLM time) "
                                          "/ LLM calls, then profiles the same episodes once to split that time by part of "
                                          "the code (metering, cost scoring, prompt building, parsing, tree bookkeeping, "
                                          "the A* loop, the world). Targets: harness at most 0.5 ms, the scripted LLM at "
                                          "most 0.25 ms per call, on 2 cores.")
    parser.add_argument("--tasks", type=files.int_arg, default=30,
                        help="number of hard Base tasks, the first N of the split (default 30)")
    parser.add_argument("--json", action="store_true",
                        help='print {"median_ms_per_llm_call": x, "split_ms_per_llm_call": {part: x}, ...}')
    parser.set_defaults(handler=_overhead)


HARNESS_TARGET_MS, SCRIPTED_LLM_TARGET_MS = 0.5, 0.25

# Parts of the harness, by the files their time is spent in (first match wins); the scripted LLM's own
# files are the model, not the harness, and are left out of the split.
PARTS = (("scripted LLM", ("llm_stub/",)),
         ("metering", ("reference/llm.py", "reference/harness/metering.py")),
         ("cost scoring", ("reference/costs.py", "reference/embedding.py", "reference/expert.py")),
         ("prompt building", ("reference/prompts.py",)),
         ("parsing", ("reference/parsing.py",)),
         ("tree bookkeeping", ("reference/task_tree.py", "reference/tree_json.py", "reference/tta.py")),
         ("A* loop", ("reference/astar.py",)),
         ("world", ("worlds/", "reference/harness/household.py")))
SHARED = ("reference/rng.py",)  # seeded random numbers, used by the model and the search alike


class _TimedLLM:
    def __init__(self, inner) -> None:
        self.inner, self.seconds, self.calls = inner, 0.0, 0

    def complete(self, request):
        start = time.perf_counter()
        try:
            return self.inner.complete(request)
        finally:
            self.seconds += time.perf_counter() - start
            self.calls += 1


def _episodes(records) -> list[tuple]:
    """(goal, agent world, start state, scripted LLM) of each benchmark episode, made before any is timed
    or profiled, so that neither pass counts building them."""
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household

    return [(record["goal_text"], *household.agent_world(record), ScriptedHouseholdLLM()) for record in records]


def _overhead(args) -> int:
    from reference.commands import CommandError
    from reference.harness import household
    from reference.tta import run_tta

    available = len(household.tasks("base", "hard"))
    if not 1 <= args.tasks <= available:
        raise CommandError(f"--tasks must be in 1..{available} (base/hard has {available} tasks), got {args.tasks}")
    index = household.expert_index()  # built once per run, outside the timed episodes
    records = [household.task("base", "hard", i) for i in range(args.tasks)]
    per_call, llm_share = [], []
    for i, (goal, world, state, model) in enumerate(_episodes(records)):
        llm = _TimedLLM(model)
        start = time.perf_counter()
        run_tta(goal, world, state, llm, index, seed=0)
        total = time.perf_counter() - start
        per_call.append((total - llm.seconds) / max(llm.calls, 1) * 1000.0)
        llm_share.append(llm.seconds / llm.calls * 1000.0 if llm.calls else 0.0)
        progress.counter(f"episode {i + 1}/{len(records)}")
    progress.end_counter()
    median = statistics.median(per_call)
    split = _split(records, index, median)
    result = {"median_ms_per_llm_call": round(median, 4),
              "median_scripted_llm_ms_per_call": round(statistics.median(llm_share), 4), "episodes": args.tasks,
              "split_ms_per_llm_call": split,
              "targets_ms": {"harness": HARNESS_TARGET_MS, "scripted_llm": SCRIPTED_LLM_TARGET_MS}}
    if args.json:
        print(json.dumps(result, sort_keys=True))
    else:
        print(f"harness time per LLM call: median {result['median_ms_per_llm_call']:.3f} ms over {args.tasks} "
              f"hard Base episodes (target {HARNESS_TARGET_MS} ms; the scripted LLM itself: "
              f"{result['median_scripted_llm_ms_per_call']:.3f} ms per call, target {SCRIPTED_LLM_TARGET_MS} ms)")
        print("split by part (profiled shares of the median):")
        for part, ms in sorted(split.items(), key=lambda item: (-item[1], item[0])):
            print(f"  {part:<17} {ms:.3f} ms")
    return 0


def _split(records, index, median_ms: float) -> dict[str, float]:
    """The median harness time per call, shared among the parts in proportion to their profiled time."""
    from reference.harness.profile_split import profile, split_seconds
    from reference.tta import run_tta

    fresh = _episodes(records)  # new worlds and models: the timed pass filled the others' caches

    def episodes():
        for goal, world, state, model in fresh:
            run_tta(goal, world, state, model, index, seed=0)

    seconds = split_seconds(profile(episodes).stats, PARTS, "other", SHARED)
    del seconds["scripted LLM"]
    harness = sum(seconds.values()) or 1.0
    return {part: round(median_ms * value / harness, 4) for part, value in seconds.items()}
