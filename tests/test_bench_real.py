"""`lhref bench real`: the same figures and recording for any concurrency; hostile endpoints never crash it."""

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from llm_stub.recorded import load_records
from reference.commands.fixtures import _run

TIMINGS = ("wall_s", "calls_per_s", "server", "concurrency")  # what may differ between runs


def figures(out: str) -> dict:
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items() if k not in TIMINGS}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value
    return strip(json.loads(out))


def bench(*args):
    status, out, err = _run(["bench", "real", "--tasks", "1", "--json", *args])
    assert status == 0, err
    return out


def test_results_and_recording_do_not_depend_on_concurrency(tmp_path):
    one, four = tmp_path / "one.jsonl", tmp_path / "four.jsonl"
    a = figures(bench("--record", str(one)))
    b = figures(bench("--concurrency", "4", "--record", str(four)))
    assert a == b
    assert one.read_bytes() == four.read_bytes()
    assert a["llm_calls"] == len(load_records(one)) == sum(e["llm_calls"] for e in a["episodes"])
    assert {e["method"] for e in a["episodes"]} == {"tta", "cot", "dahlia"}
    replayed = figures(bench("--llm", f"replay:{one}", "--concurrency", "3"))
    assert {k: v for k, v in replayed.items() if k != "llm"} == {k: v for k, v in a.items() if k != "llm"}


class Hostile:
    """An OpenAI-compatible endpoint that answers every request with ``text`` (or an HTTP error)."""

    def __init__(self, text: str, status: int = 200):
        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                self.rfile.read(int(self.headers.get("Content-Length", 0)))
                body = {"choices": [{"message": {"content": text}, "finish_reason": "length"}],
                        "usage": {"prompt_tokens": 5, "completion_tokens": 3}} if status == 200 else {"error": "down"}
                payload = json.dumps(body).encode()
                self.send_response(status)
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                self.wfile.write(payload)

            def log_message(self, *a):
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.mark.parametrize("text", ["I am sorry, I cannot help with that.", "", "\u00ff\ufffd" * 50 + "\n[Walk"])
def test_unparseable_answers_are_counted_and_logged_never_a_crash(tmp_path, text):
    server = Hostile(text)
    try:
        log = tmp_path / "unparsed.jsonl"
        out = json.loads(bench("--llm", f"openai:{server.url}", "--model", "m", "--log", str(log),
                               "--concurrency", "2"))
    finally:
        server.close()
    rates = out["parse_rate"]
    assert rates and all(r["parsed"] == 0 and r["rate"] == 0.0 for r in rates.values())
    logged = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    assert len(logged) == sum(r["answers"] for r in rates.values())
    assert all(entry["reason"] for entry in logged)
    assert out["server"]["truncated"] == out["server"]["http_requests"] > 0
    assert all(e["success"] is False for e in out["episodes"])


@pytest.mark.parametrize("status", [400, 500])
def test_a_failing_endpoint_is_an_error_never_a_result(tmp_path, status):
    """A model that did not answer measured nothing: one error line naming the failure, no figures, no files."""
    server = Hostile("", status=status)
    record, log = tmp_path / "r.jsonl", tmp_path / "log.jsonl"
    try:
        code, out, err = _run(["bench", "real", "--tasks", "1", "--json", "--llm", f"openai:{server.url}",
                               "--model", "m", "--record", str(record), "--log", str(log)])
    finally:
        server.close()
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, (code, out, err)
    assert err.startswith("lhref: error: bench real: the LLM failed") and f"HTTP {status}" in err
    assert not record.exists() and not log.exists()


def test_a_dead_server_and_a_wrong_recording_are_errors_never_results(tmp_path):
    import socket
    with socket.socket() as s:  # a port nobody listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    code, out, err = _run(["bench", "real", "--tasks", "1", "--llm", f"openai:http://127.0.0.1:{port}/v1",
                           "--model", "m", "--llm-timeout", "2"])
    assert code == 2 and out == "" and "the LLM failed" in err and len(err.strip().splitlines()) == 1
    wrong = tmp_path / "wrong.jsonl"
    wrong.write_text("", encoding="utf-8")
    code, out, err = _run(["bench", "real", "--tasks", "1", "--llm", f"replay:{wrong}"])
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err


def test_the_record_and_the_replayed_recording_may_not_be_one_file(tmp_path):
    recording = tmp_path / "r.jsonl"
    bench("--record", str(recording))
    before = recording.read_bytes()
    code, out, err = _run(["bench", "real", "--tasks", "1", "--llm", f"replay:{recording}", "--record",
                           str(recording)])
    assert code == 2 and "is the recording --llm replays" in err and recording.read_bytes() == before


def test_bad_arguments_are_one_line_errors():
    for args in (["--tasks", "0"], ["--concurrency", "0"], ["--llm", "openai:http://127.0.0.1:1/v1"]):
        status, _, err = _run(["bench", "real", *args])
        assert status == 2 and err.startswith("lhref: error:") and len(err.strip().splitlines()) == 1
