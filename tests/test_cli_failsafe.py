"""Every command fails safe: each bad-input kind is one `lhref: error:` line and exit 2 (1 for a check that found a
difference), never a traceback; an infrastructure failure is never a score; Ctrl-C exits 130 and leaves files as
they were."""

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from real_llm import alive
from worlds.household.testing import tiny_scene

ROOT = Path(__file__).resolve().parents[1]
BAD_BYTES = b"[Walk] <fridge> (10)\n\xff\xfe not utf-8\n"


def lhref(*args, stdin: bytes | None = None, cwd=None) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("LHREF_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "reference", *map(str, args)], input=stdin, capture_output=True,
                          cwd=cwd or ROOT, env=env, timeout=600)


def one_error_line(proc, *fragments: str, status: int = 2) -> str:
    err = proc.stderr.decode("utf-8", "replace")
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert proc.returncode == status, (proc.returncode, err)
    assert len(lines) == 1 and lines[0].startswith("lhref: error: "), err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


def dead_url() -> str:
    with socket.socket() as s:  # a port nobody listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"openai:http://127.0.0.1:{port}"


@pytest.fixture
def scene(tmp_path):
    graph = tmp_path / "graph.json"
    graph.write_text(json.dumps(tiny_scene()), encoding="utf-8")
    script = tmp_path / "script.txt"
    script.write_text("[Walk] <fridge> (10)\n", encoding="utf-8")
    return graph, script


# --------------------------------------------------------------------------- decoding, depth, size


def test_non_utf8_graph_script_and_jobs_are_one_line(tmp_path, scene):
    graph, script = scene
    bad = tmp_path / "bad.bin"
    bad.write_bytes(BAD_BYTES)
    one_error_line(lhref("household", "exec", "--graph", bad, "--script", script), str(bad), "not UTF-8", "line 2")
    one_error_line(lhref("household", "exec", "--graph", graph, "--script", bad), str(bad), "not UTF-8")
    one_error_line(lhref("household", "exec", "--jobs", bad), str(bad), "not UTF-8")


def test_deeply_nested_graph_is_one_line(tmp_path, scene):
    _, script = scene
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000, encoding="utf-8")
    one_error_line(lhref("household", "exec", "--graph", deep, "--script", script), str(deep), "nested deeper")


def test_huge_integers_in_a_graph_and_a_script_are_one_line(tmp_path, scene):
    graph, _ = scene
    huge = "9" * 5000
    script = tmp_path / "huge.txt"
    script.write_text(f"[Walk] <fridge> ({huge})\n", encoding="utf-8")
    one_error_line(lhref("household", "exec", "--graph", graph, "--script", script), str(script), "line 1")
    big_graph = tmp_path / "big.json"
    big_graph.write_text('{"nodes": [{"id": ' + huge + '}], "edges": []}', encoding="utf-8")
    one_error_line(lhref("household", "exec", "--graph", big_graph, "--script", script), str(big_graph), "digits")


def test_a_job_whose_graph_is_a_number_opens_no_file_descriptor(tmp_path):
    jobs = tmp_path / "jobs.jsonl"
    jobs.write_text('{"graph": 5, "script": "x"}\n', encoding="utf-8")
    one_error_line(lhref("household", "exec", "--jobs", jobs), str(jobs), "line 1", "two strings")


def test_malformed_task_files_under_fixtures_are_one_line(tmp_path):
    import shutil
    fixtures = tmp_path / "fixtures"
    shutil.copytree(ROOT / "fixtures" / "tasks", fixtures / "tasks")
    shutil.copytree(ROOT / "fixtures" / "expert", fixtures / "expert")
    (fixtures / "tasks" / "novel_scene-simple.jsonl").write_text("{not json\n", encoding="utf-8")
    line = one_error_line(lhref("household", "stats", "--fixtures", fixtures), "novel_scene-simple.jsonl")
    assert "not a task file" in line
    (fixtures / "tasks" / "base-hard.jsonl").write_bytes(BAD_BYTES)
    one_error_line(lhref("household", "show", "--split", "base", "--difficulty", "hard", "--task", "0",
                         "--fixtures", fixtures), "base-hard.jsonl")


