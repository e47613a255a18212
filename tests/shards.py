"""Two halves of the suite at once: a pytest plugin (conftest.py loads it).

pytest runs one test at a time, on one core. On a machine with two or more cores this session hands
some of the test modules to a second pytest process, the *shard*, as soon as the suite is collected,
and runs the others itself. The shard writes each report as a JSON line; when this session reaches
the first of the shard's tests (they run last here), it waits for each one's reports and passes them
on as if the test had run here, so the progress marks, the failures, the summary counts and the exit
status are those of one run (its warnings too). A test the shard never reports (it crashed, or could not select it)
fails here, with the end of the shard's log; so does a shard that exits with an error of its own.

Whole modules move, never single tests, so a module's fixtures are set up in one process. Which
modules move: the heaviest first, each to the half with less work so far (`COSTS`, seconds measured
per module; a module not listed counts `UNLISTED_SECONDS_PER_TEST` a test). The modules that use a
job of tests/beside.py stay here, where the jobs run.

The session stays whole (no shard) with LHREF_TEST_SHARDS=1, on one core, inside a shard, with
less than `MIN_SECONDS` of work in either half, or when pytest was started with an option outside
`SAFE_OPTIONS` (the shard is started with none of the caller's options, so it could not honour them).
LHREF_TEST_SHARDS=2 splits whatever is collected, however little.
"""

from __future__ import annotations

import builtins
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import pytest
from _pytest.reports import TestReport

import beside

IDS_ENV, OUT_ENV, SWITCH_ENV = "LHREF_TEST_SHARD_IDS", "LHREF_TEST_SHARD_OUT", "LHREF_TEST_SHARDS"
MIN_SECONDS = 60.0
UNLISTED_SECONDS_PER_TEST = 0.08  # the mean over the modules under 10 s in that run
# Options that change only what this session prints or which tests it selects (the selection is made
# here, before the split). Anything else keeps the session whole.
SAFE_OPTIONS = ("-q", "--quiet", "-v", "--verbose", "-r", "--durations", "--durations-min", "--tb", "--color",
                "-k", "-m", "-p")
# Seconds per module (wall clock, setup to teardown, from one whole-session run on the reference machine)
# for the modules of 10 s or more; for the split only: a stale figure makes the halves uneven, never a
# result wrong.
COSTS = {
    "tests/test_cli_failsafe.py": 84, "tests/test_cli_promises.py": 79, "tests/test_golden.py": 64,
    "tests/test_golden_depth.py": 61, "tests/test_fixtures_recorded.py": 43, "tests/test_sandbox_host.py": 42,
    "tests/test_golden_conform_ports.py": 33, "tests/test_task_tree_execute.py": 30,
    "tests/test_golden_gen_coverage.py": 25, "tests/test_dahlia_cli.py": 23, "tests/test_cli_outputs.py": 23,
    "tests/household/test_household_oracle.py": 23, "tests/test_viewer.py": 15,
    "tests/test_golden_run_contract.py": 15, "tests/household/test_household_interop.py": 15,
    "tests/household/test_household_cli.py": 15, "tests/test_baselines_bench.py": 14,
    "tests/test_bench_all.py": 14, "tests/test_golden_conform.py": 14, "tests/test_task_tree_expand.py": 13,
    "tests/test_bench_real.py": 13, "tests/test_openai_compat.py": 13, "tests/test_sandbox_guarantees.py": 12,
    "tests/test_task_tree_construct.py": 12, "tests/household/test_household_generators.py": 12,
    "tests/test_local_server.py": 11,
}


# --- in this session ---------------------------------------------------------------------------------


