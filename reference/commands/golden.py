"""`lhref golden check|regen|run|gen|compare|conform|list`: the golden vectors (fixtures/golden/, see its README.md)."""

from __future__ import annotations

import json
import shlex
import sys
from pathlib import Path

from reference import golden
from reference.commands import CommandError
from reference.golden.port import SUITE_VARIABLE, PortError
from reference.harness import files, progress


def register(sub) -> None:
    parser = sub.add_parser("golden", help="check, regenerate or run the golden vectors",
                            description="The golden vectors in fixtures/golden/: the contract ports check against.")
    golden_sub = parser.add_subparsers(dest="golden_command", metavar="ACTION", required=True)

    check = golden_sub.add_parser("check", help="verify every case file; name each one that fails",
                                  description="Recompute each case's expected output from its input and compare. "
                                              "Exit status 1 when any case fails or is malformed.")
    check.add_argument("directory", nargs="?", type=Path, default=golden.DEFAULT_DIR,
                       help="a golden root (one folder per suite) or one suite's folder (default: fixtures/golden)")
    check.add_argument("--quiet", action="store_true", help="print only failures and the summary")
    check.set_defaults(handler=_check)

    regen = golden_sub.add_parser("regen", help="rewrite every case from its generator",
                                  description="Rewrite every case file from the suites' generators "
                                              "(a second run changes no byte) and delete stale ones.")
    regen.add_argument("--out", type=Path, default=golden.DEFAULT_DIR, help="golden root to write (default: fixtures/golden)")
    regen.add_argument("--suite", help="regenerate this suite only (default: every suite; `lhref golden list` names them)")
    regen.set_defaults(handler=_regen)

    run = golden_sub.add_parser("run", help="read input objects (JSON Lines) on stdin, print expected objects",
                                description="For fuzzing a port: each non-blank stdin line is one case 'input' "
                                            "object; each output line is the compact 'expected' object, in order. "
                                            "A line outside the suite's domain (not UTF-8, not JSON, a bad field) "
                                            "is answered with {\"error\": message}.")
    run.add_argument("suite", help="suite name, e.g. task_tree.execute")
    run.set_defaults(handler=_run)

    gen = golden_sub.add_parser("gen", help="print random valid inputs of a suite (JSON Lines)",
                                description="Random valid 'input' objects, one per line, for fuzzing a port with "
                                            "`golden run` and `golden compare`. The same --n and --seed print the "
                                            "same lines.")
    gen.add_argument("suite", help="suite name, e.g. costs.score")
    gen.add_argument("--n", type=int, default=100, help="number of inputs (default 100)")
    gen.add_argument("--seed", type=int, default=0, help="seed of the stream (default 0)")
    gen.set_defaults(handler=_gen)

    compare = golden_sub.add_parser("compare", help="compare two output streams with the suite's number rule",
                                    description="Compare EXPECTED and ACTUAL (JSON Lines of outputs, line by line) as "
                                                "JSON values: numbers by value however they are printed, within the "
                                                "suite's tolerance; two error objects agree whatever their messages. "
                                                "Exit status 1 when any line differs.")
    compare.add_argument("suite", help="suite name, e.g. costs.score")
    compare.add_argument("expected", type=Path, help="outputs of `lhref golden run SUITE`")
    compare.add_argument("actual", type=Path, help="outputs of your port")
    compare.set_defaults(handler=_compare)

    conform = golden_sub.add_parser(
        "conform", help="check a port: every vector, generated and hostile inputs, the papers' invariants",
        description="Run the port's program over each suite's golden inputs, generated inputs and (with --hostile) "
                    "hostile inputs, compare its answers with the reference's (as `golden compare` does), check "
                    "the papers' invariants on its own answers, and print one line per suite and the first "
                    "disagreements shrunk to small inputs. The program speaks `golden run`'s protocol: it gets "
                    f"the suite as its last argument (and in ${SUITE_VARIABLE}), reads one input per stdin "
                    "line and writes one JSON answer per line. A crash, a hang, too few lines or invalid JSON is "
                    "a failure. Exit status 0 only when every suite holds, 1 otherwise.")
    conform.add_argument("--port", required=True, metavar="CMD",
                         help="the port's command line, split like a shell would (e.g. \"node port.mjs\")")
    conform.add_argument("--suites", metavar="S,...", help="comma-separated suites (default: every suite)")
    conform.add_argument("--n", type=files.int_arg, default=100, help="generated inputs per suite (default 100)")
    conform.add_argument("--seed", type=files.seed_arg, default=0, help="seed of the generated inputs (default 0)")
    conform.add_argument("--hostile", action="store_true", help="also send the documented hostile inputs")
    conform.add_argument("--timeout", type=files.seconds_arg, default=10.0, metavar="SECONDS",
                         help="the longest wait for one answer line (default 10)")
    conform.add_argument("--json", action="store_true", help="print the report as one JSON object")
    conform.set_defaults(handler=_conform)

    listing = golden_sub.add_parser("list", help="list the suites and their case counts",
                                    description="Print one line per suite: its name, a tab, and how many cases it has "
                                                "in fixtures/golden/ (what its generator makes: a fresh regen "
                                                "reproduces them, tests/test_golden.py), without generating any.")
    listing.set_defaults(handler=_list)


