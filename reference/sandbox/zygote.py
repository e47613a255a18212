"""The fork server behind `reference.sandbox.process`, and the plan processes (workers) it forks.

Started with PYTHONHASHSEED=0 and ``-S`` (no site-packages: it never imports
numpy, pymunk or a world), it reads requests from its control socket, each with
an address-space limit and two file descriptors (the plan socket and the pipe
for the worker's own output), forks one worker, tells the host its pid, waits
for it and reports its wait status. It exits when the host closes the socket.

A worker sets its limits once, then runs the plans the host sends, one at a
time, each with a fresh interpreter and a CPU limit of its own (the soft
RLIMIT_CPU moved to the CPU used so far plus the plan's budget). It exits when
the host closes the plan socket, after a MemoryError, or when its heap has grown
past ``RETIRE_RSS_KB`` (so that one plan's leftovers cannot change the next).
"""

from __future__ import annotations

import gc
import math
import os
import resource
import signal
import socket
import sys

from reference.sandbox import wire
from reference.sandbox.budgets import Budgets
from reference.sandbox.interpreter import execute
from reference.sandbox.wire import decode_reply, encode_call

MEMORY_EXIT = 3  # as process.MEMORY_EXIT
RETIRE_RSS_KB = 64 * 1024  # a worker whose peak resident size grew by more than this retires after its plan