def test_non_utf8_deep_and_huge_golden_inputs_are_answered_with_error_objects():
    stdin = b'{"x": 1.0}\n\xff\n' + b"[" * 100_000 + b"]" * 100_000 + b'\n{"x": ' + b"7" * 5000 + b"}\n"
    proc = lhref("golden", "run", "costs.norm", stdin=stdin)
    assert proc.returncode == 0 and b"Traceback" not in proc.stderr, proc.stderr
    answers = [json.loads(line) for line in proc.stdout.splitlines()]
    assert len(answers) == 4 and "value" in answers[0]
    assert answers[1]["error"].startswith("stdin line 2: not UTF-8")
    assert answers[2]["error"].startswith("stdin line 3: ") and answers[3]["error"].startswith("stdin line 4: ")


def test_broken_golden_case_files_are_failures_of_the_check_not_crashes(tmp_path):
    suite = tmp_path / "costs.norm"
    suite.mkdir()
    (suite / "a.json").write_bytes(b'{"x": "\xff"}')
    (suite / "b.json").write_text("[" * 100_000 + "]" * 100_000, encoding="utf-8")
    (suite / "c.json").write_text('{"x": ' + "1" * 5000 + "}", encoding="utf-8")
    proc = lhref("golden", "check", tmp_path)
    out = proc.stdout.decode()
    assert proc.returncode == 1 and b"Traceback" not in proc.stderr
    assert "a.json: not UTF-8" in out and "b.json: not valid JSON: nested too deeply" in out and "c.json" in out


def test_non_utf8_recording_is_one_line(tmp_path):
    recording = tmp_path / "r.jsonl"
    recording.write_bytes(b'{"key": "\xff"}\n')
    one_error_line(lhref("dahlia", "--task", "A", "--llm", f"replay:{recording}"), str(recording), "not UTF-8")
    one_error_line(lhref("tta", "--llm", f"replay:{recording}"), str(recording), "not UTF-8")


def test_sandbox_run_on_an_endless_device_is_one_line():
    one_error_line(lhref("sandbox", "run", "/dev/zero", "--task", "A"), "/dev/zero", "larger than")


