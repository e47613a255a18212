"""The OpenAI-compatible client against a fake server on 127.0.0.1 started inside the test run (no network)."""

import json
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from llm_stub.openai_compat import LIMITS, OpenAICompatLLM, latency_summary, png_data_url
from reference.llm import LLMError, LLMRequest, Message, chat


class FakeServer:
    """Answers POST /v1/chat/completions from a script of (status, headers, body) replies; records requests."""

    def __init__(self):
        self.replies, self.requests, self.headers = [], [], []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                length = int(self.headers.get("Content-Length", 0))
                server.requests.append(json.loads(self.rfile.read(length)))
                server.headers.append(dict(self.headers))
                status, headers, body = server.replies.pop(0) if server.replies else (200, {}, server.echo())
                if status == "sleep":
                    time.sleep(headers)
                    status, headers, body = 200, {}, server.echo()
                payload = body if isinstance(body, bytes) else json.dumps(body).encode()
                self.send_response(status)
                for key, value in headers.items():
                    self.send_header(key, value)
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                self.wfile.write(payload)

            def log_message(self, *args):
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    def echo(self):
        last = self.requests[-1]
        return {"choices": [{"message": {"content": f"answer {i} seed {last['seed']}"}} for i in range(last["n"])]}

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def server():
    s = FakeServer()
    yield s
    s.close()


def request(n=1):
    return LLMRequest(chat("sys", "Goal: test"), "plan", n=n, temperature=0.7, seed=5)


def client(url, **kw):
    return OpenAICompatLLM(url, "test-model", sleep=lambda s: None, **kw)


def test_a_plain_call_sends_model_messages_n_temperature_seed(server, monkeypatch):
    monkeypatch.setenv("LHREF_TEST_KEY", "sk-secret")
    llm = OpenAICompatLLM(server.url, "test-model", api_key_env="LHREF_TEST_KEY")
    assert llm.complete(request(n=2)).texts == ("answer 0 seed 5", "answer 1 seed 5")
    sent = server.requests[0]
    assert sent == {"model": "test-model", "messages": [{"role": "system", "content": "sys"},
                                                        {"role": "user", "content": "Goal: test"}],
                    "n": 2, "temperature": 0.7, "seed": 5, "max_tokens": LIMITS["plan"][0]}
    assert server.headers[0]["Authorization"] == "Bearer sk-secret"
    assert "sk-secret" not in repr(llm.__dict__.get("url")) and "sk-secret" not in json.dumps(sent)


def test_a_server_that_ignores_n_is_asked_once_per_sample(server):
    server.replies = [(200, {}, {"choices": [{"message": {"content": "only"}}]})]
    texts = client(server.url).complete(request(n=3)).texts
    assert texts == ("only", "answer 0 seed 6", "answer 0 seed 7")
    assert [r["n"] for r in server.requests] == [3, 1, 1]


def test_429_is_retried_honouring_retry_after(server):
    waits = []
    server.replies = [(429, {"Retry-After": "2"}, {"error": {"message": "slow down"}})]
    llm = OpenAICompatLLM(server.url, "m", sleep=waits.append)
    assert llm.complete(request()).texts == ("answer 0 seed 5",)
    assert waits == [2.0]


def test_5xx_is_retried_then_reported(server):
    server.replies = [(503, {}, {"error": {"message": "overloaded"}})] * 3
    with pytest.raises(LLMError, match=r"HTTP 503 from .*: overloaded$"):
        client(server.url).complete(request())
    assert len(server.requests) == 3  # the first try and two retries


def test_an_http_error_reports_the_servers_message_at_once(server):
    server.replies = [(401, {}, {"error": {"message": "invalid api key"}})]
    with pytest.raises(LLMError, match="HTTP 401 from .*: invalid api key"):
        client(server.url).complete(request())
    assert len(server.requests) == 1


def test_a_non_json_body_is_a_clear_error(server):
    server.replies = [(200, {}, b"<html>oops</html>")]
    with pytest.raises(LLMError, match="is not JSON: '<html>oops</html>'"):
        client(server.url).complete(request())


def test_missing_choices_is_a_clear_error(server):
    server.replies = [(200, {}, {"id": "x"})]
    with pytest.raises(LLMError, match="has no 'choices' list"):
        client(server.url).complete(request())


def test_fewer_choices_than_asked_are_completed_one_call_each(server):
    server.replies = [(200, {}, {"choices": [{"message": {"content": "a"}}, {"message": {"content": "b"}}]})]
    assert client(server.url).complete(request(n=3)).texts == ("a", "b", "answer 0 seed 7")
    assert [(r["n"], r["seed"]) for r in server.requests] == [(3, 5), (1, 7)]


def test_more_choices_than_asked_is_a_clear_error(server):
    server.replies = [(200, {}, {"choices": [{"message": {"content": "a"}}, {"message": {"content": "b"}}]})]
    with pytest.raises(LLMError, match="plan request to .*: asked for 1 choices, got 2"):
        client(server.url).complete(request(n=1))


def test_a_server_returning_no_choice_is_a_clear_error_not_a_loop(server):
    server.replies = [(200, {}, {"choices": []})] * 2
    with pytest.raises(LLMError, match="the server returned no choice"):
        client(server.url).complete(request(n=2))


