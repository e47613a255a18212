"""The command line's promises at its edges (README, docs/index.md "The error path, writes and interrupts"): a
failure is one stderr line, progress and notes only on a terminal or with --progress, a failed model is an error and
never a result, every writer keeps its old file on Ctrl-C and SIGTERM, and paths that collide or values out of
range are refused before any work. Each case runs `lhref` in a subprocess."""

from http.client import parse_headers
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
    # 130, or death by SIGINT itself when the interpreter re-raises the signal on its way out after an
    # interrupt inside an import: a shell reports both as 130, and either way the one line was said
    assert "Traceback" not in text and proc.returncode in (130, -signal.SIGINT), (proc.returncode, text)
    assert text.strip().splitlines() == ["lhref: interrupted"]


# --------------------------------------------------------------------------- collisions


def test_bench_real_refuses_to_record_into_the_recording_it_replays(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("bench", "real", "--llm", f"replay:{copy}", "--record", copy),
                   "is the recording --llm replays")
    assert copy.read_bytes() == DEMO.read_bytes()


def test_corpus_collect_refuses_to_write_over_a_source_or_its_recording(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("corpus", "collect", copy, "--out", copy, "--llm", f"replay:{DEMO}"),
                   "is the source recording")
    link = tmp_path / "link.jsonl"
    link.symlink_to(copy)  # the same file under another name
    one_error_line(lhref("corpus", "collect", copy, "--out", tmp_path / "c.jsonl", "--record", link,
                         "--llm", f"replay:{DEMO}"), f"--record {link} is the source recording")
    assert copy.read_bytes() == DEMO.read_bytes() and sorted(p.name for p in tmp_path.iterdir()) == [
        "demo.jsonl", "link.jsonl"]


def test_tta_refuses_an_output_on_the_replayed_recording_and_two_outputs_on_one_file(tmp_path):
    copy = tmp_path / "demo.jsonl"
    copy.write_bytes(DEMO.read_bytes())
    one_error_line(lhref("tta", "--llm", f"replay:{copy}", "--svg", copy), "is the recording --llm replays")
    one_error_line(lhref("tta", "--record", tmp_path / "x", "--svg", tmp_path / "." / "x"), "same file")
    assert copy.read_bytes() == DEMO.read_bytes()


# --------------------------------------------------------------------------- network faults, worded


def read_whole_request(conn: socket.socket) -> None:
    """Read the request to the end of its body. Closing a socket with unread bytes sends a reset, and a reset
    can overtake the reply: the client would report a dropped connection instead of the reply's fault."""
    with conn.makefile("rb") as request:
        request.readline()  # the request line
        headers = parse_headers(request)
        request.read(int(headers.get("Content-Length") or 0))


class RawServer:
    """A TCP server that answers every connection with ``reply`` (bytes), sent ``drip`` bytes at a time with
    ``pause`` seconds between, then holds the connection (``hold``) or closes it."""

    def __init__(self, reply: bytes, drip: int = 0, pause: float = 0.0, hold: bool = False) -> None:
        self.reply, self.drip, self.pause, self.hold = reply, drip, pause, hold
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.url = f"openai:http://127.0.0.1:{self.sock.getsockname()[1]}/v1"
        self.stop = threading.Event()
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            threading.Thread(target=self._answer, args=(conn,), daemon=True).start()

    def _answer(self, conn: socket.socket) -> None:
        try:
            conn.settimeout(1.0)
            try:
                read_whole_request(conn)
            except OSError:
                pass
            step = self.drip or len(self.reply)
            for i in range(0, len(self.reply), step):
                if self.stop.is_set():
                    return
                conn.sendall(self.reply[i:i + step])
                time.sleep(self.pause)
            while self.hold and not self.stop.is_set():
                time.sleep(0.1)
        except OSError:
            pass
        finally:
            conn.close()

    def close(self) -> None:
        self.stop.set()
        self.sock.close()


