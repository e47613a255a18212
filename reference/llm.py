"""The LLM seam: what the algorithms ask of a language model, and nothing more.

A request is frozen, hashable and serialisable; its `key` (SHA-256 of its
canonical JSON) identifies it in recordings and caches. A response holds exactly
``n`` texts. Implementations live outside `reference/` (llm_stub/: the scripted
LLMs, record/replay, an OpenAI-compatible client); the algorithms see only the
`LLM` protocol, so a method can never learn which model answers, and a model
never learns which method asks.
"""

from __future__ import annotations

import hashlib
import json
import threading
from dataclasses import dataclass
from typing import Protocol


class LLMError(RuntimeError):
    """The model could not answer: a broken backend, a replay miss, a malformed response."""


@dataclass(frozen=True)
class Message:
    role: str  # "system" | "user" | "assistant"
    content: str
    images: tuple[str, ...] = ()  # PNG data URLs, for a vision model (DAHLIA's reporter)

    def to_json(self) -> dict:
        data = {"role": self.role, "content": self.content}
        if self.images:
            data["images"] = list(self.images)
        return data


@dataclass(frozen=True)
class LLMRequest:
    """One chat completion: ``messages``, ``n`` samples at ``temperature``, seeded by ``seed``.

    ``purpose`` tags the call site ("plan", "alternatives", "propose_actions",
    "future", ...) for accounting and for naming a request in errors; it is part
    of the request, as a real API's metadata would be.
    """

    messages: tuple[Message, ...]
    purpose: str
    n: int = 1
    temperature: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        if self.n < 1:
            raise ValueError(f"LLMRequest: n must be at least 1, got {self.n}")
        if isinstance(self.temperature, int) and not isinstance(self.temperature, bool):
            # a request is matched by value (README "Transcripts"): temperature 1 is the request of temperature 1.0
            object.__setattr__(self, "temperature", float(self.temperature))

    def to_json(self) -> dict:
        return {"messages": [m.to_json() for m in self.messages],
                "purpose": self.purpose, "n": self.n, "temperature": self.temperature, "seed": self.seed}

    @staticmethod
    def from_json(data: dict) -> LLMRequest:
        return LLMRequest(tuple(Message(m["role"], m["content"], tuple(m.get("images", ()))) for m in data["messages"]),
                          data["purpose"],
                          int(data["n"]), float(data["temperature"]), int(data["seed"]))

    def key(self) -> str:
        """SHA-256 (hex) of the canonical JSON of `to_json`."""
        text = json.dumps(self.to_json(), sort_keys=True, separators=(",", ":"), ensure_ascii=False)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def prompt_chars(self) -> int:
        return sum(len(m.content) for m in self.messages)


@dataclass(frozen=True)
class LLMResponse:
    texts: tuple[str, ...]


class LLM(Protocol):
    def complete(self, request: LLMRequest) -> LLMResponse: ...


def chat(system: str, user: str) -> tuple[Message, ...]:
    return (Message("system", system), Message("user", user))


class MeteredLLM:
    """Wraps any LLM: checks that it returned exactly n texts and counts calls and prompt characters
    (under a lock: several requests may be in flight on threads)."""

    def __init__(self, inner: LLM) -> None:
        self.inner = inner
        self._lock = threading.Lock()
        self.calls = 0
        self.prompt_chars = 0
        self.calls_by_purpose: dict[str, int] = {}

    def complete(self, request: LLMRequest) -> LLMResponse:
        response = self.inner.complete(request)
        if not isinstance(response, LLMResponse) or len(response.texts) != request.n:
            got = len(response.texts) if isinstance(response, LLMResponse) else type(response).__name__
            raise LLMError(f"{request.purpose} request {request.key()[:12]}: asked for {request.n} texts, got {got}")
        if not all(isinstance(t, str) for t in response.texts):
            raise LLMError(f"{request.purpose} request {request.key()[:12]}: a response text is not a string")
        with self._lock:
            self.calls += 1
            self.prompt_chars += request.prompt_chars()
            self.calls_by_purpose[request.purpose] = self.calls_by_purpose.get(request.purpose, 0) + 1
        return response
