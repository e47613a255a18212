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


class Estimate:
    """The time a run of ``total`` steps has left, from the pace of the steps done so far.

    Shown with the progress it belongs to (on a terminal, or with --progress): the first finished
    step gives the first estimate, so a long benchmark says early how long it will take."""

    def __init__(self, total: int) -> None:
        import time
        self.total, self.done, self.started, self.clock = total, 0, time.monotonic(), time.monotonic

    def step(self, count: int = 1) -> str:
        """Count ``count`` more steps done; the estimate as text (``about 1 min 20 s left``)."""
        self.done += count
        left = (self.clock() - self.started) / max(self.done, 1) * max(self.total - self.done, 0)
        return "done" if self.done >= self.total else f"about {_duration(left)} left"


def _duration(seconds: float) -> str:
    seconds = round(seconds)
    return f"{seconds} s" if seconds < 60 else f"{seconds // 60} min {seconds % 60} s"