def test_manifest_that_is_a_list_or_lacks_command_is_one_line(tmp_path, monkeypatch, capsys):
    from reference.cli import main
    from reference.commands import fixtures

    monkeypatch.setattr(fixtures, "RECORDED", tmp_path)
    for text, fragment in (("[]", "must be a JSON object"), ('{"demo": {"file": "demo.jsonl"}}', "'stub'"),
                           ('{"demo": {"file": "d.jsonl", "stub": "household", "output_sha256": "x"}}', "'command'")):
        (tmp_path / "MANIFEST.json").write_text(text, encoding="utf-8")
        assert main(["fixtures", "verify"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("lhref: error: ") and fragment in err
    (tmp_path / "MANIFEST.json").write_bytes(b"{\xff}")
    assert main(["fixtures", "verify"]) == 2
    assert "not UTF-8" in capsys.readouterr().err


# --------------------------------------------------------------------------- collaborators that fail


@pytest.mark.parametrize("argv", [
    ("dahlia", "--task", "A"),
    ("kitchen", "run", "--task", "kettle"),
    ("bench", "table3", "--seeds", "1", "--tasks", "A", "--variants", "full"),
    ("bench", "table4", "--seeds", "1", "--tasks", "G1", "--variants", "cap"),
    ("bench", "table5", "--seeds", "1", "--tasks", "kettle"),
    ("bench", "table1", "--seeds", "1", "--limit", "1"),
    ("bench", "table2", "--seeds", "1", "--limit", "1"),
    ("tta", "--task", "0"),
], ids=lambda a: " ".join(a[:2]))
def test_a_dead_server_or_a_replay_miss_ends_the_command_with_one_line(tmp_path, argv):
    one_error_line(lhref(*argv, "--llm", dead_url(), "--model", "m"), "the LLM failed", "connection refused")
    empty = tmp_path / "empty.jsonl"
    empty.write_text("", encoding="utf-8")
    one_error_line(lhref(*argv, "--llm", f"replay:{empty}"), "the LLM failed", "replay miss")


def test_model_and_key_variable_are_not_silently_ignored():
    one_error_line(lhref("dahlia", "--task", "A", "--model", "gpt"), "--model", "applies only to --llm openai")
    one_error_line(lhref("dahlia", "--task", "A", "--api-key-env", "X"), "--api-key-env", "applies only")
    one_error_line(lhref("dahlia", "--task", "A", "--llm", "openai:http://127.0.0.1:1", "--model", "m",
                         "--api-key-env", "LHREF_SURELY_UNSET_VARIABLE"), "LHREF_SURELY_UNSET_VARIABLE", "not set")


def test_openai_base_url_gets_v1_only_when_it_has_no_path():
    from reference.harness.llms import openai_base_url
    from reference.llm import LLMError

    assert openai_base_url("http://127.0.0.1:8080") == "http://127.0.0.1:8080/v1"
    assert openai_base_url("http://127.0.0.1:8080/") == "http://127.0.0.1:8080/v1"
    assert openai_base_url("http://127.0.0.1:8000/v1") == "http://127.0.0.1:8000/v1"
    assert openai_base_url("https://api.example.com/v1/") == "https://api.example.com/v1"
    assert openai_base_url("http://host/api/openai/v1") == "http://host/api/openai/v1"
    with pytest.raises(LLMError, match="http:// or https://"):
        openai_base_url("127.0.0.1:8080")


def test_demo_dot_works_without_fig2(tmp_path):
    dot = tmp_path / "demo.dot"
    proc = lhref("demo", "--dot", dot)
    assert proc.returncode == 0, proc.stderr
    text = dot.read_text(encoding="utf-8")
    assert text.startswith("digraph task_tree {") and "(root)" in text and "visit 1: [0]" in text


# --------------------------------------------------------------------------- outputs and bounds, before any work


def test_output_paths_are_checked_before_the_work(tmp_path):
    missing = tmp_path / "nodir" / "x"
    one_error_line(lhref("tta", "--record", missing), "no such directory")
    one_error_line(lhref("tta", "--trace", missing), "no such directory")
    one_error_line(lhref("demo", "--svg", missing), "no such directory")
    one_error_line(lhref("bench", "brittleness", "--svg", missing, "--limit", "1", "--seeds", "1"), "no such directory")
    one_error_line(lhref("dahlia", "--task", "A", "--render", tmp_path / "nodir" / "deeper"), "no such directory")
    one_error_line(lhref("household", "export", "--split", "base", "--difficulty", "hard", "--task", "0",
                         "--out", missing), "no such directory")
    one_error_line(lhref("golden", "regen", "--out", tmp_path / "nodir" / "g"), "no such directory")


def test_record_and_trace_must_be_different_files(tmp_path):
    same = tmp_path / "same.json"
    one_error_line(lhref("tta", "--record", same, "--trace", same), "--record and --trace", "same file")
    assert not same.exists()


def test_counts_are_checked_against_the_split():
    one_error_line(lhref("bench", "overhead", "--tasks", "100000"), "--tasks must be in 1..850")
    one_error_line(lhref("tta", "--task", "100000"), "out of range", "training")
    one_error_line(lhref("tta", "--split", "scaling"), "goals_1 .. goals_6")


def test_workers_are_capped_at_the_cpu_count(capsys, monkeypatch):
    from reference.harness import progress
    from reference.harness.bounds import cap_workers, cpu_count

    assert cap_workers(1) == 1
    assert cap_workers(100_000) == cpu_count()
    assert capsys.readouterr().err == ""  # stderr is not a terminal here: the note is left out
    monkeypatch.setattr(progress, "FORCED", True)  # --progress
    assert cap_workers(100_000) == cpu_count()
    assert f"capped at {cpu_count()}" in capsys.readouterr().err


def test_one_action_is_singular():
    from reference.commands.dahlia import plural

    assert plural(1, "action") == "1 action" and plural(0, "action") == "0 actions" and plural(3, "LLM call") == \
        "3 LLM calls"


# --------------------------------------------------------------------------- interrupts


def _as_a_foreground_command() -> None:
    """In the child before exec: SIGINT at its default, as for a command started at a terminal. A shell
    starts a background job (`pytest &`, a CI runner) with SIGINT ignored, and Python keeps an inherited
    SIG_IGN, so without this the tests would measure the runner's job control, not lhref."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start(*args, cwd=None) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-m", "reference", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=cwd or ROOT, env=env, preexec_fn=_as_a_foreground_command)


def catches_sigint(pid: int) -> bool:
    """Whether the process has its own SIGINT handler yet (Linux /proc: the SigCgt mask)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = next(line for line in status.splitlines() if line.startswith("SigCgt:")).split()[1]
    return bool(int(caught, 16) >> (signal.SIGINT - 1) & 1)


def interrupt(proc: subprocess.Popen, after: float) -> tuple[int, str, float]:
    """SIGINT ``after`` seconds after the interpreter is up; (exit status, stderr, seconds from the signal to
    the exit). A signal before Python has installed its handler would end the process by SIGINT's default
    action, which says nothing of lhref; on a loaded machine start-up alone can take seconds."""
    deadline = time.monotonic() + 60
    while not catches_sigint(proc.pid) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(after)
    assert proc.poll() is None, "the command ended before the interrupt: make it longer"
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err.decode("utf-8", "replace"), time.monotonic() - sent


def snapshot(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_ctrl_c_during_tta_leaves_the_recording_and_trace_byte_identical(tmp_path):
    record, trace = tmp_path / "calls.jsonl", tmp_path / "trace.json"
    record.write_bytes(b"old recording\n")
    trace.write_bytes(b"old trace\n")
    before = snapshot(tmp_path)
    # the episode takes about 1.7 s on an idle machine; 0.8 s is well inside it and well past start-up (0.3 s)
    status, err, _ = interrupt(start("tta", "--task", "3", "--record", record, "--trace", trace), after=0.8)
    assert status == 130 and err.strip().splitlines()[-1] == "lhref: interrupted" and "Traceback" not in err
    assert snapshot(tmp_path) == before  # no partial output, no temporary file left behind


def test_ctrl_c_during_golden_regen_leaves_the_folder_as_it_was(tmp_path):
    import shutil
    out = tmp_path / "golden"
    shutil.copytree(ROOT / "fixtures" / "golden", out)
    (out / "costs.norm" / "000-extra.json").write_text("stale\n", encoding="utf-8")
    before = snapshot(out)
    status, err, _ = interrupt(start("golden", "regen", "--out", out), after=3.0)
    assert status == 130 and "lhref: interrupted" in err and "Traceback" not in err
    assert snapshot(out) == before and sorted(p.name for p in tmp_path.iterdir()) == ["golden"]


def test_ctrl_c_during_fixtures_record_keeps_the_committed_recording(tmp_path):
    import shutil
    recorded = tmp_path / "recorded"
    shutil.copytree(ROOT / "fixtures" / "recorded", recorded)
    before = snapshot(recorded)
    code = ("import sys; from pathlib import Path; from reference.commands import fixtures; "
            f"fixtures.RECORDED = Path({str(recorded)!r}); from reference.cli import main; "
            "sys.exit(main(['fixtures', 'record', '--only', 'tta-base-hard-0003']))")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT)}, preexec_fn=_as_a_foreground_command)
    # interrupt while the episode runs: once its temporary recording exists (a fixed delay can land after the
    # command ended, during interpreter shutdown, when Python no longer answers SIGINT with KeyboardInterrupt)
    deadline = time.monotonic() + 60
    while not list(recorded.glob(".tta-base-hard-0003.jsonl.*.tmp")) and time.monotonic() < deadline:
        time.sleep(0.02)
    status, err, _ = interrupt(proc, after=0.3)
    assert status == 130 and "lhref: interrupted" in err and "Traceback" not in err
    assert snapshot(recorded) == before


