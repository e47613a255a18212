"""The fork server behind `reference.sandbox_process`, and the plan's child process it forks.

Started with PYTHONHASHSEED=0 and ``-S`` (no site-packages: it never imports
numpy, pymunk or a world), it reads jobs from its control socket, each with two
file descriptors (the plan's socket and the pipe for the child's own output),
forks one child per job, tells the host the child's pid, waits for it and
reports its wait status. It exits when the host closes the control socket.
"""

from __future__ import annotations

import os
import resource
import signal
import socket
import sys

from reference import sandbox_wire as wire

MEMORY_EXIT = 3  # as sandbox_process.MEMORY_EXIT


def main(control_fd: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the host handles interrupts and kills what it must
    control = socket.socket(fileno=control_fd)
    import reference.sandbox  # noqa: F401  (loaded once here, so that every child starts warm)
    import reference.sandbox_process  # noqa: F401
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
        pid = os.fork()
        if pid == 0:
            control.close()
            _child(job, plan_fd, out_fd)  # never returns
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


def _child(job: dict, plan_fd: int, out_fd: int) -> None:
    """The plan's process: own process group, limits, streams to the capture pipe, run, report, exit."""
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
        budgets = job["budgets"]
        memory, cpu = int(budgets["memory_bytes"]), max(1, int(budgets["cpu_seconds"]))
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
        resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        code = _run(job, plan_fd)
    except MemoryError:
        code = MEMORY_EXIT
    except BaseException:  # noqa: BLE001 - the host reads the exit status; nothing may escape the child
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
        self.fd, self.budgets, self.interpreter, self.sent_printed = plan_fd, budgets, None, 0

    def news(self) -> dict:
        interp = self.interpreter
        printed = interp.printed[self.sent_printed:]
        self.sent_printed = len(interp.printed)
        return {"printed": "".join(printed), "steps": interp.steps}

    def __call__(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        from reference.sandbox import Budgets
        from reference.sandbox_process import decode_reply, encode_call
        budgets = Budgets(**self.budgets)
        payload = encode_call(self.interpreter, budgets, name, args, kwargs)
        data = wire.frame({"t": "call", "name": name, "args": payload, "line": line, **self.news()})
        if len(data) > budgets.result_bytes:
            raise self.interpreter.exhaust("SizeLimitExceeded", f"the arguments of {name}() exceed "
                                           f"{budgets.result_bytes} bytes")
        wire.write_frame(self.fd, data)
        return decode_reply(wire.read_frame(self.fd, 1 << 30))


def _run(job: dict, plan_fd: int) -> int:
    from reference.sandbox import execute
    channels: list[_ChildChannel] = []

    def factory() -> _ChildChannel:
        channels.append(_ChildChannel(plan_fd, job["budgets"]))
        return channels[0]

    outcome = execute(job, factory)
    news = channels[0].news() if channels and channels[0].interpreter is not None else {}
    message = {"t": "done", "status": outcome["status"], "error": outcome["error"], **news,
               "steps": outcome["steps"]}
    data = wire.frame(message)
    if len(data) > int(job["budgets"]["result_bytes"]):
        data = wire.frame({"t": "done", "status": "budget_exceeded", "steps": outcome["steps"],
                           "error": {"type": "ResultSizeExceeded", "message": f"the plan's result exceeds "
                                     f"{job['budgets']['result_bytes']} bytes", "line": None}})
    wire.write_frame(plan_fd, data)
    return 0
