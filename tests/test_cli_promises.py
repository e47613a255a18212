"""The command line's promises at its edges (README, docs/index.md "The error path, writes and interrupts"): a
failure is one stderr line, progress and notes only on a terminal or with --progress, a failed model is an error and
never a result, every writer keeps its old file on Ctrl-C and SIGTERM, and paths that collide or values out of
range are refused before any work. Each case runs `lhref` in a subprocess."""

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "fixtures" / "recorded" / "demo.jsonl"
EXPORT = ("household", "export", "--split", "base", "--difficulty", "simple", "--task", "0", "--out")


def lhref(*args, cwd=None, timeout=300) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("LHREF_DEBUG", None)
    return subprocess.run([sys.executable, "-B", "-m", "reference", *map(str, args)], capture_output=True,
                          cwd=cwd or ROOT, env=env, timeout=timeout)


def start(*args) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-B", "-m", "reference", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=ROOT, env=env,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def one_error_line(proc, *fragments: str) -> str:
    err = proc.stderr.decode("utf-8", "replace")
    lines = err.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and lines[0].startswith("lhref: error: "), (proc.returncode, err)
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


class SilentServer:
    """Accepts connections and never answers: a model server that hangs."""

    def __init__(self) -> None:
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.url = f"openai:http://127.0.0.1:{self.sock.getsockname()[1]}/v1"
        self.held: list[socket.socket] = []
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self) -> None:
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.held.append(conn)

    def close(self) -> None:
        self.sock.close()
        for conn in self.held:
            conn.close()


def dead_url() -> str:
    with socket.socket() as s:  # a port nobody listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        return f"openai:http://127.0.0.1:{s.getsockname()[1]}/v1"


# --------------------------------------------------------------------------- stderr: one line, progress on a terminal


def test_a_successful_command_writes_nothing_to_a_non_terminal_stderr(tmp_path):
    proc = lhref(*EXPORT, tmp_path / "scene.json")
    assert proc.returncode == 0 and proc.stderr == b""
    proc = lhref("bench", "overhead", "--tasks", "1", "--json")
    assert proc.returncode == 0 and proc.stderr == b"", proc.stderr  # its episode counter is for a terminal
    assert "median_ms_per_llm_call" in json.loads(proc.stdout)


@pytest.mark.parametrize("where", ["before", "after"])
def test_progress_asks_for_the_notes_anywhere_on_the_line(tmp_path, where):
    args = [*EXPORT, tmp_path / "scene.json"]
    proc = lhref(*(["--progress", *args] if where == "before" else [*args, "--progress"]))
    assert proc.returncode == 0
    assert proc.stderr.decode().strip().splitlines() == [f"lhref: {tmp_path / 'scene.json'}: 36 nodes, 53 edges"]


def test_golden_regen_reports_its_counts_on_stdout(tmp_path):
    proc = lhref("golden", "regen", "--out", tmp_path / "g", "--suite", "costs.norm")
    assert proc.returncode == 0 and proc.stderr == b"" and b"costs.norm: " in proc.stdout


# --------------------------------------------------------------------------- a failed model is never a result


def test_corpus_collect_against_a_dead_server_is_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "corpus.jsonl"
    out.write_text("old\n", encoding="utf-8")
    proc = lhref("corpus", "collect", DEMO, "--per-purpose", "1", "--out", out, "--llm", dead_url(),
                 "--model", "m", "--llm-timeout", "2")
    one_error_line(proc, "the LLM failed")
    assert proc.stdout == b"" and out.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["corpus.jsonl"]


def test_corpus_collect_refuses_a_purpose_the_recordings_do_not_have(tmp_path):
    one_error_line(lhref("corpus", "collect", DEMO, "--purposes", "bogus", "--out", tmp_path / "c.jsonl",
                         "--llm", f"replay:{DEMO}"), "--purposes", "'bogus'")
    one_error_line(lhref("corpus", "collect", DEMO, "--purposes", "plan,", "--out", tmp_path / "c.jsonl",
                         "--llm", f"replay:{DEMO}"), "--purposes", "''")


# --------------------------------------------------------------------------- signals


@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_corpus_collect_stops_at_once_on_a_signal_and_keeps_its_old_file(tmp_path, sig, status):
    """A request in flight to a server that never answers does not hold the command: it ends within a second or
    two, and --out keeps the bytes it had."""
    server = SilentServer()
    out = tmp_path / "corpus.jsonl"
    out.write_text("old\n", encoding="utf-8")
    try:
        proc = start("corpus", "collect", DEMO, "--per-purpose", "2", "--concurrency", "2", "--out", out,
                     "--llm", server.url, "--model", "m", "--llm-timeout", "60")
        deadline = time.monotonic() + 60
        while len(server.held) < 2 and time.monotonic() < deadline:  # both requests in flight
            time.sleep(0.05)
        assert proc.poll() is None and server.held
        proc.send_signal(sig)
        sent = time.monotonic()
        _, err = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        server.close()
    assert proc.returncode == status, err
    assert took < 5, took
    assert err.decode().strip().splitlines() == [f"lhref: {'interrupted' if sig == signal.SIGINT else 'terminated'}"]
    assert out.read_text(encoding="utf-8") == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == [out.name]


@pytest.mark.parametrize("after", [0.3, 0.6, 1.0])
def test_ctrl_c_while_the_commands_load_is_one_line_never_a_traceback(after):
    proc = start("tta", "--split", "base", "--difficulty", "hard", "--task", "3")
    time.sleep(after)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    text = err.decode("utf-8", "replace")
    assert "Traceback" not in text and proc.returncode == 130, (proc.returncode, text)
    assert text.strip().splitlines() == ["lhref: interrupted"]


# --------------------------------------------------------------------------- collisions


def test_bench_real_refuses_to_record_into_the_recording_it_replays(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("bench", "real", "--llm", f"replay:{copy}", "--record", copy), "same file")
    assert copy.read_bytes() == DEMO.read_bytes()


def test_corpus_collect_refuses_to_write_over_a_source_or_its_recording(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("corpus", "collect", copy, "--out", copy, "--llm", f"replay:{DEMO}"), "same file")
    link = tmp_path / "link.jsonl"
    link.symlink_to(copy)  # the same file under another name
    one_error_line(lhref("corpus", "collect", copy, "--out", tmp_path / "c.jsonl", "--record", link,
                         "--llm", f"replay:{DEMO}"), "same file")
    assert copy.read_bytes() == DEMO.read_bytes() and sorted(p.name for p in tmp_path.iterdir()) == [
        "demo.jsonl", "link.jsonl"]


def test_tta_refuses_an_output_on_the_replayed_recording_and_two_outputs_on_one_file(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("tta", "--llm", f"replay:{copy}", "--svg", copy), "same file")
    one_error_line(lhref("tta", "--record", tmp_path / "x", "--svg", tmp_path / "." / "x"), "same file")
    assert copy.read_bytes() == DEMO.read_bytes()
