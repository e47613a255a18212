"""The ``--llm`` flags every command that asks an LLM shares, and the recording they may name.

Kept apart from `reference.harness.llms`, which builds the LLM, so that a command's parser can be built
(``lhref --help``) without importing any backend.
"""

from __future__ import annotations

from reference.harness import files

DEFAULT_KEY_ENV = "OPENAI_API_KEY"


def add_llm_arguments(parser) -> None:
    parser.add_argument("--llm", default="scripted", metavar="SPEC",
                        help="which LLM answers: 'scripted' (default: the deterministic scripted LLM), "
                             "'replay:FILE' (answers from a recording made with --record; a request it does not "
                             "hold is an error), or 'openai:BASE_URL' (an OpenAI-compatible server, e.g. "
                             "openai:http://127.0.0.1:8080 for llama.cpp's llama-server, openai:http://127.0.0.1:"
                             "8000/v1 for vLLM, openai:http://127.0.0.1:11434/v1 for Ollama; '/v1' is added "
                             "when the URL has no path)")
    parser.add_argument("--model", default="", help="model name sent to the server; required with --llm openai:..., "
                                                    "refused otherwise (default: none)")
    parser.add_argument("--api-key-env", default=None, metavar="VAR",
                        help=f"environment variable holding the API key for --llm openai:... (default "
                             f"{DEFAULT_KEY_ENV}; unset means no key, as local servers need; a VAR given here "
                             "must be set); the key is sent only as the Authorization header, never printed")
    parser.add_argument("--llm-timeout", type=files.seconds_arg, default=120.0, metavar="SECONDS",
                        help="seconds one answer from --llm openai:... may take, from the request to the last byte, "
                             "however slowly the server sends it (above 0, at most a week; default 120)")
    parser.add_argument("--llm-text-only", action="store_true",
                        help="for --llm openai:... with a model that reads text only: leave a request's images "
                             "(DAHLIA's reporter camera images) out of what is sent; the request and its recording "
                             "still hold them (default: images are sent)")
    parser.add_argument("--record", metavar="FILE",
                        help="append every LLM call to FILE (JSON Lines, replayable with --llm replay:FILE); the "
                             "calls land in FILE only when the command succeeds (default: no recording)")


def replayed_file(spec: str) -> str | None:
    """The recording ``--llm replay:FILE`` reads (an input of the command, which no output may overwrite)."""
    return spec[len("replay:"):] if spec.startswith("replay:") else None


def replay_input(spec: str) -> dict:
    """``--llm replay:FILE`` as an input for `files.check_paths`, so that no output of the command overwrites it."""
    return {"the recording --llm replays": replayed_file(spec)}
