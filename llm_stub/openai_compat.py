"""An OpenAI-compatible chat-completions client on the standard library (vLLM, llama.cpp server, Ollama, hosted APIs).

``OpenAICompatLLM("http://127.0.0.1:8000/v1", "Qwen3-8B")`` implements the `LLM`
protocol: it sends ``model``, ``messages``, ``n``, ``temperature``, ``seed``, and
the ``max_tokens`` and ``stop`` of the request's purpose (`LIMITS`: a plan, an
action line, a future, a code plan, a report each get their own cap, so that a
model that never stops cannot fill its context). A server that returns fewer
choices than ``n`` (llama.cpp's returns one) is asked again for the missing ones,
one call each, with seeds ``seed + k`` where ``k`` is the number of choices
already in hand, so the emulated samples are as reproducible as the server's
seeding; a server that refuses ``n > 1`` with HTTP 400 (llama.cpp allows at
most its slot count) is asked the same way, one sample per call, from then on. The API key comes from an environment variable and is sent only as the
Authorization header: never printed, logged or recorded. Images in a message
(PNG data URLs) are sent as ``image_url`` parts so that a vision model can be
the reporter.

Failures are `LLMError`s with one-line messages naming the purpose, the server
and the cause: a refused connection, an HTTP error status, an answer that is not
HTTP (a bad status line, a cut body, bad chunking, an oversized header) or not
JSON. ``timeout`` bounds each try from the request to the answer's last byte,
however slowly the server sends it. HTTP 429 (honouring Retry-After) and 5xx
answers, timeouts, broken answers and refused connections are retried a bounded
number of times with exponential backoff; anything else fails at once. The client is thread-safe, so several
requests can be in flight at once (`stats` counts them under a lock).
"""

from __future__ import annotations

import base64
import http.client
import json
import os
import signal
import socket
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Callable

from reference.llm import LLMError, LLMRequest, LLMResponse, Message

DEFAULT_TIMEOUT = 120.0
DEFAULT_RETRIES = 2
DEFAULT_BACKOFF = 0.5
MAX_RETRY_AFTER = 30.0
MAX_ANSWER_BYTES = 64 * 1024 * 1024  # one chat completion is kilobytes; a runaway server is refused

# purpose -> (max_tokens, stop sequences). A cap is a few times what a valid answer needs: a plan of
# up to ten subtask lines, one script line for an action, a short continuation for a future, one
# Python literal for the DAHLIA parsers, a function or a code plan of a few dozen lines.
LIMITS: dict[str, tuple[int, tuple[str, ...]]] = {
    "plan": (200, ()),
    "alternatives": (300, ()),
    "propose_actions": (40, ("\n\n",)),
    "future": (160, ()),
    "cot_plan": (400, ()),
    "program": (400, ()),
    "program_replan": (400, ()),
    "code_plan": (512, ()),
    "report": (256, ()),
    "parse_obj_name": (64, ("\n\n",)),
    "parse_position": (64, ("\n\n",)),
    "parse_completion": (128, ()),
    "parse_function": (400, ()),
    "goal_conditions": (256, ()),
    "object_locations": (256, ()),
}
DEFAULT_LIMIT = (256, ())  # a purpose not in the table