def test_fixtures_verify_stops_on_ctrl_c_within_a_second():
    status, err, seconds = interrupt(start("fixtures", "verify"), after=4.0)
    assert status == 130 and err.strip().splitlines()[-1] == "lhref: interrupted" and "DRIFT" not in err
    assert seconds < 1.0, seconds


def test_an_interrupted_staged_folder_leaves_the_destination_untouched(tmp_path):
    from reference.harness.files import StagedDir

    final = tmp_path / "render"
    final.mkdir()
    (final / "keep.png").write_bytes(b"keep")
    with pytest.raises(KeyboardInterrupt):
        with StagedDir(final) as work:
            (work / "episode-1-before.png").write_bytes(b"new")
            raise KeyboardInterrupt
    assert snapshot(tmp_path) == {Path("render/keep.png"): b"keep"}
    with StagedDir(final) as work:
        (work / "episode-1-before.png").write_bytes(b"new")
    assert snapshot(final) == {Path("keep.png"): b"keep", Path("episode-1-before.png"): b"new"}


def test_usage_mistakes_and_huge_numbers_on_the_command_line_are_one_line():
    one_error_line(lhref("tta", "--seed", "9" * 5000), "tta: argument --seed", "at most")
    one_error_line(lhref("dahlia", "--task", "A", "--seed", str(2 ** 63)), "outside")
    one_error_line(lhref("tta", "--no-such-flag"), "unrecognized arguments")
    one_error_line(lhref("bench", "table1", "--seeds", "x"), "bench table1", "invalid")