def main(control_fd: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the host handles interrupts and kills what it must
    control = socket.socket(fileno=control_fd)
    import reference.sandbox  # noqa: F401  (loaded once here, so that every child starts warm)
    while True:
        try:
            header, fds, _, _ = socket.recv_fds(control, wire.HEADER.size, 2)
        except OSError:
            return
        if not header:
            return
        try:
            while len(header) < wire.HEADER.size:
                more = control.recv(wire.HEADER.size - len(header))
                if not more:
                    return
                header += more
            (length,) = wire.HEADER.unpack(header)
            job = wire.parse(_read(control, length))
            if len(fds) != 2:
                raise wire.WireError("a job without its two descriptors")
        except (OSError, wire.WireError) as exc:
            for fd in fds:
                os.close(fd)
            _send(control, {"error": str(exc)})
            continue
        plan_fd, out_fd = fds
        gc.freeze()  # the worker's collections then never touch (and copy) the pages of the server's objects
        pid = os.fork()
        if pid == 0:
            control.close()
            _worker(int(job["memory_bytes"]), plan_fd, out_fd)  # never returns
        os.close(plan_fd)
        os.close(out_fd)
        _send(control, {"pid": pid})
        _, status = os.waitpid(pid, 0)
        _send(control, {"wait": status})


def _read(sock: socket.socket, n: int) -> bytes:
    chunks, left = [], n
    while left:
        chunk = sock.recv(min(left, 1 << 20))
        if not chunk:
            raise wire.WireError("the host closed the control socket")
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _send(control: socket.socket, message: dict) -> None:
    try:
        control.sendall(wire.frame(message))
    except OSError:
        sys.exit(0)


def _worker(memory: int, plan_fd: int, out_fd: int) -> None:
    """A plan process: own process group, limits, streams to the capture pipe; plans until told to stop."""
    code = 1
    try:
        os.setpgid(0, 0)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        devnull = os.open(os.devnull, os.O_RDONLY)
        os.dup2(devnull, 0)
        os.dup2(out_fd, 1)
        os.dup2(out_fd, 2)
        os.close(out_fd)
        os.close(devnull)
        memory_in_force = lower_limit(resource.RLIMIT_AS, memory)
        lower_limit(resource.RLIMIT_FSIZE, 0)
        lower_limit(resource.RLIMIT_CORE, 0)
        cpu_soft, cpu_hard = (_finite(v) for v in resource.getrlimit(resource.RLIMIT_CPU))
        cpu_ceiling = min(cpu_soft, cpu_hard - 1)  # at the hard limit the kernel sends SIGKILL, not SIGXCPU
        baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        while True:
            try:
                job = wire.read_frame(plan_fd, 1 << 24)
            except wire.WireError:
                code = 0  # the host closed the socket: done
                break
            cpu, cpu_in_force, last = plan_cpu_limit(int(job["budgets"]["cpu_seconds"]), cpu_ceiling)
            inherited = {"memory_bytes": memory_in_force} if memory_in_force < memory else {}
            if cpu_in_force < cpu:
                inherited["cpu_seconds"] = cpu_in_force
            grown = _run(job, plan_fd, baseline, inherited, last)
            if grown or last:
                code = 0
                break
    except MemoryError:
        code = MEMORY_EXIT
    except BaseException:  # noqa: BLE001 - the host reads the exit status; nothing may escape the worker
        code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except BaseException:  # noqa: BLE001
            pass
        os._exit(code)


def _finite(value: int) -> int | float:
    return math.inf if value == resource.RLIM_INFINITY else value


def lower_limit(kind: int, wanted: int) -> int:
    """Set a limit to ``wanted`` or to the inherited one if that is lower, soft and hard alike; the limit in force.

    Only ever lowers: a process may not raise its hard limit, so under an inherited finite limit (``ulimit -v``
    in a CI runner) asking for more would fail and end every plan."""
    soft, hard = resource.getrlimit(kind)
    hard_now = min(_finite(hard), wanted)
    soft_now = min(_finite(soft), hard_now)
    resource.setrlimit(kind, (int(soft_now), int(hard_now)))
    return int(soft_now)


def plan_cpu_limit(budget: int, ceiling: int | float) -> tuple[int, int, bool]:
    """Move the soft RLIMIT_CPU to the CPU used so far plus the plan's budget: (budget, seconds in force, last).

    The hard limit is never touched, and the soft one never goes above ``ceiling`` (the inherited soft limit,
    and a second below an inherited hard one). ``last`` says that a next plan might get less than its budget in
    this process: it then retires after this plan, and the next plan gets a fresh one, whose CPU count starts at 0.
    """
    budget = max(1, budget)
    used = resource.getrusage(resource.RUSAGE_SELF)
    start = int(used.ru_utime + used.ru_stime) + 1
    limit = max(0, min(start + budget, ceiling))
    hard = resource.getrlimit(resource.RLIMIT_CPU)[1]
    resource.setrlimit(resource.RLIMIT_CPU, (int(limit), hard))
    in_force = budget if limit == start + budget else int(max(0, limit - start))
    return budget, in_force, limit + 1 + budget > ceiling


class _ChildChannel:
    """Provided calls as messages to the host; the plan's new printed text and its step count ride along."""

    def __init__(self, plan_fd: int, budgets: dict) -> None:
        self.fd, self.budgets, self.interpreter, self.sent_printed = plan_fd, Budgets(**budgets), None, 0

    def news(self) -> dict:
        interp = self.interpreter
        printed = interp.printed[self.sent_printed:]
        self.sent_printed = len(interp.printed)
        return {"printed": "".join(printed), "steps": interp.steps}

    def __call__(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        budgets = self.budgets
        payload = encode_call(self.interpreter, budgets, name, args, kwargs)
        data = wire.frame({"t": "call", "name": name, "args": payload, "line": line, **self.news()})
        if len(data) > budgets.result_bytes:
            raise self.interpreter.exhaust("SizeLimitExceeded", f"the arguments of {name}() exceed "
                                           f"{budgets.result_bytes} bytes")
        wire.write_frame(self.fd, data)
        return decode_reply(wire.read_frame(self.fd, 1 << 30))


def _run(job: dict, plan_fd: int, baseline_kb: int, inherited: dict, last: bool) -> bool:
    """One plan; its done frame says whether this worker retires after it (True: it does, also when ``last``)
    and, before the plan runs, which limits are in force where an inherited one is lower than the plan's
    budget (``inherited``; no frame when there is none), so that the host knows them even if the plan dies."""
    if inherited:
        wire.write_frame(plan_fd, wire.frame({"t": "limits", "limits": inherited}))
    channels: list[_ChildChannel] = []

    def factory() -> _ChildChannel:
        channels.append(_ChildChannel(plan_fd, job["budgets"]))
        return channels[0]

    outcome = execute(job, factory)
    news = channels[0].news() if channels and channels[0].interpreter is not None else {}
    channels.clear()
    gc.collect()
    grown = (outcome["error"] or {}).get("type") == "MemoryBudgetExceeded" or \
        resource.getrusage(resource.RUSAGE_SELF).ru_maxrss > baseline_kb + RETIRE_RSS_KB
    message = {"t": "done", "status": outcome["status"], "error": outcome["error"], **news,
               "steps": outcome["steps"], "retire": grown or last}
    data = wire.frame(message)
    if len(data) > int(job["budgets"]["result_bytes"]):
        data = wire.frame({"t": "done", "status": "budget_exceeded", "steps": outcome["steps"], "retire": grown or last,
                           "error": {"type": "ResultSizeExceeded", "message": f"the plan's result exceeds "
                                     f"{job['budgets']['result_bytes']} bytes", "line": None}})
    wire.write_frame(plan_fd, data)
    return grown