def png_data_url(png: bytes) -> str:
    """A PNG as a data URL for an image part of a message."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


class OpenAICompatLLM:
    def __init__(self, base_url: str, model: str, api_key_env: str = "OPENAI_API_KEY",
                 timeout: float = DEFAULT_TIMEOUT, retries: int = DEFAULT_RETRIES, backoff: float = DEFAULT_BACKOFF,
                 sleep: Callable[[float], None] = time.sleep,
                 limits: dict[str, tuple[int, tuple[str, ...]]] | None = None,
                 send_images: bool = True) -> None:
        if not base_url.startswith(("http://", "https://")):
            raise LLMError(f"openai: the base URL must start with http:// or https://, got {base_url!r}")
        if not timeout > 0:
            raise LLMError(f"openai: the request timeout must be positive, got {timeout!r}")
        self.url = base_url.rstrip("/") + "/chat/completions"
        self.model, self.timeout, self.retries, self.backoff, self.sleep = model, timeout, retries, backoff, sleep
        self.limits = {**LIMITS, **(limits or {})}
        self.send_images = send_images  # False for a text-only model: a request's images are left out of the HTTP body
        self._api_key = os.environ.get(api_key_env, "")
        if any(not (32 <= ord(c) <= 126 or 160 <= ord(c) <= 255) for c in self._api_key):
            raise LLMError(f"openai: the API key in ${api_key_env} holds a character an HTTP header cannot carry "
                           "(a newline, a control character or a letter beyond Latin-1); it was not sent")
        self._lock = threading.Lock()
        self._one_per_call = False  # set once the server has refused n > 1
        self.stats = CallStats()

    def complete(self, request: LLMRequest) -> LLMResponse:
        start = time.monotonic()
        texts = None
        if request.n > 1 and not self._one_per_call:
            try:
                texts = self._choices(request, request.n, request.seed)
            except HTTPStatusError as exc:  # llama.cpp refuses n above its slot count with HTTP 400
                if exc.status != 400:
                    raise
        if texts is None:
            texts = self._choices(request, 1, request.seed)
            if request.n > 1:
                self._one_per_call = True  # n=1 worked where n>1 did not: ask one sample per call from now on
        while len(texts) < request.n:  # the server returned fewer choices: ask for each missing one
            more = self._choices(request, 1, request.seed + len(texts))
            if not more:
                raise LLMError(f"openai: {request.purpose} request to {self.url}: the server returned no choice")
            texts += more
        if len(texts) != request.n:
            raise LLMError(f"openai: {request.purpose} request to {self.url}: asked for {request.n} choices, "
                           f"got {len(texts)}")
        with self._lock:
            self.stats.latencies.append(time.monotonic() - start)
        return LLMResponse(tuple(texts))

    def _choices(self, request: LLMRequest, n: int, seed: int) -> list[str]:
        max_tokens, stop = self.limits.get(request.purpose, DEFAULT_LIMIT)
        body = {"model": self.model, "messages": [_message(m, self.send_images) for m in request.messages], "n": n,
                "temperature": request.temperature, "seed": seed, "max_tokens": max_tokens}
        if stop:
            body["stop"] = list(stop)
        try:
            data = self._post(json.dumps(body).encode("utf-8"))
        except LLMError as exc:
            exc.args = (f"openai: {request.purpose} request: {str(exc).removeprefix('openai: ')}",)
            raise exc from None
        choices = data.get("choices") if isinstance(data, dict) else None
        if not isinstance(choices, list):
            raise LLMError(f"openai: the response from {self.url} has no 'choices' list")
        texts, truncated = [], 0
        for i, choice in enumerate(choices):
            message = choice.get("message") if isinstance(choice, dict) else None
            content = message.get("content") if isinstance(message, dict) else None
            if not isinstance(content, str):
                raise LLMError(f"openai: choice {i} from {self.url} has no message content")
            texts.append(content)
            truncated += choice.get("finish_reason") == "length"
        usage = data.get("usage") if isinstance(data.get("usage"), dict) else {}
        with self._lock:
            self.stats.http_requests += 1
            self.stats.truncated += truncated
            self.stats.prompt_tokens += _count(usage.get("prompt_tokens"))
            self.stats.completion_tokens += _count(usage.get("completion_tokens"))
        return texts

    def _post(self, payload: bytes) -> object:
        headers = {"Content-Type": "application/json"}
        if self._api_key:
            headers["Authorization"] = "Bearer " + self._api_key
        attempt = 0
        while True:
            wait = self.backoff * (2 ** attempt)
            try:
                req = urllib.request.Request(self.url, data=payload, headers=headers, method="POST")
                status, raw = self._exchange(req)
                break
            except urllib.error.HTTPError as exc:
                status, raw = exc.code, getattr(exc, "body", b"")
                retryable = status == 429 or status >= 500
                if not retryable or attempt >= self.retries:
                    raise HTTPStatusError(status, f"openai: HTTP {status} from {self.url}: {_error_text(raw)}"
                                          + _text_only_hint(raw)) \
                        from None
                if status == 429:
                    wait = _retry_after(exc.headers.get("Retry-After"), wait)
            except urllib.error.URLError as exc:
                reason = exc.reason
                if isinstance(reason, ConnectionRefusedError) or "refused" in str(reason).lower():
                    problem = "connection refused"
                elif isinstance(reason, (socket.timeout, TimeoutError)):
                    problem = f"no answer within {self.timeout:g} s (see --llm-timeout)"
                else:
                    problem = " ".join(str(reason).split())
                if attempt >= self.retries:
                    raise LLMError(f"openai: cannot reach {self.url}: {problem}") from None
            except (TimeoutError, socket.timeout):
                if attempt >= self.retries:
                    raise LLMError(f"openai: no answer from {self.url} within {self.timeout:g} s "
                                   "(see --llm-timeout)") from None
            except (http.client.HTTPException, ValueError) as exc:  # not HTTP: a bad status line, chunk, header
                if attempt >= self.retries:
                    raise LLMError(f"openai: the answer of {self.url} is not valid HTTP: "
                                   f"{_protocol_problem(exc)}") from None
            except (ConnectionError, OSError) as exc:
                if attempt >= self.retries:
                    raise LLMError(f"openai: cannot reach {self.url}: {exc.strerror or exc}") from None
            attempt += 1
            self.sleep(wait)
        try:
            return json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, ValueError):  # ValueError: not JSON, or an integer beyond Python's 4,300 digits
            snippet = raw[:60].decode("utf-8", "replace")
            raise LLMError(f"openai: HTTP {status} from {self.url} is not JSON: {snippet!r}") from None

    def _exchange(self, req) -> tuple[int, bytes]:
        """One HTTP request and its whole answer within ``timeout`` seconds, however slowly the server sends it.

        The socket's own timeout bounds each read; a server that drips a byte at a time would pass every
        read, so the exchange runs on a daemon thread and is abandoned at the deadline (the thread ends
        at its next read timeout)."""
        done: dict = {}

        def run() -> None:
            # Ctrl-C and SIGTERM go to the caller's thread, not to this one asleep in a read (the kernel
            # hands a process's signal to any thread that does not block it).
            signal.pthread_sigmask(signal.SIG_BLOCK, (signal.SIGINT, signal.SIGTERM))
            try:
                with urllib.request.urlopen(req, timeout=self.timeout) as response:
                    done["answer"] = (response.status, _bounded_read(response))
            except urllib.error.HTTPError as exc:  # its body (the server's reason) is read here, in time too
                try:
                    exc.body = exc.read(64 * 1024)
                except Exception:  # noqa: BLE001 - an unreadable error body leaves the status alone
                    exc.body = b""
                done["error"] = exc
            except BaseException as exc:  # noqa: BLE001 - raised again in the caller's thread
                done["error"] = exc

        worker = threading.Thread(target=run, daemon=True)
        worker.start()
        deadline = time.monotonic() + self.timeout
        while worker.is_alive() and time.monotonic() < deadline:
            worker.join(min(0.25, max(0.0, deadline - time.monotonic())))  # in slices: Ctrl-C is answered within one
        if worker.is_alive():
            raise TimeoutError
        if "error" in done:
            raise done["error"]
        return done["answer"]


def _bounded_read(response) -> bytes:
    """The whole body, at most `MAX_ANSWER_BYTES`; a body cut short of its Content-Length is IncompleteRead."""
    raw = response.read(MAX_ANSWER_BYTES + 1)
    if len(raw) > MAX_ANSWER_BYTES:
        raise ValueError(f"an answer larger than {MAX_ANSWER_BYTES} bytes")
    missing = getattr(response, "length", None)
    if missing:  # a read of a given size stops quietly at the end of the connection
        raise http.client.IncompleteRead(raw[-40:], missing)
    return raw


def _protocol_problem(exc: Exception) -> str:
    """What was wrong with the server's HTTP, on one short line (never the raw bytes it sent)."""
    text = " ".join(str(exc).split())[:120]
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


