"""An OpenAI-compatible chat-completions client on the standard library (vLLM, llama.cpp server, Ollama, hosted APIs).

``OpenAICompatLLM("http://127.0.0.1:8000/v1", "Qwen3-8B")`` implements the `LLM`
protocol: it sends ``model``, ``messages``, ``n``, ``temperature`` and ``seed``;
a server that ignores ``n`` (returns one choice) is asked again once per missing
sample, with seeds ``seed + 1``, ``seed + 2``, ... The API key comes from an
environment variable and is sent only as the Authorization header: never
printed, logged or recorded. Images in a message (PNG data URLs) are sent as
``image_url`` parts so that a vision model can be the reporter.

Failures are `LLMError`s with one-line messages. HTTP 429 (honouring
Retry-After) and 5xx answers, timeouts and refused connections are retried a
bounded number of times with exponential backoff; anything else fails at once.
"""

from __future__ import annotations

import base64
import json
import os
import socket
import time
import urllib.error
import urllib.request
from collections.abc import Callable

from reference.llm import LLMError, LLMRequest, LLMResponse, Message

DEFAULT_TIMEOUT = 120.0
DEFAULT_RETRIES = 2
DEFAULT_BACKOFF = 0.5
MAX_RETRY_AFTER = 30.0


def png_data_url(png: bytes) -> str:
    """A PNG as a data URL for an image part of a message."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


class OpenAICompatLLM:
    def __init__(self, base_url: str, model: str, api_key_env: str = "OPENAI_API_KEY",
                 timeout: float = DEFAULT_TIMEOUT, retries: int = DEFAULT_RETRIES, backoff: float = DEFAULT_BACKOFF,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if not base_url.startswith(("http://", "https://")):
            raise LLMError(f"openai: the base URL must start with http:// or https://, got {base_url!r}")
        self.url = base_url.rstrip("/") + "/chat/completions"
        self.model, self.timeout, self.retries, self.backoff, self.sleep = model, timeout, retries, backoff, sleep
        self._api_key = os.environ.get(api_key_env, "")

    def complete(self, request: LLMRequest) -> LLMResponse:
        texts = self._choices(request, request.n, request.seed)
        if len(texts) == 1 and request.n > 1:  # the server ignored n: ask once per missing sample
            for i in range(1, request.n):
                texts += self._choices(request, 1, request.seed + i)
        if len(texts) != request.n:
            raise LLMError(f"openai: asked {self.url} for {request.n} choices, got {len(texts)}")
        return LLMResponse(tuple(texts))

    def _choices(self, request: LLMRequest, n: int, seed: int) -> list[str]:
        body = {"model": self.model, "messages": [_message(m) for m in request.messages], "n": n,
                "temperature": request.temperature, "seed": seed}
        data = self._post(json.dumps(body).encode("utf-8"))
        choices = data.get("choices") if isinstance(data, dict) else None
        if not isinstance(choices, list):
            raise LLMError(f"openai: the response from {self.url} has no 'choices' list")
        texts = []
        for i, choice in enumerate(choices):
            content = choice.get("message", {}).get("content") if isinstance(choice, dict) else None
            if not isinstance(content, str):
                raise LLMError(f"openai: choice {i} from {self.url} has no message content")
            texts.append(content)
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
                with urllib.request.urlopen(req, timeout=self.timeout) as response:
                    raw = response.read()
                    status = response.status
                break
            except urllib.error.HTTPError as exc:
                status, raw = exc.code, exc.read()
                retryable = status == 429 or status >= 500
                if not retryable or attempt >= self.retries:
                    raise LLMError(f"openai: HTTP {status} from {self.url}: {_error_text(raw)}") from None
                if status == 429:
                    wait = _retry_after(exc.headers.get("Retry-After"), wait)
            except urllib.error.URLError as exc:
                reason = exc.reason
                if isinstance(reason, ConnectionRefusedError) or "refused" in str(reason).lower():
                    problem = "connection refused"
                elif isinstance(reason, (socket.timeout, TimeoutError)):
                    problem = f"no answer within {self.timeout:g} s"
                else:
                    problem = str(reason)
                if attempt >= self.retries:
                    raise LLMError(f"openai: cannot reach {self.url}: {problem}") from None
            except (TimeoutError, socket.timeout):
                if attempt >= self.retries:
                    raise LLMError(f"openai: no answer from {self.url} within {self.timeout:g} s") from None
            except (ConnectionError, OSError) as exc:
                if attempt >= self.retries:
                    raise LLMError(f"openai: cannot reach {self.url}: {exc.strerror or exc}") from None
            attempt += 1
            self.sleep(wait)
        try:
            return json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            snippet = raw[:60].decode("utf-8", "replace")
            raise LLMError(f"openai: HTTP {status} from {self.url} is not JSON: {snippet!r}") from None


def _message(message: Message) -> dict:
    images = message.images
    if not images:
        return {"role": message.role, "content": message.content}
    parts = [{"type": "text", "text": message.content}]
    parts += [{"type": "image_url", "image_url": {"url": url}} for url in images]
    return {"role": message.role, "content": parts}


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
    except json.JSONDecodeError:
        pass
    text = " ".join(text.split())
    return text[:200] or "(empty body)"
