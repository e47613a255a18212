"""Limits on what a command may start: worker processes at most the CPU count, workers deaf to Ctrl-C."""

from __future__ import annotations

import os
import signal
import sys


def cpu_count() -> int:
    """CPUs this process may run on (the affinity mask where the platform has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def cap_workers(requested: int) -> int:
    """``requested`` worker processes, capped at the CPU count with a note on stderr when capped."""
    cpus = cpu_count()
    if requested > cpus:
        print(f"lhref: note: --workers {requested} capped at {cpus}, the number of CPUs", file=sys.stderr)
        return cpus
    return requested


def ignore_interrupts() -> None:
    """Pool initializer: Ctrl-C reaches the parent, which stops the pool; workers print no tracebacks."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
