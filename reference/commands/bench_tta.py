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
                                          "/ LLM calls. Target: at most 1 ms on 2 cores.")
    parser.add_argument("--tasks", type=files.int_arg, default=30,
                        help="number of hard Base tasks, the first N of the split (default 30)")
    parser.add_argument("--json", action="store_true", help='print {"median_ms_per_llm_call": x, ...}')
    parser.set_defaults(handler=_overhead)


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


def _overhead(args) -> int:
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.commands import CommandError
    from reference.harness import household
    from reference.tta import run_tta

    available = len(household.tasks("base", "hard"))
    if not 1 <= args.tasks <= available:
        raise CommandError(f"--tasks must be in 1..{available} (base/hard has {available} tasks), got {args.tasks}")
    index = household.expert_index()  # built once per run, outside the timed episodes
    per_call, llm_share = [], []
    for i in range(args.tasks):
        record = household.task("base", "hard", i)
        world, state = household.agent_world(record)
        llm = _TimedLLM(ScriptedHouseholdLLM())
        start = time.perf_counter()
        run_tta(record["goal_text"], world, state, llm, index, seed=0)
        total = time.perf_counter() - start
        per_call.append((total - llm.seconds) / max(llm.calls, 1) * 1000.0)
        llm_share.append(llm.seconds / llm.calls * 1000.0 if llm.calls else 0.0)
        progress.counter(f"episode {i + 1}/{args.tasks}")
    progress.end_counter()
    result = {"median_ms_per_llm_call": round(statistics.median(per_call), 4),
              "median_scripted_llm_ms_per_call": round(statistics.median(llm_share), 4), "episodes": args.tasks}
    if args.json:
        print(json.dumps(result, sort_keys=True))
    else:
        print(f"harness time per LLM call: median {result['median_ms_per_llm_call']:.3f} ms over {args.tasks} "
              f"hard Base episodes (the scripted LLM itself: {result['median_scripted_llm_ms_per_call']:.3f} ms per call)")
    return 0
