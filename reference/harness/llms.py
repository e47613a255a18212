"""Building the LLM a command asked for: ``--llm scripted | replay:FILE | openai:BASE_URL`` and ``--record FILE``.

Every LLM a command builds is a `CheckedLLM`: it meters calls like `MeteredLLM` and remembers the
first failure of the backend (a dead server, a replay miss, a malformed answer) even when the
algorithm absorbed it (DAHLIA turns a failed planner call into an ``llm_error`` episode and a failed
reporter call into "not complete"). The command calls `check()` after each run, so an
infrastructure failure ends the command with one line instead of being reported as a score.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from urllib.parse import urlsplit

from llm_stub.recorded import RecordingLLM, ReplayLLM
from reference.harness import files, progress
from reference.harness.llm_flags import DEFAULT_KEY_ENV, replayed_file
from reference.llm import LLMError, MeteredLLM

def build_llm(args, scripted_factory) -> CheckedLLM:
    """The LLM of ``args`` (see `add_llm_arguments`), wrapped for recording and metering; LLMError on a bad spec."""
    return make_llm(args.llm, args.model, args.record, scripted_factory, args.api_key_env,
                    getattr(args, "llm_timeout", 120.0), text_only=getattr(args, "llm_text_only", False))


def openai_base_url(url: str) -> str:
    """The base URL with ``/v1`` added when it has no path (``http://host:8080`` -> ``http://host:8080/v1``).

    Every way a URL can be malformed is one LLMError naming it: white space or control characters, a
    scheme other than http(s), no host, an unclosed IPv6 bracket, a port that is not a number in 1-65535.
    """
    example = "such as http://127.0.0.1:8000/v1"
    if any(c.isspace() or ord(c) < 32 or ord(c) == 127 for c in url):
        raise LLMError(f"--llm openai:BASE_URL: the URL {url!r} holds white space or a control character")
    try:
        parts = urlsplit(url)
        host, port = parts.hostname, parts.port
    except ValueError as exc:  # "Invalid IPv6 URL", "Port could not be cast to integer value", "out of range"
        raise LLMError(f"--llm openai:BASE_URL: {url!r} is not a valid URL ({exc}); give one {example}") from None
    if parts.scheme not in ("http", "https") or not parts.netloc:
        raise LLMError(f"--llm openai:BASE_URL needs an http:// or https:// URL {example}, got {url!r}")
    if not host:
        raise LLMError(f"--llm openai:BASE_URL: {url!r} names no host; give one {example}")
    if port == 0:
        raise LLMError(f"--llm openai:BASE_URL: {url!r} has port 0; a server listens on a port in 1-65535")
    return url.rstrip("/") + "/v1" if parts.path.strip("/") == "" else url.rstrip("/")


def make_llm(spec: str, model: str | None, record, scripted_factory,
             api_key_env: str | None = None, timeout: float = 120.0, *, text_only: bool = False) -> CheckedLLM:
    """``scripted`` | ``replay:FILE`` | ``openai:BASE_URL`` (needs ``model``), optionally recorded to ``record``."""
    openai = spec.startswith("openai:")
    if model and not openai:
        raise LLMError(f"--model {model!r} applies only to --llm openai:...; --llm {spec} has no model to choose")
    if api_key_env is not None and not openai:
        raise LLMError(f"--api-key-env applies only to --llm openai:...; --llm {spec} needs no key")
    if text_only and not openai:
        raise LLMError(f"--llm-text-only applies only to --llm openai:...; --llm {spec} sends nothing")
    if record and replayed_file(spec) and Path(replayed_file(spec)).resolve() == Path(record).resolve():
        raise LLMError(f"--record {record} is the recording --llm replays; record into another file")
    if spec == "scripted":
        llm = scripted_factory()
    elif spec.startswith("replay:"):
        llm = ReplayLLM.from_file(Path(spec[len("replay:"):]))
    elif openai:
        from llm_stub.openai_compat import OpenAICompatLLM

        if not model:
            raise LLMError("--llm openai:... needs --model NAME")
        if api_key_env is not None and api_key_env not in os.environ:
            raise LLMError(f"--api-key-env {api_key_env}: that environment variable is not set")
        llm = OpenAICompatLLM(openai_base_url(spec[len("openai:"):]), model, api_key_env=api_key_env or DEFAULT_KEY_ENV,
                              sleep=_patient_sleep, timeout=timeout,
                              send_images=not text_only)
    else:
        raise LLMError(f"unknown --llm {spec!r}: expected scripted, replay:FILE or openai:BASE_URL")
    if record:
        llm = RecordingLLM(llm, files.staged_append(record))
    return CheckedLLM(llm)


def _patient_sleep(seconds: float) -> None:
    """The retry pause of the OpenAI client, said aloud on a terminal so a slow server does not look like a hang
    (not in a log: there a failing command's stderr is its one error line)."""
    progress.note(f"the LLM server did not answer; retrying in {seconds:.1f} s")
    time.sleep(seconds)


class CheckedLLM(MeteredLLM):
    """`MeteredLLM` that remembers the first failure of its backend; `check()` raises it again."""

    def __init__(self, inner) -> None:
        super().__init__(inner)
        self.failure: str | None = None

    def complete(self, request):
        try:
            return super().complete(request)
        except LLMError as exc:
            if self.failure is None:
                self.failure = str(exc)
            raise

    def check(self) -> None:
        if self.failure is not None:
            raise LLMError(self.failure)


class CheckedFactory:
    """Calls ``make()`` for a fresh LLM per episode and checks each one the next time (and at `check()`)."""

    def __init__(self, make) -> None:
        self.make, self.last = make, None

    def __call__(self):
        self.check()
        self.last = self.make()
        return self.last

    def check(self) -> None:
        if self.last is not None:
            self.last.check()
