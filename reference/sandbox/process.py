"""The second layer of the sandbox: the plan runs in a child process under OS limits (docs/sandbox.md).

A small fork server (`reference.sandbox.zygote`) is started once per host
process with a fixed PYTHONHASHSEED and without numpy, pymunk or the world; it
forks a plan process, which sets its limits (RLIMIT_AS, RLIMIT_FSIZE 0,
RLIMIT_CORE 0, and a soft RLIMIT_CPU per plan), joins a process group of its own
and runs the checked plans it is sent, one at a time, each with a fresh
interpreter; every provided call is a message to this process (`CallHost`).
Here the host waits on the plan socket with the wall-clock deadline, kills the
plan process's group when it passes, reads frames bounded in bytes, keeps the
plan process's own stdout/stderr (capped) as data, and turns whatever happened
(a result, a signal, an exit code, garbage, silence) into an outcome. A killed
or dead plan process is replaced by a fresh fork for the next plan.

Where fork or AF_UNIX sockets are missing (not POSIX), or when asked, the plan
runs in this process through the same channel and host, with the interpreter's
budgets only: no memory, CPU or wall-clock kill (``isolation`` says which ran).
"""

from __future__ import annotations

import os
import select
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from reference.sandbox import wire
from reference.sandbox.errors import MESSAGE_BYTES
from reference.sandbox.host import CallHost, HostBudgetExceeded
from reference.sandbox.interpreter import execute
from reference.sandbox.sizes import cut
from reference.sandbox.wire import decode_call, decode_reply, encode_call, encode_reply

MEMORY_EXIT = 3  # the child's exit status when even its result could not be built for lack of memory
ROOT = str(Path(__file__).resolve().parents[2])  # the folder that holds the reference package
BOOT = "import sys; sys.path.insert(0, sys.argv[2]); from reference.sandbox.zygote import main; main(int(sys.argv[1]))"


def available() -> bool:
    return hasattr(os, "fork") and hasattr(socket, "AF_UNIX") and hasattr(socket, "send_fds")


def run(job: dict, host: CallHost, budgets, isolation: str) -> tuple[dict, str]:
    """Run the job; (outcome, the isolation that was used)."""
    if isolation == "process" and available():
        return run_in_child(job, host, budgets), "process"
    return run_in_process(job, host, budgets), "in-process"


def run_in_child(job: dict, host: CallHost, budgets) -> dict:
    """One plan in a child of the fork server; a fork server that fails is replaced once."""
    for attempt in (1, 2):
        try:
            return Zygote.get().run(job, host, budgets)
        except ZygoteError as exc:
            Zygote.reset()
            if attempt == 2:
                return _outcome("error", "SandboxUnavailable", f"the plan's process could not start: {exc}")
        except BaseException:  # an interrupt mid-plan: the fork server's state is unknown, start afresh next time
            Zygote.reset()
            raise
    raise AssertionError("unreachable")


# --------------------------------------------------------------------------- the fallback