def http(body: bytes, head: bytes = b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\n") -> bytes:
    return head + b"Content-Length: " + str(len(body)).encode() + b"\r\n\r\n" + body


ANSWER = json.dumps({"choices": [{"message": {"content": "Navigate(kitchen)"}}]}).encode()
FAULTS = {
    "bad-status-line": (b"HTTP/9 what\r\n\r\n", "not valid HTTP"),
    "no-status-line": (b"garbage\r\n\r\n", "not valid HTTP"),
    "incomplete-body": (b"HTTP/1.1 200 OK\r\nContent-Length: 500\r\n\r\n{\"choices\"", "not valid HTTP"),
    "bad-chunking": (b"HTTP/1.1 200 OK\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\nabc\r\n0\r\n\r\n", "not valid HTTP"),
    "huge-header-line": (b"HTTP/1.1 200 OK\r\nX-Big: " + b"a" * 70_000 + b"\r\n\r\n", "not valid HTTP"),
    "too-many-headers": (b"HTTP/1.1 200 OK\r\n" + b"".join(b"X-%d: 1\r\n" % i for i in range(150)) + b"\r\n",
                         "not valid HTTP"),
    "huge-number": (http(b'{"choices": [{"message": {"content": "a"}}], "usage": {"prompt_tokens": '
                         + b"9" * 5000 + b"}}"), "not JSON"),
    "not-json": (http(b"<html>hello</html>"), "not JSON"),
}


@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_a_server_that_breaks_http_is_one_worded_line(fault):
    reply, words = FAULTS[fault]
    server = RawServer(reply)
    try:
        proc = lhref("tta", "--split", "base", "--difficulty", "simple", "--task", "0", "--llm", server.url,
                     "--model", "m", "--llm-timeout", "3", timeout=120)
    finally:
        server.close()
    line = one_error_line(proc, words, "127.0.0.1")
    assert "internal error" not in line


@pytest.mark.parametrize("where", ["headers", "body"])
def test_llm_timeout_is_a_deadline_for_the_whole_answer_even_when_it_drips(where):
    """A server that sends one byte every 0.2 s never trips a read timeout; --llm-timeout 1 still ends each try."""
    reply = http(ANSWER)
    split = reply.index(b"\r\n\r\n") + 4
    server = RawServer(reply, drip=1, pause=0.2) if where == "headers" else None
    if where == "body":
        server = RawServer(reply[:split] + reply[split:], drip=1, pause=0.2)
    start = time.monotonic()
    try:
        proc = lhref("tta", "--split", "base", "--difficulty", "simple", "--task", "0", "--llm", server.url,
                     "--model", "m", "--llm-timeout", "1", timeout=120)
    finally:
        server.close()
    took = time.monotonic() - start
    one_error_line(proc, "no answer from", "within 1 s")
    assert took < 25, took  # three tries of 1 s each and their backoff, plus start-up; the drip alone takes 60 s


@pytest.mark.parametrize("key", ["abc\ndef", "ключ", "tab\there", "x\x7f"])
def test_an_api_key_no_header_can_carry_is_one_line_and_never_printed(key):
    env_name = "LHREF_TEST_KEY"
    env = {**os.environ, "PYTHONPATH": str(ROOT), env_name: key}
    proc = subprocess.run([sys.executable, "-B", "-m", "reference", "tta", "--llm", "openai:http://127.0.0.1:9/v1",
                           "--model", "m", "--api-key-env", env_name], capture_output=True, cwd=ROOT, env=env,
                          timeout=120)
    line = one_error_line(proc, "API key", env_name)
    assert key not in line and key.encode() not in proc.stdout + proc.stderr


@pytest.mark.parametrize("url", ["http://[::1", "http://127.0.0.1:0x50/v1", "http://127.0.0.1:99999", "http://a b",
                                 "http://x\n/v1", "http://:80", "http://127.0.0.1:0"])
def test_a_malformed_server_url_is_one_worded_line(url):
    line = one_error_line(lhref("tta", "--llm", f"openai:{url}", "--model", "m"), "--llm openai:BASE_URL")
    assert "internal error" not in line


# --------------------------------------------------------------------------- values checked before any work


@pytest.mark.parametrize("value", ["inf", "nan", "-1", "0", "1e300", "soon"])
def test_llm_timeout_must_be_a_finite_positive_number_of_seconds(value):
    one_error_line(lhref("tta", "--llm-timeout", value), "--llm-timeout")


@pytest.mark.parametrize("growths, words", [("0,much", "'much'"), ("0,,1", "item 2"), ("0,", "item 2"),
                                            ("inf", "finite"), ("nan", "finite"), ("-1", "at least 0")])
def test_number_lists_are_checked_item_by_item(growths, words):
    one_error_line(lhref("bench", "sensitivity", "--growths", growths), "--growths", words)
    one_error_line(lhref("bench", "dahlia-sweep", "--values", growths), "--values", words)


def test_fixtures_record_only_an_empty_name_records_nothing(tmp_path):
    one_error_line(lhref("fixtures", "record", "--only", ""), "unknown recording ''")


def test_golden_run_with_stdin_closed_is_one_line():
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-B", "-m", "reference", "golden", "run", "costs.norm"], cwd=ROOT, env=env,
                          capture_output=True, timeout=60, stdin=None, preexec_fn=lambda: os.close(0))
    one_error_line(proc, "stdin is closed")


