"""World and LLM transcripts: what a golden vector carries so that a port replays a run without our world or stub.

A world transcript names states by number, in the order they were first seen (the start state
is 0), and holds every answer the run needed:

    {"observations": {"0": text, ...},
     "attempts": {"0|[Walk] <kitchen> (2)": {"ok": true, "reason": null, "next": 1}, ...},
     "done": {"0|Acquire(plate, fridge)": false, ...},      # or {"error": message} for an unreadable subtask
     "goal": {"7": [satisfied, total], ...}}

An LLM transcript is the list of calls, ``{"request": {...}, "response": {"texts": [...]}}``; a replay
answers a request with the response recorded for an equal request (the i-th time it is asked, the
i-th such response).
"""

from __future__ import annotations

from llm_stub.recorded import ReplayLLM
from reference.llm import LLMRequest, LLMResponse


class TranscriptError(LookupError):
    """A replayed run asked the world something its transcript does not hold.

    Not a ValueError: the agent protocol reads a world's ValueError from ``subtask_done`` as "the world cannot
    read this subtask" (the node fails, G2), and a missing transcript entry must end the replay instead."""


class RecordingWorld:
    """Wraps a world with the agent protocol and writes down every answer."""

    def __init__(self, inner, start) -> None:
        self.inner = inner
        self.ids: dict = {}
        self.transcript = {"observations": {}, "attempts": {}, "done": {}, "goal": {}}
        self.state_id(start)

    def state_id(self, state) -> int:
        if state not in self.ids:
            self.ids[state] = len(self.ids)
        return self.ids[state]

    def observation_text(self, state) -> str:
        text = self.inner.observation_text(state)
        self.transcript["observations"][str(self.state_id(state))] = text
        return text

    def attempt(self, state, action):
        ok, new_state, reason = self.inner.attempt(state, action)
        self.transcript["attempts"][f"{self.state_id(state)}|{action}"] = {
            "ok": ok, "reason": reason, "next": self.state_id(new_state)}
        return ok, new_state, reason

    def subtask_done(self, state, subtask):
        key = f"{self.state_id(state)}|{subtask}"
        try:
            done = self.inner.subtask_done(state, subtask)
        except ValueError as exc:
            self.transcript["done"][key] = {"error": str(exc)}
            raise
        self.transcript["done"][key] = done
        return done

    def goal_status(self, state):
        satisfied, total = self.inner.goal_status(state)
        self.transcript["goal"][str(self.state_id(state))] = [satisfied, total]
        return satisfied, total


class TranscriptWorld:
    """Answers from a world transcript; states are the transcript's numbers."""

    def __init__(self, transcript: dict) -> None:
        if not isinstance(transcript, dict):
            raise TranscriptError(f"world: expected an object, got {type(transcript).__name__}")
        for key in ("observations", "attempts", "done", "goal"):
            if not isinstance(transcript.get(key), dict):
                raise TranscriptError(f"world.{key}: expected an object")
        self.t = transcript

    def _get(self, table: str, key: str, what: str):
        try:
            return self.t[table][key]
        except KeyError:
            raise TranscriptError(f"world transcript has no answer for {what}") from None

    def observation_text(self, state: int) -> str:
        return self._get("observations", str(state), f"the observation of state {state}")

    def attempt(self, state: int, action: str):
        answer = self._get("attempts", f"{state}|{action}", f"trying {action!r} in state {state}")
        return answer["ok"], answer["next"], answer["reason"]

    def subtask_done(self, state: int, subtask: str) -> bool:
        answer = self._get("done", f"{state}|{subtask}", f"whether {subtask!r} is done in state {state}")
        if isinstance(answer, dict):
            raise ValueError(answer.get("error", "unreadable subtask"))
        return answer

    def goal_status(self, state: int):
        satisfied, total = self._get("goal", str(state), f"the goal status of state {state}")
        return satisfied, total


class RecordingLLM:
    def __init__(self, inner) -> None:
        self.inner, self.calls = inner, []

    def complete(self, request: LLMRequest) -> LLMResponse:
        response = self.inner.complete(request)
        self.calls.append({"request": request.to_json(), "response": {"texts": list(response.texts)}})
        return response


def transcript_llm(calls: list) -> ReplayLLM:
    """A replay of an LLM transcript given inline (a golden vector's ``llm`` field)."""
    if not isinstance(calls, list):
        raise TranscriptError("llm: expected a list of calls")
    try:
        records = [(LLMRequest.from_json(c["request"]), LLMResponse(tuple(c["response"]["texts"]))) for c in calls]
    except (KeyError, TypeError, ValueError) as exc:
        raise TranscriptError(f"llm: malformed call ({exc})") from None
    return ReplayLLM(records, "the vector's llm transcript")