def test_each_purpose_sends_its_own_cap_and_stop_sequences(server):
    llm = client(server.url, limits={"report": (7, ("END",))})
    for purpose in ("plan", "propose_actions", "future", "code_plan", "report", "something_new"):
        llm.complete(LLMRequest(chat("s", "u"), purpose))
    sent = {p: (r["max_tokens"], r.get("stop")) for p, r in
            zip(("plan", "propose_actions", "future", "code_plan", "report", "something_new"), server.requests)}
    assert sent["propose_actions"] == (LIMITS["propose_actions"][0], ["\n\n"])
    assert sent["report"] == (7, ["END"])  # overridden
    assert sent["something_new"] == (256, None)  # the default cap, no stop sequence
    assert sent["future"][0] < sent["plan"][0] < sent["code_plan"][0]


def test_usage_and_truncation_are_counted(server):
    server.replies = [(200, {}, {"choices": [{"message": {"content": "x"}, "finish_reason": "length"}],
                                 "usage": {"prompt_tokens": 11, "completion_tokens": 40}})]
    llm = client(server.url)
    llm.complete(request())
    stats = llm.stats.as_dict()
    assert (stats["http_requests"], stats["prompt_tokens"], stats["completion_tokens"], stats["truncated"]) == \
        (1, 11, 40, 1)
    assert stats["latency_s"]["median"] is not None


def test_latency_summary_is_the_median_and_nearest_rank_p95():
    assert latency_summary([]) == {"median": None, "p95": None}
    assert latency_summary([3.0, 1.0, 2.0, 4.0]) == {"median": 2.5, "p95": 4.0}
    assert latency_summary([float(i) for i in range(1, 101)])["p95"] == 95.0


def test_a_timeout_names_the_purpose_the_server_and_the_option(server):
    server.replies = [("sleep", 1.0, None)]
    with pytest.raises(LLMError, match=r"openai: plan request: no answer from http://127.0.0.1:\d+/v1/chat/completions "
                                       r"within 0.2 s \(see --llm-timeout\)|openai: plan request: cannot reach .* "
                                       r"no answer within 0.2 s \(see --llm-timeout\)"):
        client(server.url, timeout=0.2, retries=0).complete(request())


def test_a_non_positive_timeout_is_refused():
    with pytest.raises(LLMError, match="timeout must be positive"):
        OpenAICompatLLM("http://127.0.0.1:1/v1", "m", timeout=0)


def test_a_timeout_is_a_clear_error(server):
    server.replies = [("sleep", 1.0, None)]
    with pytest.raises(LLMError, match="within 0.2 s"):
        client(server.url, timeout=0.2, retries=0).complete(request())


def test_a_refused_connection_gives_up_within_a_few_seconds():
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()  # nothing listens there now
    start = time.monotonic()
    with pytest.raises(LLMError, match="connection refused"):
        OpenAICompatLLM(f"http://127.0.0.1:{port}/v1", "m").complete(request())
    assert time.monotonic() - start < 5


def test_images_are_sent_as_image_url_parts(server):
    url = png_data_url(b"\x89PNG fake")
    req = LLMRequest((Message("user", "What changed?", (url,)),), "report")
    client(server.url).complete(req)
    assert server.requests[0]["messages"][0]["content"] == [
        {"type": "text", "text": "What changed?"}, {"type": "image_url", "image_url": {"url": url}}]


def test_a_text_only_client_leaves_the_images_out_and_a_refusal_says_how_to_run_text_only(server):
    url = png_data_url(b"\x89PNG fake")
    req = LLMRequest((Message("user", "What changed?", (url,)),), "report")
    client(server.url, send_images=False).complete(req)
    assert server.requests[0]["messages"][0]["content"] == "What changed?"  # text alone, as to any text model
    server.replies.append((500, {}, {"error": {"message": "image input is not supported - hint: provide the mmproj"}}))
    with pytest.raises(LLMError, match="report request: HTTP 500 .* run with --llm-text-only"):
        client(server.url, retries=0).complete(req)


def test_llm_text_only_is_refused_without_an_openai_backend():
    from reference.harness.llms import make_llm

    with pytest.raises(LLMError, match="--llm-text-only applies only to --llm openai"):
        make_llm("scripted", None, None, lambda: None, text_only=True)


def test_a_bad_base_url_is_refused():
    with pytest.raises(LLMError, match="must start with http"):
        OpenAICompatLLM("localhost:8000", "m")


def test_a_server_that_refuses_n_above_its_slots_is_asked_one_sample_per_call_from_then_on(server):
    refusal = (400, {}, {"error": {"message": "Field 'n': Value must be between 1 <= value <= 2, but got 3"}})
    server.replies = [refusal]
    llm = client(server.url)
    assert llm.complete(request(n=3)).texts == ("answer 0 seed 5", "answer 0 seed 6", "answer 0 seed 7")
    assert [(r["n"], r["seed"]) for r in server.requests] == [(3, 5), (1, 5), (1, 6), (1, 7)]
    llm.complete(request(n=2))
    assert [r["n"] for r in server.requests[4:]] == [1, 1]  # no second refusal


def test_a_400_that_n_one_does_not_cure_is_reported(server):
    bad = (400, {}, {"error": {"message": "the prompt is longer than the context"}})
    server.replies = [bad, bad]
    with pytest.raises(LLMError, match="propose_actions request: HTTP 400 from .*: the prompt is longer than the context"):
        client(server.url).complete(LLMRequest(chat("s", "u"), "propose_actions", n=3))


@pytest.mark.parametrize("choice", [{"message": "text"}, {"message": None}, "text", {"message": {"content": 7}}])
def test_a_malformed_choice_is_a_clear_error(server, choice):
    server.replies = [(200, {}, {"choices": [choice]})]
    with pytest.raises(LLMError, match="choice 0 from .* has no message content"):
        client(server.url).complete(request())
