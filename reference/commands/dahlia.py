"""`lhref dahlia` and `lhref bench table3|table4`: DAHLIA on the tabletop (docs/dahlia.md).

The loop is `reference.dahlia`; the world and the LLM are wired in
`reference.harness.tabletop`. Benchmarks score ground truth (`env.success()`)
after the loop ends; the loop itself only ever sees the reporter.
"""

from __future__ import annotations

import contextlib
import json
import sys

from reference.commands import CommandError
from reference.dahlia_variants import MAX_EPISODES, VARIANTS
from reference.harness import files, progress
from reference.harness.llm_flags import replay_input

TABLE3 = ("A", "B", "C", "D", "E", "F", "G", "H", "I", "J")
TABLE4 = ("G1", "G2", "G3", "G4", "G5", "G6", "G7", "G8", "G9", "G10")
BENCH_ORDER = ("cap", "planner-only", "random", "full")
# DAHLIA Tables III and IV (SR %), printed beside ours.
PAPER = {
    "cap": [86, 32, 42, 36, 10, 60, 38, 30, 22, 26, 6, 40, 32, 38, 0, 0, 44, 46, 0, 0],
    "planner-only": [100, 88, 96, 60, 42, 76, 60, 80, 90, 90, 58, 76, 92, 100, 42, 98, 88, 88, 12, 8],
    "random": [98, 96, 98, 50, 46, 68, 80, 92, 94, 80, 36, 38, 40, 90, 50, 90, 72, 66, 0, 0],
    "full": [100, 100, 100, 48, 42, 88, 72, 100, 90, 80, 50, 100, 100, 100, 50, 100, 100, 90, 18, 10],
}


def _add_llm_flags(parser) -> None:
    from reference.harness.llm_flags import add_llm_arguments
    add_llm_arguments(parser)


def register(subparsers) -> None:
    run = subparsers.add_parser("dahlia", help="run DAHLIA's planner/reporter loop on one tabletop task",
                                description="DAHLIA Sec. III: code plan -> sandbox -> reporter -> feedback, until the "
                                            "reporter confirms success or the episode limit.")
    run.add_argument("--task", required=True, help="task label (required): A-J (seen) or G1-G10 (unseen)")
    run.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed (default 0)")
    run.add_argument("--variant", default="full", choices=sorted(VARIANTS), help="framework (default full)")
    run.add_argument("--max-episodes", type=files.int_arg, default=MAX_EPISODES,
                     help=f"most planner/reporter episodes before giving up (default {MAX_EPISODES}; "
                          "open-loop variants run one)")
    _add_llm_flags(run)
    run.add_argument("--render", metavar="DIR", help="write before/after PNGs of every episode into DIR, built aside "
                                                   "and moved in when the run ends (default: none)")
    run.add_argument("--json", action="store_true", help="print one JSON object")
    run.add_argument("--trace", metavar="FILE",
                     help="write the run with every LLM call (prompts, camera images) and the scene before and after "
                          "each episode to FILE (JSON; lhref view reads it; default: none)")
    run.add_argument("--html", metavar="FILE",
                     help="also write the episode viewer: one self-contained HTML page that steps through the "
                          "episodes (prompt, code, actions, images, verdict, feedback; default: none)")
    run.set_defaults(handler=_dahlia)


