"""The `lhref` command line (also `python -m reference`).

Subcommands live in `reference.commands.*`, discovered in name order. Every
command has `--help`; bad input ends with one line on stderr and a non-zero
exit status, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

import reference
from reference import commands
from reference.commands import CommandError

EXIT_BAD_INPUT = 2


def _command_modules():
    names = sorted(m.name for m in pkgutil.iter_modules(commands.__path__) if not m.name.startswith("_"))
    return [importlib.import_module(f"{commands.__name__}.{name}") for name in names]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lhref",
        description="Reference implementation of TTA* and DAHLIA: algorithms, worlds, golden vectors, benchmarks.",
    )
    parser.add_argument("--version", action="version", version=f"lhref {reference.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    modules = _command_modules()
    for module in modules:
        module.register(sub)
    benches = [m for m in modules if hasattr(m, "register_bench")]
    if not benches:
        return parser
    bench = sub.add_parser("bench", help="benchmarks whose figures go to docs/benchmarks.md",
                           description="Benchmarks; each prints its figures (--json for machine output).")
    bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH", required=True)
    for module in benches:
        module.register_bench(bench_sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except CommandError as exc:
        print(f"lhref: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader went away (`lhref ... | head`): nothing left to say
        sys.stderr.close()
        return 0
    except OSError as exc:
        print(f"lhref: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("lhref: interrupted", file=sys.stderr)
        return 130