def test_a_recording_that_never_ends_is_refused():
    one_error_line(lhref("dahlia", "--task", "A", "--llm", "replay:/dev/zero"), "/dev/zero", "larger than")


@pytest.mark.parametrize("argv", [("dahlia", "--task", "A"), ("kitchen", "run", "--task", "kettle")],
                         ids=lambda a: a[0])
def test_ctrl_c_while_waiting_for_a_silent_server_leaves_the_render_folder_as_it_was(tmp_path, argv):
    with socket.socket() as server:  # accepts the connection (backlog) and never answers
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        url = f"openai:http://127.0.0.1:{server.getsockname()[1]}"
        render = tmp_path / "render"
        render.mkdir()
        (render / "episode-1-before.png").write_bytes(b"an earlier run's picture")
        before = snapshot(tmp_path)
        status, err, _ = interrupt(start(*argv, "--render", render, "--llm", url, "--model", "m"), after=3.0)
    assert status == 130 and err.strip().splitlines()[-1] == "lhref: interrupted" and "Traceback" not in err
    assert snapshot(tmp_path) == before and sorted(p.name for p in tmp_path.iterdir()) == ["render"]


# A Ctrl-C sent to the process lands on whichever of its threads the kernel picks: a library's (numpy's
# BLAS threads) or one of ours. Python then runs its handler in the main thread only when that thread
# next runs bytecode, so a main thread asleep in one long wait would answer only at the wait's end.
# Each script below directs SIGINT at another thread (`pthread_kill`, as the kernel may) while the main
# thread waits on a server or a port that never answers, and prints how long the interrupt took.
POKED = """
import signal, sys, threading, time
sys.path.insert(0, {root!r})

def poke():
    time.sleep(1.0)
    signal.pthread_kill(threading.get_ident(), signal.SIGINT)  # this thread takes it, not the main one

threading.Thread(target=poke, daemon=True).start()
start = time.monotonic()
try:
    {wait}
except KeyboardInterrupt:
    print(round(time.monotonic() - start, 2))
    sys.exit(0)
sys.exit(3)
"""


def _seconds_to_answer_a_poke(wait: str) -> float:
    proc = subprocess.run([sys.executable, "-c", POKED.format(root=str(ROOT), wait=wait)], capture_output=True,
                          text=True, timeout=120, preexec_fn=_as_a_foreground_command)
    assert proc.returncode == 0, proc.stderr
    return float(proc.stdout)


