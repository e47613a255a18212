"""Transcripts for the DAHLIA vectors: record a real run, replay it without our world or our LLM.

A world transcript is what the loop saw: the object-name lists and camera views in
call order, and every API call with its result or error. An LLM transcript is each
request's purpose and SHA-256 with the response text. Replaying answers the i-th
call with the i-th entry and checks that it is the same call.
"""

from __future__ import annotations

import hashlib
import json

from reference.llm import LLMError, LLMResponse


class ReplayMismatch(ValueError):
    """The plan made a different API call than the transcript recorded."""


def _plain(value):
    return json.loads(json.dumps(value))


def error_class(name: str) -> type[Exception]:
    """An exception type with the recorded name, so sandbox errors keep the API's type name."""
    return type(name, (ValueError,), {})


class RecordingAPI:
    def __init__(self, callables: dict) -> None:
        self.inner, self.transcript = callables, []

    def callables(self) -> dict:
        return {name: self._wrap(name, fn) for name, fn in self.inner.items()}

    def _wrap(self, name, fn):
        def call(*args, **kwargs):
            entry = {"call": name, "args": _plain(list(args)), "kwargs": _plain(kwargs)}
            self.transcript.append(entry)
            try:
                result = fn(*args, **kwargs)
            except Exception as exc:  # recorded, then re-raised for the sandbox as the API raised it
                entry["error"] = {"type": type(exc).__name__, "message": str(exc)}
                raise
            entry["result"] = _plain(result)
            return result
        call.__doc__ = fn.__doc__
        return call


class ReplayAPI:
    def __init__(self, names: list[str], docs: dict[str, str], transcript: list[dict]) -> None:
        self.names, self.docs, self.transcript, self.position = names, docs, transcript, 0
        self.types = {e["error"]["type"]: error_class(e["error"]["type"]) for e in transcript if "error" in e}

    def callables(self) -> dict:
        return {name: self._replay(name) for name in self.names}

    def error_types(self) -> tuple[type[Exception], ...]:
        return (ReplayMismatch, *self.types.values())

    def _replay(self, name):
        def call(*args, **kwargs):
            if self.position >= len(self.transcript):
                raise ReplayMismatch(f"{name}: the transcript has no more calls")
            entry = self.transcript[self.position]
            if (entry["call"], entry["args"], entry["kwargs"]) != (name, _plain(list(args)), _plain(kwargs)):
                raise ReplayMismatch(f"{name}: the transcript recorded {entry['call']} with other arguments")
            self.position += 1
            if "error" in entry:
                raise self.types[entry["error"]["type"]](entry["error"]["message"])
            return entry["result"]
        call.__doc__ = self.docs.get(name, "")
        return call


def request_digest(request) -> str:
    return hashlib.sha256("\n".join(m.content for m in request.messages).encode("utf-8")).hexdigest()


class RecordingLLM:
    def __init__(self, inner) -> None:
        self.inner, self.transcript = inner, []

    def complete(self, request):
        response = self.inner.complete(request)
        self.transcript.append({"purpose": request.purpose, "sha256": request_digest(request),
                                "response": response.texts[0]})
        return response


class ReplayLLM:
    """Answers the i-th request with the i-th recorded response; records each request's digest."""

    def __init__(self, transcript: list[dict]) -> None:
        self.transcript, self.position, self.digests = transcript, 0, []

    def complete(self, request):
        self.digests.append({"purpose": request.purpose, "sha256": request_digest(request)})
        if self.position >= len(self.transcript):
            raise LLMError(f"replay: no recorded response for request {self.position + 1} ({request.purpose})")
        entry = self.transcript[self.position]
        self.position += 1
        if entry["purpose"] != request.purpose:
            raise LLMError(f"replay: request {self.position} is {request.purpose!r}, recorded {entry['purpose']!r}")
        return LLMResponse((entry["response"],) * request.n)


class RecordingWorld:
    def __init__(self, inner) -> None:
        self.inner, self.names, self.views, self.snapshots = inner, [], [], []

    @property
    def instruction(self) -> str:
        return self.inner.instruction

    def object_names(self):
        self.names.append(list(self.inner.object_names()))
        return self.names[-1]

    def observe(self):
        self.views.append(_plain(self.inner.observe()))
        return self.views[-1]

    def images(self):
        self.snapshots.append(list(self.inner.images()))
        return tuple(self.snapshots[-1])


class ReplayWorld:
    def __init__(self, instruction: str, names: list[list[str]], views: list[dict],
                 snapshots: list[list[str]] = ()) -> None:
        self._instruction, self.names, self.views = instruction, list(names), list(views)
        self.snapshots = [list(s) for s in snapshots]

    @property
    def instruction(self) -> str:
        return self._instruction

    def object_names(self):
        return self.names.pop(0) if self.names else []

    def observe(self):
        return self.views.pop(0) if self.views else {"objects": []}

    def images(self):
        return tuple(self.snapshots.pop(0)) if self.snapshots else ()
