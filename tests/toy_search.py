"""A small world and LLM for testing the subtask A* and its evaluations without the household world."""

import random

from reference.embedding import HashGramEmbedder
from reference.expert import ExpertIndex, ExpertSegment
from reference.llm import LLMResponse
from reference.rng import stable_hash

ACTIONS = ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Grab] <plate> (9)", "[Walk] <fridge> (5)",
           "[Open] <fridge> (5)", "[Grab] <cup> (4)"]


class ToyWorld:
    """State = (where the robot is, what is open, what it holds). The plate is in the cabinet."""

    def observation_text(self, state):
        at, opened, held = state
        return f"at {at}; open: {', '.join(sorted(opened)) or 'nothing'}; holding: {held or 'nothing'}"

    def attempt(self, state, action):
        at, opened, held = state
        verb, target = action.split("] <")[0][1:], action.split("<")[1].split(">")[0]
        if verb == "Walk":
            return True, (target, opened, held), None
        if verb == "Open":
            if at != target:
                return False, state, "not-close"
            if target in opened:
                return False, state, "already-open"
            return True, (at, opened | {target}, held), None
        if verb == "Grab":
            location = {"plate": "cabinet", "cup": "fridge"}[target]
            if at != location:
                return False, state, "not-close"
            if location not in opened:
                return False, state, "inside-closed"
            if held:
                return False, state, "hands-full"
            return True, (at, opened, target), None
        return False, state, "bad-syntax"

    def subtask_done(self, state, subtask):
        return state[2] == "plate"


START = ("kitchen", frozenset(), None)


class ToyLLM:
    """Seeded from the request only; proposes from ACTIONS, futures of random length."""

    def complete(self, request):
        rng = random.Random(stable_hash(request.key()))
        if request.purpose == "propose_actions":
            return LLMResponse(tuple(rng.choice(ACTIONS + ["I would walk around."]) for _ in range(request.n)))
        return LLMResponse(tuple("\n".join(rng.sample(ACTIONS, rng.randint(0, 3))) or "DONE" for _ in range(request.n)))


INDEX = ExpertIndex([ExpertSegment("Put the plate on the table.", "Acquire(plate, cabinet)", tuple(ACTIONS[:3]),
                                   ("at kitchen", "at cabinet", "at cabinet; open: cabinet", "holding: plate"))],
                    HashGramEmbedder())
