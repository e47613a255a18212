"""Belief-world transcripts: what a baselines.llm_mcts vector carries so that a port replays LLM-MCTS's
simulations without our symbolic executor.

LLM-MCTS (`reference.baselines.llm_mcts`) hands each scene document it sampled from its belief to a
simulator (`load`), then tries actions on the loaded world, reads its observations and counts how many
of its goal conditions hold. The transcript holds every answer, states numbered in order of first
appearance (each load is a new world, so its state gets a new number even when the document repeats):

    {"documents": [document, ...],                       # distinct documents, in order of first load
     "loads": [{"document": 0, "state": 0}, ...],        # every load, in order
     "observations": {"0": text, ...},
     "attempts": {"0|[Walk] <kitchen> (2)": {"ok": true, "reason": null, "next": 1}, ...},
     "satisfied": {"3|INSIDE(plate, dishwasher); STATE(tv, ON)": 1, ...}}

Replaying checks that the i-th document the agent builds equals the i-th load's document (as parsed
JSON): the sampling of belief worlds is part of what a vector pins.
"""

from __future__ import annotations

import json

from reference.harness.transcripts import TranscriptError


def conditions_key(conditions) -> str:
    """The agent's goal conditions as text, in the format it read them (`belief.parse_conditions`)."""
    return "; ".join(f"STATE({c.target}, {c.state})" if c.relation == "STATE" else f"{c.relation}({c.obj}, {c.target})"
                     for c in conditions)


def _as_json(document: dict):
    return json.loads(json.dumps(document))


class RecordingSimulator:
    """Wraps a belief simulator (`reference.harness.belief_world.BeliefSimulator`) and writes down every answer."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.ids: dict = {}
        self._documents: dict[str, int] = {}
        self.transcript = {"documents": [], "loads": [], "observations": {}, "attempts": {}, "satisfied": {}}

    def _state_id(self, state) -> int:
        if state not in self.ids:
            self.ids[state] = len(self.ids)
        return self.ids[state]

    def load(self, document: dict):
        state = self.inner.load(document)
        key = json.dumps(document, sort_keys=True)
        if key not in self._documents:
            self._documents[key] = len(self.transcript["documents"])
            self.transcript["documents"].append(_as_json(document))
        self.transcript["loads"].append({"document": self._documents[key], "state": self._state_id(state)})
        return state

    def attempt(self, state, action):
        ok, new_state, reason = self.inner.attempt(state, action)
        self.transcript["attempts"][f"{self._state_id(state)}|{action}"] = {
            "ok": ok, "reason": reason, "next": self._state_id(new_state)}
        return ok, new_state, reason

    def observation_text(self, state) -> str:
        text = self.inner.observation_text(state)
        self.transcript["observations"][str(self._state_id(state))] = text
        return text

    def satisfied(self, state, conditions) -> int:
        count = self.inner.satisfied(state, conditions)
        self.transcript["satisfied"][f"{self._state_id(state)}|{conditions_key(conditions)}"] = count
        return count


class TranscriptSimulator:
    """Answers from a belief-world transcript; states are the transcript's numbers."""

    def __init__(self, transcript: dict) -> None:
        if not isinstance(transcript, dict):
            raise TranscriptError("belief: expected an object")
        for key, kind in (("documents", list), ("loads", list), ("observations", dict), ("attempts", dict),
                          ("satisfied", dict)):
            if not isinstance(transcript.get(key), kind):
                raise TranscriptError(f"belief.{key}: expected {'a list' if kind is list else 'an object'}")
        self.t = transcript
        self.loaded = 0

    def _get(self, table: str, key: str, what: str):
        try:
            return self.t[table][key]
        except KeyError:
            raise TranscriptError(f"belief transcript has no answer for {what}") from None

    def load(self, document: dict) -> int:
        i = self.loaded
        if i >= len(self.t["loads"]):
            raise TranscriptError(f"belief transcript has no answer for load {i} (it holds {len(self.t['loads'])})")
        self.loaded += 1
        try:
            entry = self.t["loads"][i]
            recorded = self.t["documents"][entry["document"]]
            state = entry["state"]
        except (KeyError, IndexError, TypeError):
            raise TranscriptError(f"belief.loads[{i}]: malformed") from None
        if _as_json(document) != recorded:
            raise TranscriptError(f"belief world {i} differs from the transcript's document {entry['document']}")
        return state

    def attempt(self, state: int, action: str):
        answer = self._get("attempts", f"{state}|{action}", f"trying {action!r} in belief state {state}")
        return answer["ok"], answer["next"], answer["reason"]

    def observation_text(self, state: int) -> str:
        return self._get("observations", str(state), f"the observation of belief state {state}")

    def satisfied(self, state: int, conditions) -> int:
        key = conditions_key(conditions)
        return self._get("satisfied", f"{state}|{key}", f"how many of {key!r} hold in belief state {state}")
