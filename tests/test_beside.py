"""tests/beside.py: a job's result, its failure and its time limit reach the waiting test; the queue runs
jobs one at a time in the order the suite needs them; nothing a job started outlives it."""

import json
import textwrap
import time
from types import SimpleNamespace

import pytest

import beside
from real_llm import alive


def script(tmp_path, name, body):
    path = tmp_path / name
    path.write_text("import json, os, subprocess, sys, time\nout = sys.argv[1]\n" + textwrap.dedent(body),
                    encoding="utf-8")
    return str(path)  # absolute: beside resolves a job's script against tests/, which keeps it as it is


def test_a_job_hands_its_result_to_the_test(tmp_path):
    job = beside.Job(script(tmp_path, "ok.py", """
        open(os.path.join(out, "result.json"), "w").write(json.dumps({"answer": 42}))
    """), timeout=60)
    try:
        assert job.result() == {"answer": 42}
    finally:
        job.remove()
    assert not job.out.exists()


def test_a_failing_job_fails_the_test_with_its_output(tmp_path):
    job = beside.Job(script(tmp_path, "bad.py", """
        print("the executor could not load the graph")
        sys.exit(3)
    """), timeout=60)
    try:
        with pytest.raises(AssertionError, match=r"exited with status 3:\nthe executor could not load the graph"):
            job.result()
    finally:
        job.remove()


def test_a_job_past_its_time_is_killed_with_everything_it_started(tmp_path):
    job = beside.Job(script(tmp_path, "slow.py", """
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
        open(os.path.join(out, "child"), "w").write(str(child.pid))
        print("started", flush=True)
        time.sleep(600)
    """), timeout=3)
    try:
        with pytest.raises(AssertionError, match=r"gave no result within 3 s:\nstarted"):
            job.result()
        child = int((job.out / "child").read_text())
        deadline = time.monotonic() + 10
        while alive(child) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(child)
    finally:
        job.remove()


def test_the_queue_runs_one_job_at_a_time_in_the_order_of_need(tmp_path, monkeypatch):
    log = tmp_path / "log.txt"
    body = f"""
        with open({str(log)!r}, "a") as f: f.write(f"start {{sys.argv[0][-4:-3]}}\\n")
        time.sleep(0.3)
        with open({str(log)!r}, "a") as f: f.write(f"end {{sys.argv[0][-4:-3]}}\\n")
        open(os.path.join(out, "result.json"), "w").write("{{}}")
    """
    jobs = {name: beside.Job(script(tmp_path, f"job{name[-1]}.py", body), timeout=60) for name in ("ja", "jb", "jc")}
    for name, job in jobs.items():
        monkeypatch.setitem(beside.JOBS, name, job)
    items = [SimpleNamespace(fixturenames=["tmp_path"]), SimpleNamespace(fixturenames=["jc"]),
             SimpleNamespace(fixturenames=["ja", "jc"]), SimpleNamespace(fixturenames=["ja"])]
    try:
        beside.start_for(items)  # jb: no item asks for it
        assert jobs["ja"].result() == {} and jobs["jc"].result() == {}
        assert log.read_text().split("\n")[:-1] == ["start c", "end c", "start a", "end a"]
        assert jobs["jb"].process is None
    finally:
        for job in jobs.values():
            job.remove()


def test_a_removed_job_is_gone_and_its_folder_too(tmp_path):
    job = beside.Job(script(tmp_path, "forever.py", """
        open(os.path.join(out, "pid"), "w").write(str(os.getpid()))
        time.sleep(600)
    """), timeout=600)
    job.start()
    deadline = time.monotonic() + 10
    while not (job.out / "pid").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    pid = json.loads((job.out / "pid").read_text())
    job.remove()
    assert not alive(pid) and not job.out.exists()


def test_modules_that_use_a_job_move_whole_to_the_end_in_their_order():
    def item(path, *fixtures):
        return SimpleNamespace(path=path, fixturenames=list(fixtures), name=f"{path}:{fixtures}")

    items = [item("a.py"), item("b.py", "interop_rows"), item("b.py"), item("c.py"), item("d.py"),
             item("d.py", "real_model_episodes"), item("e.py")]
    moved = beside.jobs_last(items)
    assert [i.path for i in moved] == ["a.py", "c.py", "e.py", "b.py", "b.py", "d.py", "d.py"]
    assert sorted(map(id, moved)) == sorted(map(id, items))