class Shard:
    """The second pytest process and what it has reported so far."""

    def __init__(self, rootdir: Path, nodeids: list[str], args: list[str]):
        self.folder = Path(tempfile.mkdtemp(prefix="lhref-shard-"))
        self.out = self.folder / "reports.jsonl"
        self.out.touch()
        (self.folder / "ids.json").write_text(json.dumps(nodeids), encoding="utf-8")
        self.reports: dict[str, list[dict]] = {}
        self.finished: set[str] = set()
        self.collect_errors: list[dict] = []
        self.warnings: list[dict] = []  # not yet passed on
        self._buffer = b""
        self._offset = 0
        env = dict(os.environ, **{IDS_ENV: str(self.folder / "ids.json"), OUT_ENV: str(self.out)})
        with (self.folder / "log.txt").open("wb") as log:
            # The same process group as this session: a Ctrl-C at the terminal reaches both.
            self.process = subprocess.Popen([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args],
                                            cwd=rootdir, env=env, stdin=subprocess.DEVNULL, stdout=log,
                                            stderr=subprocess.STDOUT)

    def _read(self) -> None:
        with self.out.open("rb") as f:
            f.seek(self._offset)
            chunk = f.read()
        self._offset += len(chunk)
        self._buffer += chunk
        *lines, self._buffer = self._buffer.split(b"\n")
        for line in lines:
            entry = json.loads(line)
            if "report" in entry:
                self.reports.setdefault(entry["report"]["nodeid"], []).append(entry["report"])
            elif "finish" in entry:
                self.finished.add(entry["finish"])
            elif "collect_error" in entry:
                self.collect_errors.append(entry["collect_error"])
            elif "warning" in entry:
                self.warnings.append(entry["warning"])

    def wait_for(self, nodeid: str) -> bool:
        """Wait until the shard has finished ``nodeid`` (True) or has ended without it (False)."""
        while True:
            ended = self.process.poll() is not None
            self._read()
            if nodeid in self.finished:
                return True
            if ended:
                return False
            time.sleep(0.05)

    def log_tail(self, chars: int = 4000) -> str:
        log = self.folder / "log.txt"
        return log.read_text(encoding="utf-8", errors="replace")[-chars:] if log.is_file() else ""

    def stop(self) -> None:
        """Kill the shard if it still runs (this session was interrupted) and delete its folder."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        shutil.rmtree(self.folder, ignore_errors=True)


_shard: Shard | None = None
_owned: set[str] = set()  # node ids this session leaves to the shard
_last: str | None = None  # the last of them, after which the shard's own status is checked
_lost: set[str] = set()  # those it ended without reporting (each already failed here)


def whole_session_wanted(config) -> bool:
    if os.environ.get(SWITCH_ENV) == "1" or os.environ.get(OUT_ENV) or (os.cpu_count() or 1) < 2:
        return True
    return any(str(arg).startswith("-") and not any(_spells(str(arg), option) for option in SAFE_OPTIONS)
               for arg in config.invocation_params.args)


def _spells(arg: str, option: str) -> bool:
    """``arg`` is ``option``: as is, a long option with ``=value``, or a short one with its value joined."""
    return arg == option or arg.startswith(option + "=" if option.startswith("--") else option)


def module_of(item) -> str:
    return item.nodeid.split("::", 1)[0]


def split(items) -> tuple[list, list]:
    """(kept, moved): whole modules, heaviest first, each to the half with less work so far; the modules
    that use a job stay. Ties go to this session, and modules of equal cost are taken in path order."""
    modules: dict[str, list] = {}
    for item in items:
        modules.setdefault(module_of(item), []).append(item)
    cost = {m: COSTS.get(m, UNLISTED_SECONDS_PER_TEST * len(its)) for m, its in modules.items()}
    pinned = {m for m, its in modules.items() if any(beside.wants_a_job(i) for i in its)}
    here, there = sum(cost[m] for m in pinned), 0.0
    moved: set[str] = set()
    for m in sorted(set(modules) - pinned, key=lambda m: (-cost[m], m)):
        if there < here:
            moved.add(m)
            there += cost[m]
        else:
            here += cost[m]
    if not moved or (min(here, there) < MIN_SECONDS and os.environ.get(SWITCH_ENV) != "2"):
        return list(items), []
    return [i for i in items if module_of(i) not in moved], [i for i in items if module_of(i) in moved]


@pytest.hookimpl(trylast=True)  # after -k and -m have deselected, and after beside.jobs_last
def pytest_collection_modifyitems(session, config, items):
    global _shard, _last
    if os.environ.get(IDS_ENV):  # this process is the shard: keep exactly what it was given, in that order
        wanted = json.loads(Path(os.environ[IDS_ENV]).read_text(encoding="utf-8"))
        by_id = {item.nodeid: item for item in items}
        items[:] = [by_id[nodeid] for nodeid in wanted if nodeid in by_id]
        return
    if whole_session_wanted(config) or config.option.collectonly:
        return
    kept, moved = split(items)
    if not moved:
        return
    paths = sorted({str(item.path) for item in moved})
    plugins = [a for pair in zip(config.invocation_params.args, config.invocation_params.args[1:])
               if pair[0] == "-p" for a in pair]  # -p NAME, as given (a profiler, say)
    _shard = Shard(Path(config.rootpath), [item.nodeid for item in moved], [*plugins, *paths])
    _owned.update(item.nodeid for item in moved)
    _last = moved[-1].nodeid
    items[:] = kept + moved  # the shard's tests last: by then most of them are done


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_protocol(item, nextitem):
    if item.nodeid not in _owned:
        return None
    config = item.config
    item.ihook.pytest_runtest_logstart(nodeid=item.nodeid, location=item.location)
    if _shard.collect_errors:
        for data in _shard.collect_errors:
            config.hook.pytest_collectreport(report=config.hook.pytest_report_from_serializable(config=config,
                                                                                               data=data))
        _shard.collect_errors.clear()
    if _shard.wait_for(item.nodeid):
        for data in _shard.reports.pop(item.nodeid, []):
            item.ihook.pytest_runtest_logreport(report=config.hook.pytest_report_from_serializable(config=config,
                                                                                                  data=data))
    else:
        _lost.add(item.nodeid)
        why = f"the shard process (tests/shards.py) ended with status {_shard.process.returncode} " \
              f"without running this test; the end of its log:\n{_shard.log_tail()}"
        item.ihook.pytest_runtest_logreport(report=TestReport(item.nodeid, item.location, {}, "failed", why, "call"))
    if item.nodeid == _last and not _lost:
        _check_the_shards_own_status(item)
    _pass_on_warnings(config)
    item.ihook.pytest_runtest_logfinish(nodeid=item.nodeid, location=item.location)
    return True


def _pass_on_warnings(config) -> None:
    """Warnings are not reports: each is rebuilt from its text, category name and place, as pytest shows it."""
    for w in _shard.warnings:
        category = getattr(builtins, w["category"], None)
        if not (isinstance(category, type) and issubclass(category, Warning)):
            category = type(w["category"], (Warning,), {})  # a project's own category, by its name
        message = warnings.WarningMessage(category(w["message"]), category, w["filename"], w["lineno"])
        config.hook.pytest_warning_recorded.call_historic(kwargs={"warning_message": message, "when": w["when"],
                                                                   "nodeid": w["nodeid"], "location": None})
    _shard.warnings.clear()


def _check_the_shards_own_status(item) -> None:
    """pytest exits 0 when all passed and 1 when a test failed; anything else (an error in a hook, at the
    session's end) is the shard's own, and fails the last of its tests."""
    _shard.process.wait()
    status = _shard.process.returncode
    if status not in (0, 1):
        why = f"the shard process (tests/shards.py) exited with status {status}; the end of its log:\n" \
              f"{_shard.log_tail()}"
        item.ihook.pytest_runtest_logreport(report=TestReport(item.nodeid, item.location, {}, "failed", why,
                                                              "teardown"))


def pytest_sessionfinish(session, exitstatus):
    if _shard is not None:
        _shard.stop()


# --- in the shard ------------------------------------------------------------------------------------


_config = None
_out: str | None = None  # in the shard: the file its reports go to


def pytest_configure(config):
    global _config, _out
    _config, _out = config, os.environ.get(OUT_ENV) or None


def _write(entry: dict) -> None:
    with open(_out, "a", encoding="utf-8") as out:
        out.write(json.dumps(entry) + "\n")


def _serializable(report) -> dict:
    return _config.hook.pytest_report_to_serializable(config=_config, report=report)


def pytest_runtest_logreport(report):
    if _out:
        _write({"report": _serializable(report)})


def pytest_runtest_logfinish(nodeid, location):
    if _out:
        _write({"finish": nodeid})


def pytest_warning_recorded(warning_message, when, nodeid, location):
    if _out:
        _write({"warning": {"message": str(warning_message.message), "category": warning_message.category.__name__,
                            "filename": warning_message.filename, "lineno": warning_message.lineno, "when": when,
                            "nodeid": nodeid}})


def pytest_collectreport(report):
    if _out and report.failed:
        _write({"collect_error": _serializable(report)})
