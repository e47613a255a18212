"""The domain of the transcript suites (astar.search, tta.episode), field by field (fixtures/golden/README.md,
"Transcripts"; docs/spec-notes.md V7). Checked before a run, so that an ill-typed transcript entry is refused
as a whole instead of failing, or silently passing, wherever the run happens to read it."""

from __future__ import annotations

from reference import prompts
from reference.golden.domain import (BOOL, COUNT, INTEGER, NONNEGATIVE, NUMBER, POSITIVE, TEXT, DomainError, Kind,
                                     ListOf, MapOf, Pair, check, nullable, one_of)

UNIT = Kind("a number in [0, 1]", lambda v: NUMBER.test(v) and 0 <= v <= 1)
ABOVE_ZERO = Kind("a number > 0", lambda v: NUMBER.test(v) and v > 0)
STYLE = Kind(f"a planner style ({', '.join(prompts.PLANNER_STYLES)})", lambda v: v in prompts.PLANNER_STYLES)

REQUEST = {"messages": ListOf({"role": TEXT, "content": TEXT, "images?": ListOf(TEXT)}), "purpose": TEXT,
           "n": POSITIVE, "temperature": NONNEGATIVE, "seed": INTEGER}
LLM = ListOf({"request": REQUEST, "response": {"texts": ListOf(TEXT)}})
WORLD = {"observations": MapOf(TEXT),
         "attempts": MapOf({"ok": BOOL, "reason": nullable(TEXT), "next": COUNT}),
         "done": MapOf(one_of(BOOL, {"error": TEXT})),
         "goal": MapOf(Pair(COUNT, COUNT))}
EXPERT = ListOf({"goal": TEXT, "subtask": TEXT, "actions": ListOf(TEXT), "observations": ListOf(TEXT)})
SEARCH = {"candidates": POSITIVE, "max_depth": POSITIVE, "max_expansions": POSITIVE, "future_samples": POSITIVE,
          "temperature": NONNEGATIVE}
COSTS = {"top_k": POSITIVE, "temperature": ABOVE_ZERO, "alpha": UNIT}
EPISODE_CONFIG = {"styles": ListOf(STYLE), "plan_temperature": NONNEGATIVE, "alternatives": COUNT,
                  "failure_prone": ListOf(TEXT)}
# astar.search reads only search and costs; the episode fields its recorded configs carry are allowed, and checked
CONFIG_OF_SEARCH = {"search": SEARCH, "costs": COSTS, **{f"{name}?": shape for name, shape in EPISODE_CONFIG.items()}}
CONFIG_OF_EPISODE = {"search": SEARCH, "costs": COSTS, **EPISODE_CONFIG}
SHARED = {"goal": TEXT, "seed": INTEGER, "embedding": TEXT, "expert": EXPERT, "llm": LLM, "world": WORLD}
ASTAR_INPUT = {**SHARED, "subtask": TEXT, "config": CONFIG_OF_SEARCH}
EPISODE_INPUT = {**SHARED, "config": CONFIG_OF_EPISODE}


def check_transcript_input(data: dict, shape: dict) -> None:
    """Refuse an input outside the shape, an expert segment without one observation more than actions, and the
    transcripts `check_transcripts` refuses."""
    check(data, shape)
    for i, segment in enumerate(data["expert"]):
        if len(segment["observations"]) != len(segment["actions"]) + 1:
            raise DomainError(f"expert[{i}]: needs one observation more than actions, got "
                              f"{len(segment['observations'])} for {len(segment['actions'])}")
    check_transcripts(data)


def check_transcripts(data: dict) -> None:
    """The ``llm`` and ``world`` transcripts of any replayed household run (also the baselines'): their shapes,
    every response holding its request's n texts, and every goal status a fraction [satisfied, total >= 1]."""
    check(data.get("llm"), LLM, "llm")
    check(data.get("world"), WORLD, "world")
    for i, call in enumerate(data["llm"]):
        if len(call["response"]["texts"]) != call["request"]["n"]:
            raise DomainError(f"llm[{i}].response.texts: expected the request's n = {call['request']['n']} texts, "
                              f"got {len(call['response']['texts'])}")
    for state, (satisfied, total) in data["world"]["goal"].items():
        if not 0 <= satisfied <= total or total < 1:
            raise DomainError(f"world.goal[{state!r}]: expected [satisfied, total] with 0 <= satisfied <= total and "
                              f"total >= 1, got {[satisfied, total]}")
