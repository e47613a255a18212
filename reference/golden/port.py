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
WAIT_SLICE = 0.25  # seconds: the longest wait before the main thread looks at a pending signal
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


def _start(argv: list[str], suite: str, stderr) -> subprocess.Popen:
    env = dict(os.environ, **{SUITE_VARIABLE: suite})
    try:
        proc = subprocess.Popen([*argv, suite], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=stderr,
                                env=env, start_new_session=True)  # its own group: a hang is killed whole
    except OSError as exc:
        raise PortError(f"cannot start the port {argv[0]!r}: {exc.strerror or exc}") from None
    os.set_blocking(proc.stdout.fileno(), False)
    return proc


def _one_process(argv: list[str], suite: str, lines: list[bytes], timeout: float
                 ) -> tuple[list[Answer], str | None, list[str]]:
    """One start of the program: the answers it gave, the problem that ended it early (None if none), notes."""
    with tempfile.TemporaryFile() as stderr:
        proc = _start(argv, suite, stderr)
        writer = threading.Thread(target=_feed, args=(proc.stdin, lines, True), daemon=True)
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


class _Reader:
    """The port's stdout, split into answer lines (blank ones skipped) as they arrive."""

    def __init__(self, proc: subprocess.Popen) -> None:
        self.fd, self.pending = proc.stdout.fileno(), b""

    def read(self, wanted: int, timeout: float) -> tuple[list[Answer], str | None]:
        """Up to ``wanted`` answers; the second value says why fewer came: "hung", "eof" or "too long"."""
        answers: list[Answer] = []
        with selectors.DefaultSelector() as selector:
            selector.register(self.fd, selectors.EVENT_READ)
            deadline = time.monotonic() + timeout
            while len(answers) < wanted:
                if b"\n" in self.pending:
                    line, self.pending = self.pending.split(b"\n", 1)
                    if line.strip():
                        answers.append(parse_answer(line))
                        deadline = time.monotonic() + timeout
                    continue
                if len(self.pending) > MAX_ANSWER_BYTES:
                    return answers, "too long"
                left = deadline - time.monotonic()
                if left <= 0:
                    return answers, "hung"
                if not selector.select(min(left, WAIT_SLICE)):  # in slices: Ctrl-C is answered within one
                    continue
                chunk = os.read(self.fd, 1 << 16)
                if not chunk:
                    if self.pending.strip() and len(answers) < wanted:  # a last line without its line end counts
                        answers.append(parse_answer(self.pending))
                        self.pending = b""
                        continue
                    return answers, "eof"
                self.pending += chunk
        return answers, None


def _converse(proc: subprocess.Popen, expected: int, timeout: float) -> tuple[list[Answer], str | None, list[str]]:
    reader = _Reader(proc)
    answers, stop = reader.read(expected, timeout)
    if stop == "hung":
        return answers, f"hung: no answer within {timeout:g} s (killed)", []
    if stop == "too long":
        return answers, f"invalid answer: a line longer than {MAX_ANSWER_BYTES >> 20} MiB (killed)", []
    extra = 0
    while stop is None:  # all answered: anything more before the end of its output is extra
        more, stop = reader.read(1, timeout)
        extra += len(more)
    notes = [f"printed {extra} more answer lines than it was given inputs"] if extra else []
    if stop == "hung":
        return answers, None, notes + ["did not exit within the timeout after its last answer (killed)"]
    status = _wait(proc, timeout)
    if len(answers) < expected:
        how = "crashed" if status != 0 else "answered too few lines"
        return answers, f"{how}: exited with status {status} after {len(answers)} of {expected} lines", notes
    if status != 0:
        notes.append(f"exited with status {status} after its last answer")
    return answers, None, notes


class Session:
    """One start of the port answering batch after batch, for shrinking's many small batches.

    A crash or a hang is that line's problem, and the next batch starts the program again. A program that
    answers nothing before its input ends (it buffers its output) is asked with one start per batch
    (`run_port`) from then on."""

    def __init__(self, argv: list[str], suite: str, timeout: float) -> None:
        self.argv, self.suite, self.timeout = argv, suite, timeout
        self.proc: subprocess.Popen | None = None
        self.streams, self.answered = True, 0

    def ask(self, lines: list[bytes]) -> list[Answer]:
        answers: list[Answer] = []
        while len(answers) < len(lines):
            rest = lines[len(answers):]
            if not self.streams:
                return answers + run_port(self.argv, self.suite, rest, self.timeout).answers
            if self.proc is None:
                self.stderr = tempfile.TemporaryFile()
                self.proc, self.answered = _start(self.argv, self.suite, self.stderr), 0
                self.reader = _Reader(self.proc)
            writer = threading.Thread(target=_feed, args=(self.proc.stdin, rest, False), daemon=True)
            writer.start()
            got, stop = self.reader.read(len(rest), self.timeout)
            answers += got
            self.answered += len(got)
            if stop is not None:
                fresh, problem = self.answered == 0, self._problem(stop)
                self.close()
                writer.join()
                if stop == "hung" and fresh:
                    self.streams = False
                    continue
                answers.append(Answer(problem=problem))
            writer.join()
        return answers

    def _problem(self, stop: str) -> str:
        if stop == "hung":
            return f"hung: no answer within {self.timeout:g} s (killed)"
        if stop == "too long":
            return f"invalid answer: a line longer than {MAX_ANSWER_BYTES >> 20} MiB (killed)"
        status = _wait(self.proc, self.timeout)
        return f"{'crashed' if status != 0 else 'answered too few lines'}: exited with status {status}" \
               + _stderr_tail(self.stderr)

    def close(self) -> None:
        if self.proc is not None:
            _kill(self.proc)
            self.stderr.close()
            self.proc = None


def _feed(stdin, lines: list[bytes], last: bool) -> None:
    """Write the input lines, then close stdin if they are the ``last``; a program that stops reading ends the feed.

    Runs on its own thread, with Ctrl-C and SIGTERM blocked there: the kernel hands a signal sent to the
    process to any thread that does not block it, and one handed to this thread, asleep in a write to a
    port that does not read, would leave the main thread waiting out the whole answer timeout."""
    signal.pthread_sigmask(signal.SIG_BLOCK, (signal.SIGINT, signal.SIGTERM))
    try:
        for line in lines:
            stdin.write(line + b"\n")
        stdin.flush()
    except (OSError, ValueError):
        last = True
    if last:
        try:
            stdin.close()
        except (OSError, ValueError):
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
