"""Building the LLM a command asked for: ``--llm scripted | replay:FILE | openai:URL`` and ``--record FILE``."""

from __future__ import annotations

from pathlib import Path

from llm_stub.recorded import RecordingLLM, ReplayLLM
from reference.llm import LLMError, MeteredLLM


def add_llm_arguments(parser) -> None:
    parser.add_argument("--llm", default="scripted", metavar="SPEC",
                        help="scripted (default: the deterministic scripted LLM), replay:FILE (answer from a "
                             "recording), or openai:BASE_URL (an OpenAI-compatible server)")
    parser.add_argument("--model", default="", help="model name for --llm openai:...")
    parser.add_argument("--api-key-env", default="OPENAI_API_KEY", metavar="VAR",
                        help="environment variable holding the API key for --llm openai:... (never printed)")
    parser.add_argument("--llm-timeout", type=float, default=120.0, metavar="SECONDS",
                        help="seconds to wait for one answer from --llm openai:... (default 120)")
    parser.add_argument("--record", type=Path, metavar="FILE", help="append every LLM call to FILE (JSON Lines)")


def build_llm(args, scripted_factory) -> MeteredLLM:
    """The LLM of ``args`` (see `add_llm_arguments`), wrapped for recording and metering; LLMError on a bad spec."""
    return make_llm(args.llm, args.model, args.record, scripted_factory, args.api_key_env,
                    getattr(args, "llm_timeout", 120.0))


def make_llm(spec: str, model: str | None, record, scripted_factory,
             api_key_env: str = "OPENAI_API_KEY", timeout: float = 120.0) -> MeteredLLM:
    """``scripted`` | ``replay:FILE`` | ``openai:BASE_URL`` (needs ``model``), optionally recorded to ``record``."""
    if spec == "scripted":
        llm = scripted_factory()
    elif spec.startswith("replay:"):
        llm = ReplayLLM.from_file(Path(spec[len("replay:"):]))
    elif spec.startswith("openai:"):
        from llm_stub.openai_compat import OpenAICompatLLM

        if not model:
            raise LLMError("--llm openai:... needs --model NAME")
        llm = OpenAICompatLLM(spec[len("openai:"):], model, api_key_env=api_key_env, timeout=timeout)
    else:
        raise LLMError(f"unknown --llm {spec!r}: expected scripted, replay:FILE or openai:BASE_URL")
    if record:
        llm = RecordingLLM(llm, Path(record))
    return MeteredLLM(llm)
