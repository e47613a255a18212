"""`lhref bench real`: any LLM endpoint on a small fixed set of household and tabletop tasks.

Runs, for the first N tasks (``--tasks``, default 2) of each fixed list, TTA* and the CoT baseline
on household tasks (base split, simple goals, seed 0, under the benchmarks' shared per-task budget)
and DAHLIA (full framework, seed 0, at most ``--episodes`` episodes) on tabletop tasks, and prints
SR per method, the parse rate per purpose (`reference.harness.parse_audit`), LLM calls, prompt and
completion tokens as the server counted them, and the latency of one LLM call (median, p95).

Episodes run ``--concurrency`` at a time on threads, so that many requests are in flight against
a batching server. Each episode has its own LLM wrapper and its calls are kept in memory; the
results and the ``--record`` file are written in task order, so both are the same for any
concurrency when the answers are (a replay, the scripted LLMs; a server at temperature 0 that
batches requests may not give bit-identical answers). The scripted LLMs answer the same tasks for
comparison (``--llm scripted``: the household one for household tasks, the tabletop one for
tabletop tasks).
"""

from __future__ import annotations

import json
import time
from concurrent.futures import ThreadPoolExecutor

from reference.commands import CommandError

HOUSEHOLD_TASKS = ("base/simple/0", "base/simple/1", "base/simple/2", "base/simple/3")
HOUSEHOLD_METHODS = ("tta", "cot")
TABLETOP_TASKS = ("A", "B", "C", "D")
SEED = 0


def register_bench(bench_sub) -> None:
    from reference.harness.llm_flags import add_llm_arguments

    p = bench_sub.add_parser("real", help="SR, parse rates, tokens and latency of any LLM endpoint on a few tasks",
                             description="A small fixed set of household (TTA*, CoT) and tabletop (DAHLIA) tasks "
                                         "against --llm (scripted, replay:FILE or openai:URL).")
    add_llm_arguments(p)
    p.add_argument("--tasks", type=int, default=2, help=f"first N tasks of each list (1-{len(TABLETOP_TASKS)}; default 2)")
    p.add_argument("--episodes", type=int, default=1, help="DAHLIA episodes per task at most (default 1)")
    p.add_argument("--concurrency", type=int, default=1,
                   help="episodes (so requests) in flight at once; results do not depend on it (default 1)")
    p.add_argument("--log", metavar="FILE", help="write every unparsed answer with its reason (JSON Lines)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(handler=_bench_real)


def units(tasks: int) -> list[tuple[str, str]]:
    """The fixed (method, task) list, household first, in the order results are reported."""
    household = [(m, t) for t in HOUSEHOLD_TASKS[:tasks] for m in HOUSEHOLD_METHODS]
    return household + [("dahlia", t) for t in TABLETOP_TASKS[:tasks]]


def _backend(args):
    """The LLM shared by all episodes (replay, openai), or None for the scripted LLMs (one per episode)."""
    from reference.harness.llms import make_llm
    from reference.llm import LLMError

    if args.llm == "scripted":
        return None
    try:
        return make_llm(args.llm, args.model, None, None, args.api_key_env, args.llm_timeout,
                        text_only=args.llm_text_only).inner
    except LLMError as exc:
        raise CommandError(str(exc)) from None


def _run_unit(unit, backend, episodes: int) -> dict:
    from llm_stub.household import ScriptedHouseholdLLM
    from llm_stub.tabletop import ScriptedTabletopLLM
    from reference.harness.transcripts import RecordingLLM
    from reference.llm import LLMError, MeteredLLM

    method, task = unit
    scripted = ScriptedTabletopLLM if method == "dahlia" else ScriptedHouseholdLLM
    recorder = RecordingLLM(backend if backend is not None else scripted())
    metered = MeteredLLM(recorder)
    start = time.perf_counter()
    out = {"method": method, "task": task}
    try:
        out.update(_episode(method, task, metered, episodes))
    except LLMError as exc:  # the endpoint failed: the episode ends without a result, the run goes on
        out.update(success=False, error=str(exc))
    out.update(llm_calls=metered.calls, wall_s=round(time.perf_counter() - start, 3))
    return {"row": out, "calls": recorder.calls}


def _episode(method: str, task: str, llm, episodes: int) -> dict:
    if method == "dahlia":
        from reference import dahlia
        from reference.harness.tabletop import run_episode

        result, success, _ = run_episode(task, SEED, "full", llm, dahlia.Config(max_episodes=episodes, seed=SEED))
        return {"success": bool(success), "reported_success": result.reported_success,
                "episodes": len(result.episodes), "status": [e.status for e in result.episodes]}
    from reference.harness import household
    from reference.harness.bench_runner import run_episode

    split, difficulty, index = task.split("/")
    out = run_episode(method, household.task(split, difficulty, int(index)), SEED, llm_factory=lambda: llm)
    return {"success": bool(out["success"]), "gcr": round(out["gcr"], 4), "reason": out["reason"]}


def run_bench(args, backend) -> tuple[dict, list, list]:
    """The figures, the log of unparsed answers, and every episode's calls in task order."""
    from llm_stub.openai_compat import OpenAICompatLLM
    from reference.llm import LLMRequest, LLMResponse
    from reference.harness.parse_audit import audit

    todo = units(args.tasks)
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=args.concurrency) as pool:
        done = list(pool.map(lambda u: _run_unit(u, backend, args.episodes), todo))
    wall = time.perf_counter() - start
    calls = [c for d in done for c in d["calls"]]
    records = [(LLMRequest.from_json(c["request"]), LLMResponse(tuple(c["response"]["texts"]))) for c in calls]
    rates, log = audit(records)
    rows = [d["row"] for d in done]
    sr = {}
    for row in rows:
        sr.setdefault(row["method"], []).append(row["success"])
    figures = {"llm": args.llm if not args.llm.startswith("openai:") else "openai", "model": args.model,
               "tasks": args.tasks, "concurrency": args.concurrency, "episodes": rows,
               "sr": {m: round(sum(v) / len(v), 4) for m, v in sr.items()},
               "parse_rate": {p: r.as_dict() for p, r in rates.items()},
               "llm_calls": len(records), "wall_s": round(wall, 3),
               "calls_per_s": round(len(records) / wall, 3) if wall > 0 else None}
    if isinstance(backend, OpenAICompatLLM):
        figures["server"] = backend.stats.as_dict()
    return figures, log, records


