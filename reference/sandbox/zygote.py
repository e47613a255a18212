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
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        while True:
            try:
                job = wire.read_frame(plan_fd, 1 << 24)
            except wire.WireError:
                code = 0  # the host closed the socket: done
                break
            used = resource.getrusage(resource.RUSAGE_SELF)
            cpu = max(1, int(job["budgets"]["cpu_seconds"]))
            resource.setrlimit(resource.RLIMIT_CPU, (int(used.ru_utime + used.ru_stime) + 1 + cpu,
                                                     resource.RLIM_INFINITY))
            grown = _run(job, plan_fd, baseline)
            if grown:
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


def _run(job: dict, plan_fd: int, baseline_kb: int) -> bool:
    """One plan; its done frame says whether this worker retires after it (True: it does)."""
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
               "steps": outcome["steps"], "retire": grown}
    data = wire.frame(message)
    if len(data) > int(job["budgets"]["result_bytes"]):
        data = wire.frame({"t": "done", "status": "budget_exceeded", "steps": outcome["steps"], "retire": grown,
                           "error": {"type": "ResultSizeExceeded", "message": f"the plan's result exceeds "
                                     f"{job['budgets']['result_bytes']} bytes", "line": None}})
    wire.write_frame(plan_fd, data)
    return grown