def register_bench(bench_subparsers) -> None:
    for name, tasks, table in (("table3", TABLE3, "III"), ("table4", TABLE4, "IV")):
        bench = bench_subparsers.add_parser(name, help=f"DAHLIA Table {table}: SR per task and framework",
                                            description=f"Success rate over seeds 0..N-1 for each task of DAHLIA "
                                                        f"Table {table} and each framework, scored on the final state.")
        bench.add_argument("--seeds", type=files.int_arg, default=50, help="seeds per task (default 50)")
        bench.add_argument("--variants", default=",".join(BENCH_ORDER),
                           help=f"comma-separated frameworks (default {','.join(BENCH_ORDER)})")
        bench.add_argument("--tasks", default=",".join(tasks), help=f"comma-separated tasks (default {','.join(tasks)})")
        bench.add_argument("--json", action="store_true", help="print machine-readable JSON")
        bench.add_argument("--svg", metavar="FILE", help="also write a bar chart of SR per task and framework, the "
                                                         "paper's figures beside ours (default: none)")
        _add_llm_flags(bench)
        bench.set_defaults(handler=_bench, table=name)
    calibrate = bench_subparsers.add_parser(
        "dahlia-calibrate", help="re-run the scripted LLM's one-time calibration on CaP, Table III",
        description="Grid search of one multiplier per seen task family on the scripted LLM's (concept, geometry) "
                    "rates so that CaP's SR on A-J is nearest DAHLIA Table III. Prints the rates to paste into "
                    "llm_stub/tabletop/model.py CALIBRATED; uses CaP and A-J only (docs/llm-stub.md, tabletop card).")
    calibrate.add_argument("--seeds", type=files.int_arg, default=50, help="seeds per task (default 50)")
    calibrate.set_defaults(handler=_calibrate)


def _dahlia(args) -> int:
    from reference import dahlia
    from reference.harness.tabletop import make_llm, run_episode, tabletop_env
    from reference.harness.transcripts import RecordingLLM
    if args.max_episodes < 1:
        raise CommandError(f"--max-episodes must be at least 1, got {args.max_episodes}")
    files.check_paths({"--record": args.record, "--trace": args.trace, "--html": args.html, "--render": args.render},
                      replay_input(args.llm), folders=frozenset({"--render"}))
    llm = make_llm(args.llm, args.model, args.record, args.api_key_env, args.llm_timeout,
                   text_only=args.llm_text_only)
    config = dahlia.Config(max_episodes=args.max_episodes, seed=args.seed)
    tabletop_env(args.task, args.seed)  # bad task / seed: one-line error before anything runs
    keep = args.trace or args.html
    recording, views = RecordingLLM(llm), [] if keep else None
    with contextlib.ExitStack() as stack:
        render = stack.enter_context(files.StagedDir(args.render)) if args.render else None
        result, success, env = run_episode(args.task, args.seed, args.variant, recording if keep else llm, config,
                                           render, views)
        llm.check()  # a dead server or a replay miss is an error, not a failed episode
    episodes = [{"code": e.code, "status": e.status, "error": e.error, "actions": e.actions, "feedback": e.feedback,
                 "helpers": e.helpers, "report": e.report} for e in result.episodes]
    if keep:
        trace = run_trace(args, env.instruction, success, result, recording.calls, views)
    if args.trace:
        files.atomic_write_text(args.trace, json.dumps(trace, indent=1, sort_keys=True) + "\n")
    if args.html:
        write_viewer(args.html, trace)
    if args.json:
        print(json.dumps({"task": args.task, "seed": args.seed, "variant": args.variant,
                          "instruction": env.instruction, "success": success,
                          "reported_success": result.reported_success, "episodes": episodes,
                          "llm_calls": llm.calls, "error": result.error}, sort_keys=True))
        return _exit(result)
    print(f"Task {args.task} seed {args.seed} ({args.variant}): {env.instruction}")
    for i, e in enumerate(result.episodes, start=1):
        print("\n" + "\n".join(episode_account(i, e)))
    print(f"\nground truth: task {'done' if success else 'not done'} "
          f"(the reporter said {'done' if result.reported_success else 'not done'}); {plural(llm.calls, 'LLM call')}")
    return _exit(result)


def run_trace(args, instruction: str, success: bool, result, calls: list, views: list) -> dict:
    """What `--trace` writes and the viewer reads: the run, each episode for a reader, every LLM call, the scenes."""
    episodes = []
    for e in result.episodes:
        record = e.as_dict()
        record["code_status"] = code_status(e.status, e.error)
        record["actions"] = [{**a, "text": action_text(a)} for a in e.actions]
        episodes.append(record)
    return {"task": args.task, "seed": args.seed, "variant": args.variant, "instruction": instruction,
            "success": success, "reported_success": result.reported_success, "error": result.error,
            "episodes": episodes, "llm": calls, "views": views}