class HTTPStatusError(LLMError):
    """The server answered with an HTTP error status (after any retries)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


class CallStats:
    """What the server reported: HTTP requests, tokens, answers cut at max_tokens; seconds per LLM call."""

    def __init__(self) -> None:
        self.http_requests = self.prompt_tokens = self.completion_tokens = self.truncated = 0
        self.latencies: list[float] = []

    def as_dict(self) -> dict:
        return {"http_requests": self.http_requests, "prompt_tokens": self.prompt_tokens,
                "completion_tokens": self.completion_tokens, "truncated": self.truncated,
                "latency_s": latency_summary(self.latencies)}


def latency_summary(latencies: list[float]) -> dict:
    """Median and 95th percentile (nearest rank) of the per-call latencies, in seconds."""
    if not latencies:
        return {"median": None, "p95": None}
    ordered = sorted(latencies)
    p95 = ordered[min(len(ordered) - 1, max(0, -(-95 * len(ordered) // 100) - 1))]
    middle = len(ordered) // 2
    median = ordered[middle] if len(ordered) % 2 else (ordered[middle - 1] + ordered[middle]) / 2
    return {"median": round(median, 4), "p95": round(p95, 4)}


def _count(value) -> int:
    return value if isinstance(value, int) and not isinstance(value, bool) and value >= 0 else 0


def _message(message: Message, send_images: bool = True) -> dict:
    images = message.images if send_images else ()
    if not images:
        return {"role": message.role, "content": message.content}
    parts = [{"type": "text", "text": message.content}]
    parts += [{"type": "image_url", "image_url": {"url": url}} for url in images]
    return {"role": message.role, "content": parts}


def _text_only_hint(raw: bytes) -> str:
    """llama.cpp's answer to images sent to a model without a vision projector: say how to run it text-only."""
    return (" (the model reads text only: run with --llm-text-only)"
            if b"image input is not supported" in raw else "")


def _retry_after(header: str | None, default: float) -> float:
    try:
        return min(MAX_RETRY_AFTER, max(0.0, float(header)))
    except (TypeError, ValueError):
        return default


def _error_text(raw: bytes) -> str:
    """The server's own error message when it sent one, else the start of the body, on one line."""
    text = raw.decode("utf-8", "replace")
    try:
        data = json.loads(text)
        error = data.get("error") if isinstance(data, dict) else None
        if isinstance(error, dict) and isinstance(error.get("message"), str):
            text = error["message"]
        elif isinstance(error, str):
            text = error
    except ValueError:  # not JSON (or an integer beyond Python's digit limit): the body's start is shown
        pass
    text = " ".join(text.split())
    return text[:200] or "(empty body)"