def test_ctrl_c_landing_on_another_thread_ends_a_request_to_a_silent_server_at_once():
    with socket.socket() as server:  # accepts the connection (backlog) and never answers
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        wait = ("from llm_stub.openai_compat import OpenAICompatLLM; from reference.llm import LLMRequest, chat; "
                f"OpenAICompatLLM('http://127.0.0.1:{server.getsockname()[1]}', 'm', timeout=600, retries=0)"
                ".complete(LLMRequest(chat('s', 'u'), 'plan', 1, 0.0, 0))")
        assert _seconds_to_answer_a_poke(wait) < 5.0  # not the 600 s of the answer's deadline


def test_ctrl_c_landing_on_another_thread_ends_a_wait_on_a_silent_port_at_once(tmp_path):
    port = tmp_path / "silent.sh"
    port.write_text("#!/bin/sh\nexec sleep 120\n")
    port.chmod(0o755)
    wait = f"from reference.golden.port import run_port; run_port([{str(port)!r}], 'costs.f', [b'{{}}'], 60)"
    assert _seconds_to_answer_a_poke(wait) < 5.0  # not the port's 60 s answer timeout


def test_a_replayed_recording_cannot_also_be_the_one_written(tmp_path):
    recording = tmp_path / "r.jsonl"
    recording.write_text("", encoding="utf-8")
    one_error_line(lhref("dahlia", "--task", "A", "--llm", f"replay:{recording}", "--record", recording),
                   "is the recording --llm replays")
    assert recording.read_text(encoding="utf-8") == ""


def _pool_workers(pid: int) -> list[int]:
    """The multiprocessing workers whose parent is ``pid`` (Linux /proc)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            parent = int(stat.read_text().rsplit(")", 1)[1].split()[1])
            command = (stat.parent / "cmdline").read_bytes()
        except OSError:
            continue
        if parent == pid and b"spawn_main" in command:
            out.append(int(stat.parent.name))
    return out


def _bench_with_two_workers() -> tuple[subprocess.Popen, list[int]]:
    proc = start("bench", "table1", "--seeds", "1", "--limit", "40", "--workers", "2")
    deadline = time.monotonic() + 60
    while len(workers := _pool_workers(proc.pid)) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(1.0)  # the workers are running episodes
    assert proc.poll() is None and len(workers) == 2, "no pool of two, or the benchmark ended before the signal"
    return proc, workers


def _gone_within(pids: list[int], seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while any(alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not any(alive(p) for p in pids)


@pytest.mark.skipif(not sys.platform.startswith("linux") or (os.cpu_count() or 1) < 2,
                    reason="reads /proc; needs 2 CPUs for a pool")
def test_sigterm_stops_a_benchmark_and_its_worker_pool():
    proc, workers = _bench_with_two_workers()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    err = err.decode("utf-8", "replace")
    assert proc.returncode == 143 and err.strip().splitlines()[-1] == "lhref: terminated" and "Traceback" not in err
    assert _gone_within(workers, 10.0), "a worker outlived the command"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc; PR_SET_PDEATHSIG is Linux's")
def test_a_worker_busy_with_a_long_job_ends_when_its_parent_is_killed_outright():
    # a worker between jobs would end anyway (its job queue closes); one inside a long job only by the
    # kernel's parent-death signal
    code = ("import multiprocessing, sys, time\n"
            "from reference.harness.bounds import ignore_interrupts\n"
            "if __name__ == '__main__':\n"
            "    pool = multiprocessing.get_context('spawn').Pool(1, initializer=ignore_interrupts)\n"
            "    pool.apply_async(time.sleep, (120,))\n"
            "    time.sleep(2.0)\n"
            "    print('ready', flush=True)\n"
            "    time.sleep(120)\n")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.stdout.readline() == b"ready\n"
    workers = _pool_workers(proc.pid)
    assert len(workers) == 1
    proc.kill()  # SIGKILL: no clean-up runs in the parent
    proc.communicate(timeout=60)
    assert _gone_within(workers, 10.0), "a worker outlived its killed parent"
