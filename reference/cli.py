"""The `lhref` command line (also `python -m reference`).

Subcommands live in `reference.commands.*`, discovered in name order. Every
command has `--help`; bad input ends with one line on stderr and a non-zero
exit status, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
import threading

import reference
from reference import commands
from reference.commands import CommandError
from reference.harness import bounds, files, progress

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143  # 128 + SIGTERM, as a shell reports a process SIGTERM ended


def _command_modules():
    names = sorted(m.name for m in pkgutil.iter_modules(commands.__path__) if not m.name.startswith("_"))
    return [importlib.import_module(f"{commands.__name__}.{name}") for name in names]


class OneLineParser(argparse.ArgumentParser):
    """argparse with the one error path: a usage mistake is one `lhref: error:` line (exit 2), like any other."""

    def error(self, message: str):
        command = self.prog.removeprefix("lhref").strip()
        flag, _, rest = message.removeprefix("argument ").partition(": ")
        if message.startswith("argument ") and rest.startswith(flag.split("/")[-1]):  # "--seed must be ..."
            message = rest
        where = f"{command}: " if command else ""
        print(f"lhref: error: {where}{message} (see `{self.prog} --help`)", file=sys.stderr)
        raise UsageError(message)


class UsageError(Exception):
    """A command line argparse refused; already printed as one line."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="lhref",
        description="Reference implementation of TTA* and DAHLIA: algorithms, worlds, golden vectors, benchmarks.",
    )
    parser.add_argument("--version", action="version", version=f"lhref {reference.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    modules = _command_modules()
    for module in modules:
        if hasattr(module, "register"):  # a module may hold only benchmarks (register_bench)
            module.register(sub)
    benches = [m for m in modules if hasattr(m, "register_bench")]
    if benches:
        bench = sub.add_parser("bench", help="benchmarks whose figures go to docs/benchmarks.md",
                               description="Benchmarks; each prints its figures (--json for machine output).")
        bench_sub = bench.add_subparsers(dest="bench", metavar="BENCH", required=True)
        for module in benches:
            module.register_bench(bench_sub)
    _add_progress_flag(parser)
    return parser


def subcommands(parser: argparse.ArgumentParser) -> list[tuple[str, argparse.ArgumentParser]]:
    """(name, parser) of each subcommand of ``parser``, in order; an alias, which shares its command's
    parser, is left out."""
    out: dict[int, tuple[str, argparse.ArgumentParser]] = {}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, child in action.choices.items():
                out.setdefault(id(child), (name, child))
    return list(out.values())


def _add_progress_flag(parser: argparse.ArgumentParser, top: bool = True) -> None:
    """``--progress`` on every command and subcommand, before or after the command's name."""
    parser.add_argument("--progress", action="store_true", default=False if top else argparse.SUPPRESS,
                        help="show progress and notes on stderr even when it is not a terminal (a log, a pipe)")
    for _, child in subcommands(parser):
        _add_progress_flag(child, top=False)


_depth = 0  # main() nested inside main() (fixtures record/verify run commands in process)


def main(argv: list[str] | None = None) -> int:
    """Run one command; every failure ends as one `lhref: error:` line (exit 2), Ctrl-C as exit 130,
    SIGTERM as exit 143 after the same clean-up (worker pools stopped, staged writes discarded).

    Staged writes (`reference.harness.files`) land only when the command succeeds. A nested call
    passes Ctrl-C up instead of answering it, so the outer command stops at once.
    """
    global _depth
    try:
        args = build_parser().parse_args(argv)
    except UsageError:
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:  # Ctrl-C while the commands are still being imported
        if _depth:
            raise
        print("lhref: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    forced_before, progress.FORCED = progress.FORCED, progress.FORCED or args.progress
    _depth += 1
    if _depth == 1:
        safe_streams()
    if _depth == 1 and threading.current_thread() is threading.main_thread() and not bounds.in_worker():
        bounds.terminate_as_interrupt()  # a worker process keeps SIGTERM's default: its pool stops it that way
    try:
        status = int(args.handler(args) or 0)
        files.commit_staged()
        return status
    except KeyboardInterrupt as exc:
        files.discard_staged()
        if _depth > 1:
            raise
        if isinstance(exc, bounds.Terminated):
            print("lhref: terminated", file=sys.stderr)
            return EXIT_TERMINATED
        print("lhref: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader went away (`lhref ... | head`): nothing left to say
        files.discard_staged()
        sys.stderr.close()
        return 0
    except BaseException as exc:  # noqa: BLE001 - the one error path: a line, never a traceback
        files.discard_staged()
        if isinstance(exc, SystemExit):
            raise
        if os.environ.get("LHREF_DEBUG") and not expected_failure(exc):
            raise
        print(f"lhref: error: {error_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    finally:
        _depth -= 1
        progress.FORCED = forced_before


def expected_failure(exc: BaseException) -> bool:
    """A failure the command line words for a user (bad input, a dead server): no traceback, even with LHREF_DEBUG."""
    from reference.llm import LLMError

    return isinstance(exc, (CommandError, files.InputError, LLMError, OSError, UnicodeDecodeError, RecursionError,
                            MemoryError))


def safe_streams() -> None:
    """Text a terminal's encoding cannot show (a '±' under LANG=C) is escaped, not a crash after the work is done."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None and hasattr(stream, "reconfigure") and stream.encoding.lower().replace("-", "") != "utf8":
            stream.reconfigure(errors="backslashreplace")


def error_line(exc: BaseException) -> str:
    """One line for any failure; the known kinds are worded for a user, the rest named by type."""
    from reference.llm import LLMError

    if isinstance(exc, (CommandError, files.InputError)):
        text = str(exc)
    elif isinstance(exc, LLMError):
        text = f"the LLM failed: {exc}"
    elif isinstance(exc, OSError):
        text = f"{exc.strerror or exc}: {exc.filename or ''}".rstrip(": ")
    elif isinstance(exc, UnicodeDecodeError):
        text = f"an input is not UTF-8 text ({exc.reason} at byte {exc.start})"
    elif isinstance(exc, RecursionError):
        text = "an input is nested too deeply"
    elif isinstance(exc, MemoryError):
        text = "an input is too large to hold in memory"
    else:
        text = f"internal error: {type(exc).__name__}: {exc} (LHREF_DEBUG=1 shows the traceback)"
    return " ".join(text.split())  # exactly one line