def test_text_an_ascii_terminal_cannot_show_is_escaped_not_a_crash(tmp_path):
    """bench calibration prints '±' at the very end: under an ASCII-only locale it must still end with exit 0."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "LC_ALL": "C", "LANG": "C", "PYTHONUTF8": "0",
           "PYTHONIOENCODING": "ascii", "PYTHONCOERCECLOCALE": "0"}
    proc = subprocess.run([sys.executable, "-B", "-m", "reference", "bench", "calibration", "--seeds", "1", "--limit", "1"],
                          capture_output=True, cwd=ROOT, env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert b"\\xb1" in proc.stdout and proc.stderr == b""


def test_lhref_debug_shows_no_traceback_for_an_ordinary_bad_input():
    env = {**os.environ, "PYTHONPATH": str(ROOT), "LHREF_DEBUG": "1"}
    proc = subprocess.run([sys.executable, "-B", "-m", "reference", "tta", "--task", "99999"], capture_output=True,
                          cwd=ROOT, env=env, timeout=60)
    one_error_line(proc, "out of range")


# --------------------------------------------------------------------------- the docs' commands


def documented_commands() -> list[tuple[str, str]]:
    """Every `lhref ...` line of a code block in README.md and docs/index.md, with where it stands."""
    import re
    found = []
    for doc in ("README.md", "docs/index.md"):
        text = (ROOT / doc).read_text(encoding="utf-8")
        for block in re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S):
            joined = block.replace("\\\n", " ")
            for line in joined.splitlines():
                line = line.split("  #")[0].strip()
                for part in line.split("&&"):
                    part = part.strip().removeprefix(".venv/bin/")
                    if part.startswith("lhref "):
                        found.append((doc, part))
    return found


def test_the_docs_show_lhref_commands():
    assert len(documented_commands()) >= 10


@pytest.mark.parametrize("doc, line", documented_commands(), ids=lambda v: v if len(v) < 60 else v[:60])
def test_every_documented_command_is_one_lhref_accepts(doc, line):
    """Each command line in the README and docs/index.md parses: a renamed flag or command fails here."""
    import shlex

    from reference.cli import UsageError, build_parser
    try:
        build_parser().parse_args(shlex.split(line)[1:])
    except UsageError as exc:
        raise AssertionError(f"{doc}: {line}: {exc}") from None


def test_the_first_commands_run_as_written_after_the_quick_start(tmp_path):
    """Every line of the README's "First commands" but the benchmark, run as written with the venv's lhref in a
    scratch folder: each exits 0 and writes the file it names."""
    import re
    import shlex
    lhref_bin = Path(sys.executable).with_name("lhref")
    if not lhref_bin.exists():
        pytest.skip("lhref is not installed beside this Python (the Quick start's pip install -e puts it there)")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"## First commands.*?```\n(.*?)```", readme, flags=re.S).group(1)
    lines = [line.split("  #")[0].strip() for line in block.splitlines() if line.startswith("lhref ")]
    assert len(lines) >= 5 and block.startswith(". .venv/bin/activate")
    for line in lines:
        if line.startswith("lhref bench "):
            continue  # minutes long: its flags are checked by test_every_documented_command_is_one_lhref_accepts
        argv = shlex.split(line)
        proc = subprocess.run([str(lhref_bin), *argv[1:]], cwd=tmp_path, capture_output=True, timeout=300)
        assert proc.returncode == 0, (line, proc.stderr)
        for flag in ("--svg", "--out"):
            if flag in argv:
                assert (tmp_path / argv[argv.index(flag) + 1]).stat().st_size > 0, line


def test_outputs_that_collide_are_refused_in_every_command_that_writes_two(tmp_path):
    same = tmp_path / "same"
    for args in (["dahlia", "--task", "A", "--record", same, "--render", same],
                 ["bench", "table3", "--seeds", "1", "--record", same, "--svg", same],
                 ["bench", "table5", "--seeds", "1", "--record", same, "--svg", same],
                 ["bench", "table1", "--seeds", "1", "--record", same, "--svg", same]):
        one_error_line(lhref(*args), "name the same file")
    one_error_line(lhref("bench", "table3", "--svg", ""), "must name a file")
    assert list(tmp_path.iterdir()) == []


def test_golden_compare_refuses_a_file_over_the_input_cap_before_reading_it(tmp_path):
    big = tmp_path / "big.jsonl"
    with open(big, "wb") as out:
        out.truncate(300 * 1024 * 1024)  # sparse: no disk is used
    one_error_line(lhref("golden", "compare", "costs.norm", big, big), "larger than")


def test_a_long_benchmark_says_how_long_it_has_left_with_its_progress():
    proc = lhref("bench", "table3", "--seeds", "1", "--tasks", "A,B", "--progress")
    lines = proc.stderr.decode().splitlines()
    assert proc.returncode == 0 and lines and all("left)" in line or "(done)" in line for line in lines), lines
    assert lines[-1].endswith("(done)")
    quiet = lhref("bench", "table3", "--seeds", "1", "--tasks", "A")
    assert quiet.returncode == 0 and quiet.stderr == b""


def test_the_estimate_follows_the_pace_of_the_steps_done():
    from reference.harness.progress import Estimate
    clock = iter([0.0, 10.0, 20.0, 40.0])
    estimate = Estimate(4)
    estimate.started, estimate.clock = next(clock), lambda: next(clock)
    assert estimate.step() == "about 30 s left"  # 10 s a step, 3 to go
    assert estimate.step() == "about 20 s left"
    assert estimate.step(2) == "done"


@pytest.mark.parametrize("budget", ["seconds=1e300", "cpu_seconds=99999999999999999999", "steps=1e400",
                                    "seconds=inf", "actions=-1"])
def test_a_sandbox_budget_out_of_range_is_one_line(tmp_path, budget):
    plan = tmp_path / "plan.py"
    plan.write_text("x = 1\n", encoding="utf-8")
    line = one_error_line(lhref("sandbox", "run", plan, "--task", "A", "--budget", budget), "--budget")
    assert "internal error" not in line
