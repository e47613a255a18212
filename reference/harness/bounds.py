"""Limits on what a command may start: worker processes at most the CPU count, workers deaf to Ctrl-C and
bound to their parent, SIGTERM handled like Ctrl-C."""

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
        from reference.harness import progress
        progress.note(f"note: --workers {requested} capped at {cpus}, the number of CPUs")
        return cpus
    return requested


def in_worker() -> bool:
    """True in a worker process of a multiprocessing pool (which runs commands in process, as fixtures verify)."""
    multiprocessing = sys.modules.get("multiprocessing")
    return multiprocessing is not None and multiprocessing.parent_process() is not None


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would be, so the same clean-up runs: staged writes are discarded and a
    worker pool is stopped on the way out (the default action would kill the parent alone and leave its
    workers running)."""


def _raise_terminated(signum, frame) -> None:
    raise Terminated


def terminate_as_interrupt() -> None:
    """SIGTERM raises `Terminated` in the main thread from now on."""
    signal.signal(signal.SIGTERM, _raise_terminated)


def ignore_interrupts() -> None:
    """Pool initializer: Ctrl-C reaches the parent, which stops the pool; workers print no tracebacks.

    A worker also ends when its parent dies without stopping the pool (SIGKILL): on Linux the kernel
    sends it SIGTERM (PR_SET_PDEATHSIG); the parent check after the call closes the race with a parent
    that died first.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        import ctypes
        import multiprocessing

        PR_SET_PDEATHSIG = 1
        try:
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
        except (OSError, AttributeError):
            return
        parent = multiprocessing.parent_process()
        if parent is not None and os.getppid() != parent.pid:
            os._exit(1)


def ordered_map(function, items, workers: int):
    """``function(item)`` for every item, ``workers`` at a time on threads, yielded in the items' order.

    The threads are daemons: Ctrl-C or SIGTERM ends the command at once, even while a call waits on a
    slow server (a `ThreadPoolExecutor` would make the process wait for every call in flight). The first
    exception a call raises is raised here, in order, and no further item is started.
    """
    import threading

    items = list(items)
    outcomes: list[tuple[bool, object] | None] = [None] * len(items)
    state = {"next": 0, "stop": False}
    changed = threading.Condition()

    def work() -> None:
        # Ctrl-C and SIGTERM go to the caller's thread, which answers them (the kernel hands a process's
        # signal to any thread that does not block it).
        signal.pthread_sigmask(signal.SIG_BLOCK, (signal.SIGINT, signal.SIGTERM))
        while True:
            with changed:
                if state["stop"] or state["next"] >= len(items):
                    return
                index = state["next"]
                state["next"] += 1
            try:
                outcome = (True, function(items[index]))
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread, raised there
                outcome = (False, exc)
            with changed:
                outcomes[index] = outcome
                state["stop"] = state["stop"] or not outcome[0]
                changed.notify_all()

    for _ in range(max(1, min(workers, len(items)))):
        threading.Thread(target=work, daemon=True).start()
    for index in range(len(items)):
        with changed:
            while outcomes[index] is None:
                changed.wait(0.1)  # a bounded wait, so that Ctrl-C is answered promptly
            ok, value = outcomes[index]
            outcomes[index] = None
        if not ok:
            with changed:
                state["stop"] = True
            raise value
        yield value
