"""tests/shards.py: a suite split over two pytest processes reports as one run, loses nothing, and stops.

Each case runs pytest on a small suite written into tmp_path whose conftest loads the plugin, with
LHREF_TEST_SHARDS=2 so that even a tiny suite is split. Every test of the small suite appends its
name and its process id to a file, so a case can tell what ran where.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import shards

HERE = Path(__file__).resolve().parent
MODULES = ("test_a.py", "test_b.py", "test_c.py", "test_d.py")
RECORDER = '''
import os, pathlib
HERE = pathlib.Path(__file__).parent
def ran(name):
    with open(HERE / "ran.txt", "a") as out:
        out.write(f"{name} {os.getpid()} {'shard' if os.environ.get('LHREF_TEST_SHARD_OUT') else 'main'}\\n")
    if os.environ.get("LHREF_TEST_SHARD_OUT"):
        (HERE / "shard_out.txt").write_text(os.environ["LHREF_TEST_SHARD_OUT"])
'''


def small_suite(root: Path, bodies: dict[str, str] | None = None) -> Path:
    """Four modules of three passing tests each; ``bodies`` replaces or adds modules."""
    (root / "conftest.py").write_text('pytest_plugins = ("shards",)\n', encoding="utf-8")
    (root / "recorder.py").write_text(RECORDER, encoding="utf-8")
    (root / "pytest.ini").write_text("[pytest]\naddopts = -p no:cacheprovider\n", encoding="utf-8")
    for module in MODULES:
        stem = module[5:-3]
        tests = "".join(f"def test_{stem}_{i}():\n    ran('{stem}_{i}')\n\n" for i in range(3))
        (root / module).write_text(f"from recorder import ran\n\n{tests}", encoding="utf-8")
    for module, body in (bodies or {}).items():
        (root / module).write_text("from recorder import ran\n\n" + body, encoding="utf-8")
    return root


def env_for(root: Path, switch: str) -> dict:
    """The small suite's environment: the plugin importable, LHREF_TEST_SHARDS=``switch``, and none of the
    variables that would make it think it is itself a shard (this suite may be running in one)."""
    env = dict(os.environ, LHREF_TEST_SHARDS=switch, PYTHONPATH=f"{HERE}{os.pathsep}{root}")
    for name in (shards.IDS_ENV, shards.OUT_ENV):
        env.pop(name, None)
    return env


def run(root: Path, *args: str, shards_env: str = "2", timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", *args], cwd=root, env=env_for(root, shards_env),
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def ran(root: Path) -> dict[str, tuple[int, str]]:
    rows = (root / "ran.txt").read_text(encoding="utf-8").split("\n")
    return {name: (int(pid), where) for name, pid, where in (row.split() for row in rows if row)}


MIXED = ("import pytest\n\n"
         "def test_{m}_0():\n    ran('{m}_0')\n\n"
         "def test_{m}_1():\n    ran('{m}_1')\n    import warnings; warnings.warn('warning from {m}')\n\n"
         "def test_{m}_bad():\n    ran('{m}_bad')\n    assert 1 == 2, 'message from {m}'\n\n"
         "def test_{m}_skip():\n    ran('{m}_skip')\n    pytest.skip('why')\n\n"
         "@pytest.mark.xfail(strict=True)\ndef test_{m}_xfail():\n    ran('{m}_xfail')\n    assert 0\n\n"
         "@pytest.fixture\ndef broken():\n    raise RuntimeError('fixture of {m}')\n\n"
         "def test_{m}_error(broken):\n    pass\n")


def test_a_split_run_runs_every_test_once_in_two_processes_and_reports_as_one_run(tmp_path):
    root = small_suite(tmp_path, {m: MIXED.format(m=m[5]) for m in MODULES})
    done = run(root)
    assert done.returncode == 1  # a failure, here or in the shard, fails the run
    assert "4 failed, 8 passed, 4 skipped, 4 xfailed, 4 warnings, 4 errors" in done.stdout
    for m in MODULES:
        assert f"FAILED test_{m[5]}.py::test_{m[5]}_bad" in done.stdout and f"message from {m[5]}" in done.stdout
        assert f"ERROR test_{m[5]}.py::test_{m[5]}_error" in done.stdout and f"fixture of {m[5]}" in done.stdout
        assert f"warning from {m[5]}" in done.stdout  # the shard's warnings are shown too
    where = ran(root)
    names = [f"{m[5]}_{t}" for m in MODULES for t in ("0", "1", "bad", "skip", "xfail")]
    assert sorted(where) == sorted(names) and len((root / "ran.txt").read_text().splitlines()) == len(names)
    assert {w for _, w in where.values()} == {"main", "shard"} and len({p for p, _ in where.values()}) == 2
    for m in MODULES:  # whole modules move
        assert len({where[f"{m[5]}_{t}"] for t in ("0", "1", "bad", "skip", "xfail")}) == 1
    folder = Path((root / "shard_out.txt").read_text(encoding="utf-8")).parent
    assert folder.name.startswith("lhref-shard-") and not folder.exists()  # the shard's folder is gone


def test_a_shard_that_dies_fails_every_test_it_did_not_report(tmp_path):
    bodies = {m: "import os\n\n" + "".join(
        f"def test_{m[5]}_{i}():\n    ran('{m[5]}_{i}')\n"
        f"    if os.environ.get('LHREF_TEST_SHARD_OUT') and {i} == 1:\n        os._exit(3)\n\n" for i in range(3))
        for m in MODULES}
    root = small_suite(tmp_path, bodies)
    done = run(root)
    assert done.returncode == 1
    lost = [line for line in done.stdout.splitlines() if line.startswith("FAILED")]
    in_shard = sorted(n for n, (_, w) in ran(root).items() if w == "shard")
    assert len(in_shard) == 2  # the first test of the shard's first module, then the second one died
    assert len(lost) == 5  # the one that died and the four it never reached: nothing passes unseen
    assert "ended with status 3 without running this test" in done.stdout
    assert "7 passed" in done.stdout  # the six here and the shard's first


@pytest.mark.parametrize("option, switch", [("-x", "2"), ("-ra", "1")])
def test_an_option_the_shard_could_not_honour_or_shards_1_keeps_the_session_whole(tmp_path, option, switch):
    root = small_suite(tmp_path)
    done = run(root, option, shards_env=switch)
    assert done.returncode == 0 and "12 passed" in done.stdout
    assert {w for _, w in ran(root).values()} == {"main"}


def test_keyword_selection_is_made_before_the_split(tmp_path):
    root = small_suite(tmp_path)
    done = run(root, "-k", "_1 or _2")
    assert done.returncode == 0 and "8 passed, 4 deselected" in done.stdout
    assert sorted(ran(root)) == sorted(f"{s}_{i}" for s in "abcd" for i in (1, 2))
    assert {w for _, w in ran(root).values()} == {"main", "shard"}


def test_ctrl_c_ends_both_processes(tmp_path):
    slow = {m: f"import time\n\ndef test_{m[5]}_slow():\n    ran('{m[5]}')\n    time.sleep(60)\n" for m in MODULES}
    root = small_suite(tmp_path, slow)
    # A process group of its own, signalled as a terminal signals its foreground job; SIGINT at its default,
    # whatever this session inherited.
    proc = subprocess.Popen([sys.executable, "-m", "pytest", "-q"], cwd=root, env=env_for(root, "2"),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if (root / "ran.txt").is_file() and {w for _, w in ran(root).values()} == {"main", "shard"}:
            break
        time.sleep(0.1)
    else:
        proc.kill()
        pytest.fail("the two processes did not both start a test within 60 s")
    time.sleep(0.5)  # both inside their sleep(60)
    os.killpg(proc.pid, signal.SIGINT)
    out, _ = proc.communicate(timeout=20)
    assert proc.returncode != 0 and b"KeyboardInterrupt" in out
    for pid, _ in ran(root).values():
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


class Item:
    def __init__(self, nodeid, fixturenames=()):
        self.nodeid, self.fixturenames = nodeid, fixturenames


def test_the_split_moves_whole_modules_keeps_job_modules_and_balances_the_rest(monkeypatch):
    monkeypatch.setattr(shards, "COSTS", {"a.py": 100, "b.py": 90, "c.py": 30, "d.py": 20, "j.py": 40})
    monkeypatch.setenv(shards.SWITCH_ENV, "2")
    items = [Item(f"{m}.py::t{i}", ("real_model_episodes",) if m == "j" else ()) for m in "abcdj" for i in range(2)]
    kept, moved = shards.split(items)
    # Heaviest first, each to the lighter half; j.py uses a job and starts here: 130 s there, 150 s here.
    assert {i.nodeid.split("::")[0] for i in moved} == {"a.py", "c.py"}
    assert {i.nodeid.split("::")[0] for i in kept} == {"b.py", "d.py", "j.py"}
    assert kept == [i for i in items if i in kept] and moved == [i for i in items if i in moved]  # order kept
    assert shards.split(items) == (kept, moved)  # the same split every time


def test_a_split_with_too_little_work_keeps_the_session_whole(monkeypatch):
    monkeypatch.delenv(shards.SWITCH_ENV, raising=False)
    monkeypatch.setattr(shards, "COSTS", {"a.py": 100, "b.py": 10})
    items = [Item("a.py::t"), Item("b.py::t")]
    assert shards.split(items) == (items, [])