def _check(args) -> int:
    try:
        results = golden.check(args.directory)
    except golden.CaseError as exc:
        raise CommandError(str(exc)) from None
    if not results:
        raise CommandError(f"{args.directory}: no case files found")
    failed = [r for r in results if r.problem]
    for result in results:
        if result.problem:
            print(f"FAIL {result.path}: {result.problem}")
        elif not args.quiet:
            print(f"ok   {result.path}")
    print(f"golden check: {len(results) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


def _regen(args) -> int:
    if args.suite is not None and args.suite not in golden.all_suites():
        raise CommandError(f"unknown suite {args.suite!r}; known: {', '.join(golden.all_suites())}")
    files.check_output_dir(args.out, "--out folder")
    try:
        with files.SwappedDir(args.out) as work:  # built aside, swapped in whole: Ctrl-C leaves --out as it was
            counts = golden.regen(work, only=args.suite)
    except golden.CaseError as exc:
        raise CommandError(str(exc)) from None
    for name, count in counts.items():
        print(f"{name}: {count} cases")
    return 0


def _suite(name: str) -> golden.Suite:
    suites = golden.all_suites()
    if name not in suites:
        raise CommandError(f"unknown suite {name!r}; known: {', '.join(suites)}")
    return suites[name]


def _run(args) -> int:
    from reference.golden import tools as golden_tools
    suite = _suite(args.suite)
    if sys.stdin is None:  # started with its standard input closed (`<&-`)
        raise CommandError("golden run reads input objects on stdin, and stdin is closed; give it a file or a pipe")
    for number, raw in enumerate(sys.stdin.buffer, start=1):
        if not raw.strip():
            continue
        sys.stdout.buffer.write(golden_tools.answer_text(suite, raw, number))  # bytes: the locale cannot change them
        sys.stdout.buffer.flush()
    return 0


def _gen(args) -> int:
    from reference.golden import tools as golden_tools
    suite = _suite(args.suite)
    try:
        for data in golden_tools.generate(suite, args.n, args.seed):
            print(golden.compact_json(data), flush=True)
    except golden.CaseError as exc:
        raise CommandError(str(exc)) from None
    return 0


def _compare(args) -> int:
    from reference.golden import tools as golden_tools
    suite = _suite(args.suite)
    # bounded reads: a file over the input cap (256 MiB) is refused before it is read, as every input is
    expected = files.read_bytes(args.expected, "file of expected outputs").split(b"\n")
    actual = files.read_bytes(args.actual, "file of the port's outputs").split(b"\n")
    result = golden_tools.compare(suite, expected, actual)
    for line, problem in result.differences:
        print(f"line {line}: {problem}")
    print(f"golden compare: {result.agree} agree, {len(result.differences)} differ")
    return 1 if result.differences else 0


def _conform(args) -> int:
    from reference.golden import conform as golden_conform
    try:
        argv = shlex.split(args.port)
    except ValueError as exc:
        raise CommandError(f"--port: {exc}") from None
    if not argv:
        raise CommandError("--port: the command is empty")
    if args.n < 0:
        raise CommandError(f"--n must be >= 0, got {args.n}")
    names = list(golden.all_suites()) if args.suites is None else \
        list(dict.fromkeys(s.strip() for s in args.suites.split(",")))  # each suite once, in the order given
    suites = [_suite(name) for name in names]
    try:  # the suite being checked, on a terminal or with --progress
        reports = golden_conform.conform(argv, suites, args.n, args.seed, args.hostile, args.timeout,
                                         lambda name: progress.line(f"conform: {name} ..."))
    except PortError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print(json.dumps(golden_conform.to_json(argv, reports), ensure_ascii=False, sort_keys=True))
    else:
        sys.stdout.write(golden_conform.render(args.port, reports))
    return 0 if golden_conform.ok(reports) else 1


def _list(args) -> int:
    """Each suite with the number of its committed cases (files in its folder), without generating any."""
    for name in golden.all_suites():
        folder = golden.DEFAULT_DIR / name
        print(f"{name}\t{len(list(folder.glob('*.json'))) if folder.is_dir() else 0}")
    return 0