class InProcessChannel:
    """Calls the host directly, through the wire format, so that arguments and results are what a child sees."""

    def __init__(self, host: CallHost, budgets) -> None:
        self.host, self.budgets, self.interpreter = host, budgets, None

    def __call__(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        payload = encode_call(self.interpreter, self.budgets, name, args, kwargs)
        try:
            with self.host.spending():
                decoded = decode_call(payload, self.budgets.sequence, self.host.check)
        except HostBudgetExceeded as exc:
            return ("budget", exc.kind, str(exc))
        reply = self.host.call(name, *decoded, line)
        return decode_reply(wire.parse(wire.frame(encode_reply(reply))[wire.HEADER.size:]))


def run_in_process(job: dict, host: CallHost, budgets) -> dict:
    host.deadline = time.monotonic() + budgets.seconds
    return execute(job, lambda: InProcessChannel(host, budgets))


# --------------------------------------------------------------------------- the fork server


class ZygoteError(OSError):
    pass


class Worker:
    """One plan process of the fork server, serving plans one after another until it must go."""

    def __init__(self, pid: int, plan: socket.socket, out_r: int, memory_bytes: int) -> None:
        self.pid, self.plan, self.out_r, self.memory_bytes = pid, plan, out_r, memory_bytes

    def close(self) -> None:
        self.plan.close()
        os.close(self.out_r)

    def kill(self) -> None:
        for kill in (lambda: os.killpg(self.pid, signal.SIGKILL), lambda: os.kill(self.pid, signal.SIGKILL)):
            try:
                kill()
                return
            except (ProcessLookupError, PermissionError):
                continue


class Zygote:
    """The fork server of this process (one per pid: a forked host starts its own) and its current worker.

    A worker is forked with the job's address-space limit and then serves plans until one ends it: a
    kill at the deadline, a signal, a MemoryError, a grown heap (it retires itself), or a job with
    another memory budget. Forking once per plan would cost a few milliseconds of CPU per plan."""

    _current: Zygote | None = None

    def __init__(self) -> None:
        ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        env = {**os.environ, "PYTHONHASHSEED": "0"}
        self.process = subprocess.Popen([sys.executable, "-S", "-B", "-c", BOOT, str(theirs.fileno()), ROOT],
                                        pass_fds=(theirs.fileno(),), stdin=subprocess.DEVNULL,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                                        process_group=0)  # its own group, the host's session (and scheduling group)
        theirs.close()
        self.control, self.pid = ours, os.getpid()
        self.worker: Worker | None = None
        self.owed = 0  # wait statuses of retired workers not read yet

    @classmethod
    def get(cls) -> Zygote:
        current = cls._current
        if current is None or current.pid != os.getpid() or current.process.poll() is not None:
            cls._current = current = Zygote()
        return current

    @classmethod
    def reset(cls) -> None:
        if cls._current is not None and cls._current.pid == os.getpid():
            cls._current.close()
        cls._current = None

    def close(self) -> None:
        if self.worker is not None:
            self.worker.kill()
            self.worker.close()
            self.worker = None
        try:
            self.control.close()
            self.process.wait(timeout=2)
        except (OSError, subprocess.TimeoutExpired):
            self.process.kill()

    def run(self, job: dict, host: CallHost, budgets) -> dict:
        """One plan in the current worker (a new one if needed); all the host's CPU meanwhile is the plan's."""
        with host.spending():
            return self._run(job, host, budgets)

    def _run(self, job: dict, host: CallHost, budgets) -> dict:
        worker = self._worker(budgets.memory_bytes)
        try:
            worker.plan.sendall(wire.frame({"t": "job", **job}))
        except OSError:  # the worker died between plans: start another
            self.end_worker(kill=True)
            worker = self._worker(budgets.memory_bytes)
            try:
                worker.plan.sendall(wire.frame({"t": "job", **job}))
            except OSError as exc:
                raise ZygoteError(f"plan process: {exc}") from None
        return _Watch(self, worker, host, budgets).run()

    def _worker(self, memory_bytes: int) -> Worker:
        while self.owed:
            self.wait_status()
            self.owed -= 1
        if self.worker is not None and self.worker.memory_bytes != memory_bytes:
            self.end_worker(kill=True)
        if self.worker is None:
            plan, child_end = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
            out_r, out_w = os.pipe()
            try:
                body = wire.frame({"memory_bytes": memory_bytes})
                socket.send_fds(self.control, [body[:wire.HEADER.size]], [child_end.fileno(), out_w])
                self.control.sendall(body[wire.HEADER.size:])
            except OSError as exc:
                plan.close()
                os.close(out_r)
                raise ZygoteError(f"fork server: {exc}") from None
            finally:
                child_end.close()
                os.close(out_w)
            started = self._control_message(10.0)
            pid = started.get("pid")
            if not isinstance(pid, int) or pid <= 0:
                plan.close()
                os.close(out_r)
                raise ZygoteError(f"fork server: {started.get('error', 'no plan process')}")
            self.worker = Worker(pid, plan, out_r, memory_bytes)
        return self.worker

    def end_worker(self, kill: bool) -> int | None:
        """Forget the worker (killing it first if asked); its wait status."""
        worker, self.worker = self.worker, None
        if worker is None:
            return None
        if kill:
            worker.kill()
        worker.close()
        return self.wait_status()

    def wait_status(self) -> int | None:
        message = self._control_message(10.0)
        if "wait" not in message:
            raise ZygoteError("fork server: no wait status for the plan process")
        return message["wait"]

    def _control_message(self, timeout: float) -> dict:
        try:
            return wire.read_frame(self.control.fileno(), 1 << 16) if _readable(self.control, timeout) else {}
        except (OSError, wire.WireError) as exc:
            raise ZygoteError(f"fork server: {exc}") from None


def _readable(sock: socket.socket, timeout: float) -> bool:
    return bool(select.select([sock], [], [], timeout)[0])


class _Watch:
    """The host's side of one plan: answer its calls, keep its output, kill its process at the deadline."""

    def __init__(self, zygote: Zygote, worker: Worker, host: CallHost, budgets) -> None:
        self.zygote, self.worker, self.host, self.budgets = zygote, worker, host, budgets
        self.plan, self.out_r = worker.plan, worker.out_r
        self.reader = wire.FrameReader(budgets.result_bytes)
        self.output = bytearray()
        self.printed: list[str] = []
        self.printed_chars = 0  # kept only up to the printed budget: a character is at least one byte
        self.steps = 0
        self.limits: dict = {}  # limits in force that an inherited one lowered below the plan's budgets
        self.final: dict | None = None
        self.verdict: dict | None = None  # set when the host ends the plan (deadline, oversize, garbage)

    def run(self) -> dict:
        deadline = time.monotonic() + self.budgets.seconds
        self.host.deadline = deadline
        watched = [self.plan, self.out_r]
        status, alive = None, True
        try:
            while self.final is None and self.verdict is None and alive:
                left = deadline - time.monotonic()
                if left <= 0:
                    self.verdict = _outcome("budget_exceeded", "TimeBudgetExceeded",
                                            f"the plan ran longer than {self.budgets.seconds} s (its process was killed)")
                    break
                ready = select.select(watched, [], [], left)[0]
                if self.out_r in ready and not self._drain_output():
                    watched.remove(self.out_r)
                if self.plan in ready:
                    alive = self._receive()
            while self.out_r in watched and select.select([self.out_r], [], [], 0)[0] and self._drain_output():
                pass
            if self.verdict is not None or not alive:
                status = self.zygote.end_worker(kill=True)
            elif self.final.get("retire"):  # the worker exits by itself; its status is read before the next plan
                self.zygote.worker = None
                self.worker.close()
                self.zygote.owed += 1
        except BaseException:
            self.worker.kill()
            raise
        return self._outcome(status)

    def _drain_output(self) -> bool:
        data = os.read(self.out_r, 65536)
        if len(self.output) < self.budgets.output_bytes:
            self.output += data[:self.budgets.output_bytes - len(self.output)]
        return bool(data)

    def _receive(self) -> bool:
        """Read what the plan process sent; False when it closed its socket (it died)."""
        try:
            data = self.plan.recv(65536)  # not larger: recv allocates its whole buffer on every call
        except OSError:
            return False
        if not data:
            return False
        try:
            with self.host.spending():
                self._messages(data)
                self.host.check()
        except HostBudgetExceeded as exc:  # the deadline or the host's CPU budget, met while working for the plan
            self.verdict = _outcome("budget_exceeded", exc.kind, f"{exc} (its process was killed)")
        return True

    def _messages(self, data: bytes) -> None:
        try:
            messages = self.reader.feed(data)
        except wire.WireError as exc:
            self.verdict = (_outcome("budget_exceeded", "ResultSizeExceeded", str(exc)) if exc.too_big else
                            _outcome("error", "SandboxProtocolError", f"the plan's process sent {exc}"))
            return
        for message in messages:
            if self.final is None and self.verdict is None:
                self._handle(message)
        if self.final is not None and (messages[-1] is not self.final or self.reader.buffer):
            self.verdict = _outcome("error", "SandboxProtocolError", "the plan's process sent more after its result")

    def _handle(self, message: dict) -> None:
        kind = message.get("t")
        printed = message.get("printed")
        if isinstance(printed, str) and self.printed_chars < self.budgets.printed:
            self.printed.append(printed[:self.budgets.printed - self.printed_chars])
            self.printed_chars += len(self.printed[-1])
        if isinstance(message.get("steps"), int):
            self.steps = message["steps"]
        if kind == "done":
            self.final = message
            return
        if kind == "limits" and isinstance(message.get("limits"), dict):
            self.limits = {k: v for k, v in message["limits"].items() if k in ("memory_bytes", "cpu_seconds")
                           and isinstance(v, int)}
            return
        if kind != "call" or not isinstance(message.get("name"), str):
            self.verdict = _outcome("error", "SandboxProtocolError", "the plan's process sent an unknown message")
            return
        try:
            args, kwargs = decode_call(message.get("args"), self.budgets.sequence, self.host.check)
        except wire.WireError as exc:
            self.verdict = _outcome("error", "SandboxProtocolError", f"the plan's process sent unreadable arguments: "
                                    f"{exc}")
            return
        line = message.get("line") if isinstance(message.get("line"), int) else None
        reply = self.host.call(message["name"], args, kwargs, line)
        try:
            self.plan.sendall(wire.frame(encode_reply(reply)))
        except OSError:
            pass  # the plan process is gone; its exit status tells why

    def _outcome(self, status) -> dict:
        output = cut(self.output.decode("utf-8", "replace"), self.budgets.output_bytes)
        if self.verdict is not None:
            outcome = self.verdict
        elif self.final is not None and self.final.get("status") in ("ok", "error", "budget_exceeded"):
            outcome = {"status": self.final["status"], "error": _clean_error(self.final.get("error"))}
        else:
            outcome = _death(status)
        printed = cut("".join(self.printed), self.budgets.printed, "")
        return {**outcome, "printed": printed, "steps": self.steps, "output": output, "limits": self.limits}


def _clean_error(error) -> dict | None:
    if error is None:
        return None
    if not isinstance(error, dict):
        return {"type": "SandboxProtocolError", "message": "unreadable error", "line": None}
    line = error.get("line")
    return {"type": cut(str(error.get("type"))[:100], 100), "message": cut(str(error.get("message"))[:MESSAGE_BYTES],
                                                                         MESSAGE_BYTES),
            "line": line if isinstance(line, int) else None}


def _death(status) -> dict:
    """What the wait status of a child that sent no result means."""
    if not isinstance(status, int):
        return _outcome("error", "SandboxCrash", "the plan's process ended without a result")
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        if sig == getattr(signal, "SIGXCPU", None):
            return _outcome("budget_exceeded", "CpuBudgetExceeded", "the plan used up its CPU seconds (SIGXCPU)")
        if sig == signal.SIGKILL:  # not the host's kill (that is a deadline verdict): the system's, e.g. out of memory
            return _outcome("error", "SandboxKilled", "the plan's process was killed by SIGKILL from outside")
        if sig == getattr(signal, "SIGXFSZ", None):
            return _outcome("error", "FileSizeExceeded", "the plan's process tried to write a file (SIGXFSZ)")
        return _outcome("error", "SandboxCrash", f"the plan's process died of signal {name}")
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else status
    if code == MEMORY_EXIT:
        return _outcome("budget_exceeded", "MemoryBudgetExceeded", "the plan ran out of its memory budget")
    return _outcome("error", "SandboxCrash", f"the plan's process exited with status {code} and no result")


def _outcome(status: str, kind: str, message: str) -> dict:
    return {"status": status, "error": {"type": kind, "message": message, "line": None}}
