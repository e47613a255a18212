"""A port under test: its program run over JSON Lines of inputs, one answer line per input line.

The protocol is `lhref golden run SUITE`'s: the program is started as ``CMD... SUITE`` (the suite also in
the environment variable ``LHREF_GOLDEN_SUITE``), reads one input per line on stdin and writes one JSON
answer per line on stdout, in order; blank answer lines are skipped, as `golden compare` skips them. All
inputs are written at once (a port may read ahead and buffer its output), and each answer must arrive
within ``timeout`` seconds of the previous one (or of the start). Whatever else happens is a `problem` of
the line it happened on, never an answer: the program exits before answering (a crash, or a short answer
stream), stays silent past the timeout (a hang: its process group is killed), writes a line that is not
strict UTF-8 JSON or longer than `MAX_ANSWER_BYTES`. After a problem the program is started again on the
lines after it, so one bad line hides no other; after `MAX_RESTARTS` restarts the rest are not run.
"""

from __future__ import annotations

import json
import os
import selectors
import signal
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass

SUITE_VARIABLE = "LHREF_GOLDEN_SUITE"
MAX_ANSWER_BYTES = 64 << 20
MAX_RESTARTS = 16
STDERR_TAIL = 300  # characters of the port's stderr quoted with a crash


class PortError(OSError):
    """The port's program cannot be started at all (not found, not executable)."""


@dataclass(frozen=True)
class Answer:
    value: object = None  # the parsed JSON answer; meaningful only when problem is None
    problem: str | None = None  # what went wrong on this line instead of an answer


@dataclass
class Run:
    answers: list[Answer]  # one per input line, in order
    notes: list[str]  # problems that belong to no line: extra output, a non-zero exit after the last answer
    starts: int  # how many times the program was started


def run_port(argv: list[str], suite: str, lines: list[bytes], timeout: float) -> Run:
    """Every line through the port; restarts after a line that gave a problem."""
    run = Run([], [], 0)
    while len(run.answers) < len(lines):
        if run.starts > MAX_RESTARTS:
            run.answers += [Answer(problem=f"not run: the port was restarted {MAX_RESTARTS} times already")
                            for _ in lines[len(run.answers):]]
            break
        rest = lines[len(run.answers):]
        answers, problem, notes = _one_process(argv, suite, rest, timeout)
        run.starts += 1
        run.answers += answers
        run.notes += notes
        if problem is not None:
            run.answers.append(Answer(problem=problem))
    return run


def parse_answer(line: bytes) -> Answer:
    """A strict JSON value (UTF-8, no NaN or Infinity), or the reason it is none."""
    try:
        return Answer(json.loads(line.decode("utf-8"), parse_constant=_refuse))
    except UnicodeDecodeError as exc:
        return Answer(problem=f"invalid answer: not UTF-8 ({exc.reason} at byte {exc.start})")
    except RecursionError:
        return Answer(problem="invalid answer: JSON nested too deeply")
    except ValueError as exc:
        return Answer(problem=f"invalid answer: not JSON ({exc}): {_quote(line)}")


def _refuse(name: str) -> None:
    raise ValueError(f"{name} is not JSON")


def _quote(data: bytes, limit: int = 80) -> str:
    text = data.decode("utf-8", "backslashreplace")
    return repr(text if len(text) <= limit else text[:limit] + "...")


def _one_process(argv: list[str], suite: str, lines: list[bytes], timeout: float
                 ) -> tuple[list[Answer], str | None, list[str]]:
    """One start of the program: the answers it gave, the problem that ended it early (None if none), notes."""
    env = dict(os.environ, **{SUITE_VARIABLE: suite})
    with tempfile.TemporaryFile() as stderr:
        try:
            proc = subprocess.Popen([*argv, suite], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=stderr,
                                    env=env, start_new_session=True)  # its own group: a hang is killed whole
        except OSError as exc:
            raise PortError(f"cannot start the port {argv[0]!r}: {exc.strerror or exc}") from None
        writer = threading.Thread(target=_feed, args=(proc.stdin, lines), daemon=True)
        writer.start()
        try:
            answers, problem, notes = _converse(proc, len(lines), timeout)
        finally:
            _kill(proc)
            writer.join()
        if problem is not None and "exited with status" in problem:
            problem += _stderr_tail(stderr)
        notes = [note + _stderr_tail(stderr) if "exited with status" in note else note for note in notes]
    return answers, problem, notes


def _converse(proc: subprocess.Popen, expected: int, timeout: float) -> tuple[list[Answer], str | None, list[str]]:
    answers: list[Answer] = []
    pending, extra = b"", 0
    out = proc.stdout.fileno()
    os.set_blocking(out, False)
    with selectors.DefaultSelector() as selector:
        selector.register(out, selectors.EVENT_READ)
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0 or not selector.select(left):
                if len(answers) < expected:
                    return answers, f"hung: no answer within {timeout:g} s (killed)", []
                return answers, None, ["did not exit within the timeout after its last answer (killed)"]
            chunk = os.read(out, 1 << 16)
            if not chunk:
                break
            pending += chunk
            *complete, pending = pending.split(b"\n")
            for line in complete:
                if not line.strip():
                    continue
                if len(answers) == expected:
                    extra += 1
                    continue
                answers.append(parse_answer(line))
                deadline = time.monotonic() + timeout
            if len(pending) > MAX_ANSWER_BYTES:
                return answers, f"invalid answer: a line longer than {MAX_ANSWER_BYTES >> 20} MiB (killed)", []
    if pending.strip():  # a last line without its line end still counts
        if len(answers) < expected:
            answers.append(parse_answer(pending))
        else:
            extra += 1
    status = _wait(proc, timeout)
    notes = [f"printed {extra} more answer lines than it was given inputs"] if extra else []
    if len(answers) < expected:
        how = "crashed" if status != 0 else "answered too few lines"
        return answers, f"{how}: exited with status {status} after {len(answers)} of {expected} lines", notes
    if status != 0:
        notes.append(f"exited with status {status} after its last answer")
    return answers, None, notes


def _feed(stdin, lines: list[bytes]) -> None:
    """Write every input line, then close stdin; a program that stops reading (or exits) ends the feed."""
    try:
        for line in lines:
            stdin.write(line + b"\n")
    except OSError:
        pass
    finally:
        try:
            stdin.close()
        except OSError:
            pass


def _wait(proc: subprocess.Popen, timeout: float) -> int | str:
    try:
        status = proc.wait(timeout)
    except subprocess.TimeoutExpired:
        return "unknown (it did not exit; killed)"
    if status < 0 and -status in signal.Signals._value2member_map_:
        return f"{status} ({signal.Signals(-status).name})"
    return status


def _kill(proc: subprocess.Popen) -> None:
    """Kill the port's process group (a shell wrapper's children with it) and reap it."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            proc.kill()
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # what it left behind in its group after exiting
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()
    proc.stdout.close()


def _stderr_tail(stderr) -> str:
    stderr.seek(0, os.SEEK_END)
    size = stderr.tell()
    stderr.seek(max(0, size - 4 * STDERR_TAIL))
    text = " ".join(stderr.read().decode("utf-8", "replace").split())
    return f"; stderr: ...{text[-STDERR_TAIL:]}" if text else ""
