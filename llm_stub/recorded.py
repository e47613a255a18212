"""Record and replay LLM calls as JSON Lines, so any run can be reproduced offline byte for byte.

One line per call:

    {"key": <sha256 of the canonical request>, "request": {"messages", "n", "temperature", "seed", "purpose"},
     "response": {"texts": [...]}}

`RecordingLLM` wraps any LLM and appends a line per call (flushed at once, so a
crash loses nothing already answered). `ReplayLLM` answers from a recording: the
i-th identical request gets the i-th recorded answer, and the last answer
repeats once they run out; a request never recorded is an `LLMError` naming its
purpose, its key and the nearest recorded request.
"""

from __future__ import annotations

import difflib
import json
import threading
from collections.abc import Iterable
from pathlib import Path

from reference.llm import LLM, LLMError, LLMRequest, LLMResponse

MAX_RECORDING_BYTES = 256 * 1024 * 1024  # a recording is read whole; a device or runaway file is refused


def record_line(request: LLMRequest, response: LLMResponse) -> str:
    return json.dumps({"key": request.key(), "request": request.to_json(), "response": {"texts": list(response.texts)}},
                      sort_keys=True, ensure_ascii=False, separators=(",", ":"))


def parse_records(lines: Iterable[str], source: str) -> list[tuple[LLMRequest, LLMResponse]]:
    """Parse a recording; a malformed line is an LLMError naming the source and line number."""
    records = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
            request = LLMRequest.from_json(data["request"])
            texts = data["response"]["texts"]
            if not isinstance(texts, list) or not all(isinstance(t, str) for t in texts) or len(texts) != request.n:
                raise ValueError(f"response.texts must be {request.n} strings")
            if data.get("key") != request.key():
                raise ValueError("key does not match the request (edited by hand?)")
        except (ValueError, KeyError, TypeError, AttributeError, RecursionError) as exc:
            reason = (f"missing field {exc}" if isinstance(exc, KeyError) else
                      "nested too deeply" if isinstance(exc, RecursionError) else str(exc))
            raise LLMError(f"{source} line {number}: not a recording line: {reason}") from None
        records.append((request, LLMResponse(tuple(texts))))
    return records


def load_records(path: Path) -> list[tuple[LLMRequest, LLMResponse]]:
    path = Path(path)
    try:
        with path.open("rb") as handle:
            data = handle.read(MAX_RECORDING_BYTES + 1)
    except OSError as exc:
        raise LLMError(f"cannot read recording {path}: {exc.strerror or exc}") from None
    if len(data) > MAX_RECORDING_BYTES:
        raise LLMError(f"recording {path} is larger than {MAX_RECORDING_BYTES} bytes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise LLMError(f"{path} line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})") from None
    return parse_records(text.splitlines(), str(path))


class RecordingLLM:
    """Passes every request to ``inner`` and appends the call to ``path`` (one whole line per call, under a
    lock, so that requests in flight on several threads never interleave their lines)."""

    def __init__(self, inner: LLM, path: Path) -> None:
        self.inner = inner
        self.path = Path(path)
        self._lock = threading.Lock()

    def complete(self, request: LLMRequest) -> LLMResponse:
        response = self.inner.complete(request)
        line = record_line(request, response) + "\n"
        with self._lock, self.path.open("a", encoding="utf-8", newline="\n") as out:
            out.write(line)
        return response


class ReplayLLM:
    """Answers from recorded calls only."""

    def __init__(self, records: list[tuple[LLMRequest, LLMResponse]], source: str = "recording") -> None:
        self.source = source
        self.records = records
        self.answers: dict[str, list[LLMResponse]] = {}
        for request, response in records:
            self.answers.setdefault(request.key(), []).append(response)
        self.served: dict[str, int] = {}
        self._lock = threading.Lock()

    @classmethod
    def from_file(cls, path: Path) -> ReplayLLM:
        return cls(load_records(path), str(path))

    def complete(self, request: LLMRequest) -> LLMResponse:
        key = request.key()
        answers = self.answers.get(key)
        if not answers:
            raise LLMError(self._miss_message(request, key))
        with self._lock:
            i = self.served.get(key, 0)
            self.served[key] = i + 1
        return answers[min(i, len(answers) - 1)]

    def _miss_message(self, request: LLMRequest, key: str) -> str:
        text = _flat(request)
        best, best_ratio = None, -1.0
        for number, (recorded, _) in enumerate(self.records, start=1):
            ratio = difflib.SequenceMatcher(None, text[:4000], _flat(recorded)[:4000], autojunk=False).quick_ratio()
            ratio += 1.0 if recorded.purpose == request.purpose else 0.0
            if ratio > best_ratio:
                best, best_ratio = (number, recorded), ratio
        message = f"replay miss: no recorded response for a {request.purpose!r} request (key {key[:12]}) in {self.source}"
        if best is None:
            return message + "; the recording is empty"
        number, recorded = best
        other = _flat(recorded)
        at = next((i for i, (a, b) in enumerate(zip(text, other)) if a != b), min(len(text), len(other)))
        return (message + f"; nearest: the {recorded.purpose!r} request at line {number} (key {recorded.key()[:12]}), "
                f"which first differs at character {at}: {text[at:at + 40]!r} vs {other[at:at + 40]!r}")


def _flat(request: LLMRequest) -> str:
    return json.dumps(request.to_json(), sort_keys=True, ensure_ascii=False)
