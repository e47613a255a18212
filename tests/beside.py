"""Slow, self-contained jobs that run in a child process beside the rest of the suite.

pytest runs one test at a time, on one core. A job here is a script whose work is all in processes
of its own (a real model server answering whole episodes, another executor replaying 518 programs,
regens under other hash seeds). Once the suite is collected, the modules whose tests use a job move
to the end of the run, and the jobs run one after another, in the order those tests come, on the core
pytest leaves idle; the test that asks for a job's result waits for it (by then it has usually
finished) and makes its assertions on what the job wrote. Nothing
is shared but the job's output folder. When the session ends, a job still running is killed with its
whole process group and every job's folder is deleted.

A job is registered in `JOBS` under the name of the session fixture its tests use (conftest.py).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent


@dataclass
class Job:
    """``script`` (in tests/) runs as ``python script OUT_DIR`` and writes ``OUT_DIR/result.json``."""

    script: str
    timeout: float  # seconds from the job's start to its result, beyond which the waiting test fails
    process: subprocess.Popen | None = None
    out: Path | None = None
    queued: bool = False  # a queue will run it: a test that asks for it waits for its turn
    finished: threading.Event = field(default_factory=threading.Event)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def start(self) -> None:
        with self.lock:
            if self.process is not None or _closed.is_set():
                return
            self.out = Path(tempfile.mkdtemp(prefix=f"lhref-beside-{Path(self.script).stem}-"))
            with (self.out / "log.txt").open("wb") as log:
                # A session of its own: the job and everything it starts end together (killpg), and a Ctrl-C
                # at pytest's terminal is pytest's to act on.
                self.process = subprocess.Popen([sys.executable, str(HERE / self.script), str(self.out)],
                                                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                                start_new_session=True, env=dict(os.environ, PYTHONUNBUFFERED="1"))

    def run(self) -> None:
        """Start the job and wait until it ends or its time is up (the queue's thread calls this). Whatever
        happens, the job counts as finished afterwards, so no test waits for it forever."""
        try:
            self.start()
            if self.process is not None:
                try:
                    self.process.wait(self.timeout)
                except subprocess.TimeoutExpired:
                    self.stop()
        finally:
            self.finished.set()

    def result(self) -> dict:
        """The job's result.json. Waits for the job's turn in the queue and for its end; runs it here if no
        queue holds it."""
        if not self.queued:
            self.run()
        self.finished.wait()
        if self.process is None:
            raise AssertionError(f"{self.script} did not run (it could not start, or the session is ending)")
        status, path = self.process.returncode, self.out / "result.json"
        if status != 0 or not path.is_file():
            why = f"gave no result within {self.timeout:.0f} s" if status == -signal.SIGKILL else \
                f"exited with status {status}"
            raise AssertionError(f"{self.script} {why}:\n{self.tail()}")
        return json.loads(path.read_text(encoding="utf-8"))

    def tail(self, chars: int = 4000) -> str:
        log = self.out / "log.txt" if self.out else None
        return log.read_text(encoding="utf-8", errors="replace")[-chars:] if log and log.is_file() else ""

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait()

    def remove(self) -> None:
        """Stop the job and delete what it wrote (under the lock, so no start can slip in between)."""
        with self.lock:
            self.stop()
        self.finished.set()
        if self.out is not None:
            shutil.rmtree(self.out, ignore_errors=True)


JOBS: dict[str, Job] = {
    # evolving_graph and our executor on every gold program of virtualhome-eval (interop rows).
    "interop_rows": Job("interop_rows_job.py", timeout=1800.0),
    # `lhref golden regen` in processes whose PYTHONHASHSEED is 0 and 4242.
    "hash_seed_regens": Job("hash_seed_regens_job.py", timeout=1800.0),
    # One TTA* and one open-loop DAHLIA episode against SmolLM2 on llama.cpp, each recorded and replayed.
    "real_model_episodes": Job("real_llm_episodes_job.py", timeout=3600.0),
}
_closed = threading.Event()  # set when the session ends: no job starts after it


def wants_a_job(item) -> bool:
    return any(name in JOBS for name in getattr(item, "fixturenames", ()))


def jobs_last(items) -> list:
    """``items`` with every module that holds a test using a job moved to the end, in their order: the jobs
    then have the rest of the suite to finish in. Whole modules move, so a module's fixtures are set up once."""
    late = {item.path for item in items if wants_a_job(item)}
    return [i for i in items if i.path not in late] + [i for i in items if i.path in late]


def start_for(items) -> None:
    """Queue every job some collected item asks for, in the order of the first item that asks, and start
    the queue: one job at a time, so that the suite keeps a core of its own."""
    first: dict[str, int] = {}
    for index, item in enumerate(items):
        for name in getattr(item, "fixturenames", ()):
            if name in JOBS:
                first.setdefault(name, index)
    order = [JOBS[name] for name in sorted(first, key=first.get)]
    for job in order:
        job.queued = True
    if order:
        threading.Thread(target=_run_in_turn, args=(order,), name="beside", daemon=True).start()


def _run_in_turn(order: list[Job]) -> None:
    for job in order:
        try:
            job.run()
        except OSError:  # the job could not start; its test says so (result: "did not run")
            pass


def remove_all() -> None:
    _closed.set()
    for job in JOBS.values():
        job.remove()