def write_viewer(path, trace: dict, where: str = "--html") -> None:
    """The episode viewer's page of a DAHLIA trace (`reference.pictures.viewer`); errors start with ``where``."""
    from reference.pictures.viewer import episode_page
    from reference.pictures.viewer_dahlia import dahlia_episode
    from reference.pictures.viewer_tta import ViewerError

    try:
        document = dahlia_episode(trace)
    except ViewerError as exc:
        raise CommandError(f"{where}: {exc}") from None
    title = f"DAHLIA ({trace['variant']}) on task {trace['task']}, seed {trace['seed']}"
    files.atomic_write_text(path, episode_page(document, title, trace["instruction"]))


def action_text(action: dict) -> str:
    """One action of the log as the plan called it."""
    return f"{action['call']}({', '.join(map(repr, action['args']))})"


def _exit(result) -> int:
    """A planner LLM failure the loop recorded makes the run an error: one line on stderr, exit status 2."""
    if result.error:
        print(f"lhref: error: {result.error}", file=sys.stderr)
        return 2
    return 0


def plural(count: int, noun: str) -> str:
    return f"{count} {noun}" + ("" if count == 1 else "s")


def code_status(status: str, error: dict | None) -> str:
    """What became of the plan's code, apart from whether the task got done."""
    words = {"ok": "code ran", "error": "code stopped with an error", "rejected": "code rejected by the sandbox",
             "budget_exceeded": "code stopped: over its step budget", "no_code": "no code in the answer"}
    text = words.get(status, f"code status {status}")
    if error:
        where = f" at line {error['line']}" if error.get("line") else ""
        text += f" ({error['type']}{where}: {error['message']})"
    return text


def episode_account(number: int, episode) -> list[str]:
    """One episode for a reader: code status and the reporter's verdict apart, the code, one action per line."""
    verdict = "task done" if episode.report and episode.report.get("success") else "task not done"
    lines = [f"=== episode {number}: {code_status(episode.status, episode.error)}; reporter: {verdict}"]
    for helper in episode.helpers:
        lines.append("# generated by parse_function:\n" + helper.rstrip())
    lines.append(episode.code.rstrip())
    lines.append(f"--- {plural(len(episode.actions), 'action')}" + (":" if episode.actions else ""))
    for a in episode.actions:
        lines.append(f"    {action_text(a)}" + ("" if a["ok"] else "   FAILED"))
    if episode.feedback:
        lines.append("--- feedback for the next episode:")
        lines += ["    " + line for line in episode.feedback]
    return lines


def bench_rates(tasks, variants, seeds: int, report=None, llm_factory=None) -> dict:
    """Success rate (%) per variant and task over seeds 0..seeds-1 (the scripted LLM unless llm_factory)."""
    from reference.harness.tabletop import make_llm, run_episode
    rates: dict[str, dict[str, float]] = {}
    estimate = progress.Estimate(len(variants) * len(tasks) * seeds)
    for variant in variants:
        rates[variant] = {}
        for task in tasks:
            wins = 0
            for seed in range(seeds):
                llm = llm_factory() if llm_factory else make_llm("scripted")
                result, success, _ = run_episode(task, seed, variant, llm)
                llm.check()  # an infrastructure failure is never scored as a failed episode
                if result.error:  # nor is a planner LLM failure the loop recorded
                    raise CommandError(f"{variant} {task} seed {seed}: {result.error}")
                wins += success
            rates[variant][task] = round(100.0 * wins / seeds, 1)
            if report:
                report(f"{variant} {task}: {wins}/{seeds} ({estimate.step(seeds)})")
    return rates


def _split(spec: str, allowed, what: str) -> list[str]:
    items = [s.strip() for s in spec.split(",") if s.strip()]
    bad = [s for s in items if s not in allowed]
    if not items or bad:
        raise CommandError(f"unknown {what} {', '.join(bad) or repr(spec)}; expected some of {','.join(allowed)}")
    return items


