"""`lhref golden check|regen|run|gen|compare|list`: the golden vectors (fixtures/golden/, see its README.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from reference import golden
from reference.commands import CommandError
from reference.golden import tools as golden_tools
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
    suite = _suite(args.suite)
    if sys.stdin is None:  # started with its standard input closed (`<&-`)
        raise CommandError("golden run reads input objects on stdin, and stdin is closed; give it a file or a pipe")
    for number, raw in enumerate(sys.stdin.buffer, start=1):
        if not raw.strip():
            continue
        print(golden.compact_json(_answer(suite, raw, number)), flush=True)
    return 0


def _answer(suite: golden.Suite, raw: bytes, number: int) -> dict:
    """The expected object for one stdin line, or {"error": ...} naming the line."""
    try:
        data = json.loads(raw.decode("utf-8"), parse_constant=_refuse_constant)
    except UnicodeDecodeError as exc:
        return {"error": f"stdin line {number}: not UTF-8 ({exc.reason} at byte {exc.start})"}
    except (ValueError, RecursionError) as exc:
        return {"error": f"stdin line {number}: not valid JSON: {exc}"}
    try:
        output = golden.run_input(suite, data)
        golden.compact_json(output)  # a result JSON cannot carry (an overflow to infinity) is out of the domain
    except golden.CaseError as exc:
        return {"error": f"stdin line {number}: {exc}"}
    except RecursionError:
        return {"error": f"stdin line {number}: input: nested too deeply"}
    except ValueError as exc:
        if "JSON compliant" not in str(exc):
            raise
        return {"error": f"stdin line {number}: input: the result overflows ({exc})"}
    return output


def _refuse_constant(name: str) -> None:
    raise ValueError(f"{name} is not JSON")


def _gen(args) -> int:
    suite = _suite(args.suite)
    try:
        for data in golden_tools.generate(suite, args.n, args.seed):
            print(golden.compact_json(data), flush=True)
    except golden.CaseError as exc:
        raise CommandError(str(exc)) from None
    return 0


def _compare(args) -> int:
    suite = _suite(args.suite)
    # bounded reads: a file over the input cap (256 MiB) is refused before it is read, as every input is
    expected = files.read_bytes(args.expected, "file of expected outputs").split(b"\n")
    actual = files.read_bytes(args.actual, "file of the port's outputs").split(b"\n")
    result = golden_tools.compare(suite, expected, actual)
    for line, problem in result.differences:
        print(f"line {line}: {problem}")
    print(f"golden compare: {result.agree} agree, {len(result.differences)} differ")
    return 1 if result.differences else 0


def _list(args) -> int:
    """Each suite with the number of its committed cases (files in its folder), without generating any."""
    for name in golden.all_suites():
        folder = golden.DEFAULT_DIR / name
        print(f"{name}\t{len(list(folder.glob('*.json'))) if folder.is_dir() else 0}")
    return 0
