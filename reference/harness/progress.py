"""Progress and notes on stderr, shown only on a terminal or with ``--progress``.

On a terminal a person waits and wants to know why; in a log or a pipe, a failing command's
stderr must stay its single `lhref: error:` line, so progress (``episode 3/40``, a benchmark's
per-step figures) and notes (a capped worker count, a retried server) are left out there unless
asked for with ``--progress`` (`reference.cli` sets `FORCED`).
"""

from __future__ import annotations

import sys

FORCED = False  # --progress: show progress and notes whatever stderr is


def shown() -> bool:
    return FORCED or sys.stderr.isatty()


def note(text: str) -> None:
    """A remark about how the command runs (``lhref: note: ...``)."""
    if shown():
        print(f"lhref: {text}", file=sys.stderr, flush=True)


def line(text: str) -> None:
    """One line of a long run's progress, e.g. a benchmark's figures per step."""
    if shown():
        print(text, file=sys.stderr, flush=True)


def counter(text: str) -> None:
    """A count that overwrites itself (``episode 3/40``); `end_counter` moves past it."""
    if shown():
        print(text, file=sys.stderr, end="\r", flush=True)


def end_counter() -> None:
    if shown():
        print(file=sys.stderr, flush=True)
