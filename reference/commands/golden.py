"""`lhref golden check|regen|run|list`: the golden vectors (fixtures/golden/, see its README.md)."""

from __future__ import annotations

import sys
from pathlib import Path

from reference import golden
from reference.commands import CommandError
from reference.harness import files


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
                                description="For fuzzing a port: each stdin line is one case 'input' object; each "
                                            "output line is the compact 'expected' object, in order.")
    run.add_argument("suite", help="suite name, e.g. task_tree.execute")
    run.set_defaults(handler=_run)

    listing = golden_sub.add_parser("list", help="list the suites and their case counts",
                                    description="Print one line per suite: its name, a tab, and how many cases its "
                                                "generator makes.")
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
        print(f"{name}: {count} cases", file=sys.stderr)
    return 0


def _run(args) -> int:
    suites = golden.all_suites()
    if args.suite not in suites:
        raise CommandError(f"unknown suite {args.suite!r}; known: {', '.join(suites)}")
    suite = suites[args.suite]
    for number, raw in enumerate(sys.stdin.buffer, start=1):
        where = f"stdin line {number}"
        line = files.decode_utf8(raw, where)
        if not line.strip():
            continue
        try:
            data = files.loads_json(line, where)
            expected = golden.run_input(suite, data)
        except golden.CaseError as exc:
            raise CommandError(f"stdin line {number}: {exc}") from None
        print(golden.compact_json(expected), flush=True)
    return 0


def _list(args) -> int:
    for name, suite in golden.all_suites().items():
        print(f"{name}\t{len(suite.cases())}")
    return 0