def _bench(args) -> int:
    from reference.dahlia_examples import EXAMPLE_SEEDS
    from reference.harness.tabletop import make_llm
    if not 1 <= args.seeds <= EXAMPLE_SEEDS.start:
        raise CommandError(f"--seeds must be in 1..{EXAMPLE_SEEDS.start} (the in-context examples' scenes use the "
                           f"seeds above), got {args.seeds}")
    all_tasks = TABLE3 + TABLE4
    tasks = _split(args.tasks, all_tasks, "task")
    variants = _split(args.variants, BENCH_ORDER, "variant")
    files.check_paths({"--record": args.record, "--svg": args.svg}, replay_input(args.llm))
    make_llm(args.llm, args.model, None, args.api_key_env, args.llm_timeout,
             text_only=args.llm_text_only)  # a bad --llm is one line before anything runs
    factory = lambda: make_llm(args.llm, args.model, args.record, args.api_key_env, args.llm_timeout,
                               text_only=args.llm_text_only)  # noqa: E731
    rates = bench_rates(tasks, variants, args.seeds, progress.line, factory)
    if args.svg:
        from reference.pictures.charts import grouped_bar_chart
        series = []
        for v in variants:
            series += [(f"{v} (ours)", [rates[v][t] for t in tasks]),
                       (f"{v} (paper)", [float(PAPER[v][all_tasks.index(t)]) for t in tasks])]
        files.atomic_write_text(args.svg, grouped_bar_chart(
            tasks, series, f"DAHLIA Table {'III' if args.table == 'table3' else 'IV'}: SR per task over "
                           f"{args.seeds} seed(s), LLM {args.llm}", "success rate (%)", "task"))
    if args.json:
        print(json.dumps({"table": args.table, "seeds": args.seeds, "success_rate": rates,
                          "paper": {v: {t: PAPER[v][all_tasks.index(t)] for t in tasks} for v in variants}},
                         sort_keys=True))
        return 0
    print(f"SR (%) over {args.seeds} seeds, LLM {args.llm}; paper's figure in brackets")
    print(f"{'framework':14s}" + "".join(f"{t:>11s}" for t in tasks))
    for v in variants:
        cells = "".join(f"{rates[v][t]:>6.0f} [{PAPER[v][all_tasks.index(t)]:>3d}]" for t in tasks)
        print(f"{v:14s}{cells}")
    return 0


CALIBRATION_GRID = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0)


def _calibrate(args) -> int:
    """The calibration of docs/llm-stub.md, tabletop card: CaP on A-J only, one multiplier per family."""
    from reference.harness.tabletop import tabletop_env
    if args.seeds < 1:
        raise CommandError(f"--seeds must be at least 1, got {args.seeds}")
    from llm_stub import tabletop as stub
    from llm_stub.tabletop.tasks import family_of
    from reference.harness.llms import CheckedLLM
    chosen = {}
    for i, task in enumerate(TABLE3):
        family = family_of(tabletop_env(task, 0).instruction)[0]
        prior = stub.CALIBRATION_PRIOR[family]
        best = None
        for k in CALIBRATION_GRID:
            rates = {**stub.BASE_RATES, family: (min(0.95, round(prior[0] * k, 3)), min(0.95, round(prior[1] * k, 3)))}
            sr = bench_rates([task], ["cap"], args.seeds, llm_factory=lambda r=rates: CheckedLLM(
                stub.ScriptedTabletopLLM(r)))["cap"][task]
            if best is None or abs(sr - PAPER["cap"][i]) < best[0]:
                best = (abs(sr - PAPER["cap"][i]), k, sr, rates[family])
        chosen[family] = best[3]
        progress.line(f"{task} {family}: CaP {best[2]:.0f} [{PAPER['cap'][i]}] with x{best[1]} -> {best[3]}")
    print(json.dumps(chosen, sort_keys=True))
    return 0