def _write_records(path, records) -> None:
    """Append the calls to ``path``, staged: they land only when the command succeeds."""
    from llm_stub.recorded import record_line
    from reference.harness import files

    with open(files.staged_append(path), "a", encoding="utf-8", newline="\n") as out:
        for request, response in records:
            out.write(record_line(request, response) + "\n")


def first_failure(figures: dict) -> str | None:
    """The first episode that ended because the LLM failed, as one line; None when every answer came back."""
    for row in figures["episodes"]:
        if row.get("error") or "llm_error" in row.get("status", ()):
            reason = row.get("error") or "the LLM failed during the episode"
            return f"{row['method']} on {row['task']}: {reason}"
    return None


def _bench_real(args) -> int:
    from reference.harness import files

    if not 1 <= args.tasks <= len(TABLETOP_TASKS):
        raise CommandError(f"--tasks must be 1-{len(TABLETOP_TASKS)}, got {args.tasks}")
    if args.concurrency < 1 or args.episodes < 1:
        raise CommandError("--concurrency and --episodes must be at least 1")
    from reference.harness.llm_flags import replay_input
    files.check_paths({"--record": args.record, "--log": args.log}, replay_input(args.llm))
    figures, log, records = run_bench(args, _backend(args))
    failure = first_failure(figures)
    if failure is not None:  # a model that did not answer measured nothing: no figures, no files
        raise CommandError(f"bench real: the LLM failed, so there is no result: {failure}")
    if args.record:
        _write_records(args.record, records)
    if args.log:
        files.atomic_write_text(args.log, "".join(json.dumps(e, sort_keys=True) + "\n" for e in log))
    if args.json:
        print(json.dumps(figures, sort_keys=True))
    else:
        print(describe(figures))
    return 0


def describe(figures: dict) -> str:
    lines = [f"bench real: {figures['llm']} {figures['model']}".rstrip() +
             f", {figures['tasks']} task(s) per list, {figures['concurrency']} in flight"]
    lines += [f"  SR {method:7s} {rate:.2f}" for method, rate in figures["sr"].items()]
    lines.append("  parse rate per purpose (usable answers / answers):")
    for purpose, rate in figures["parse_rate"].items():
        shown = "-" if rate["rate"] is None else f"{rate['rate']:.2f}"
        lines.append(f"    {purpose:16s} {shown:>5s}  {rate['parsed']}/{rate['answers']}")
    lines.append(f"  LLM calls {figures['llm_calls']}  wall {figures['wall_s']:.1f} s  "
                 f"calls/s {figures['calls_per_s']}")
    server = figures.get("server")
    if server:
        latency = server["latency_s"]
        lines.append(f"  tokens: prompt {server['prompt_tokens']}  completion {server['completion_tokens']}  "
                     f"(cut at max_tokens: {server['truncated']})")
        lines.append(f"  latency per call: median {latency['median']} s  p95 {latency['p95']} s")
    return "\n".join(lines)
