"""Hand-made `astar.search` cases for the edges of the search: a toy world and a toy LLM, recorded as transcripts.

The world's states are the tuples of actions done so far; ``valid`` says which actions can be
taken after a given number of steps and ``goal_after`` which path completes the subtask. The
LLM answers a ``propose_actions`` request with the samples listed for the current depth and a
``future`` request with one DONE per sample. Recording both gives a case a port replays like the
household ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from reference.astar import SearchConfig, astar_search
from reference.llm import LLMResponse

SUBTASK = "Acquire(cup, cabinet)"
GOAL = "Put the cup on the table."
EXPERT = [
    {"goal": GOAL, "subtask": "Acquire(cup, cabinet)",
     "actions": ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Grab] <cup> (9)"],
     "observations": ["kitchen: cabinet (closed)", "kitchen: cabinet (closed), close to cabinet",
                      "kitchen: cabinet (open), cup", "kitchen: cabinet (open), holding cup"]},
    {"goal": GOAL, "subtask": "Navigate(kitchen)", "actions": ["[Walk] <kitchen> (1)"],
     "observations": ["bedroom: bed", "kitchen: cabinet (closed)"]},
]


@dataclass
class ToyWorld:
    valid: dict[int, set[str]]  # depth -> actions that work there
    goal_path: tuple[str, ...] | None = None  # the path that completes the subtask
    done_at_start: bool = False

    def observation_text(self, state: tuple) -> str:
        return f"kitchen: cabinet; steps done: {len(state)}; last: {state[-1] if state else 'none'}"

    def attempt(self, state: tuple, action: str):
        if action in self.valid.get(len(state), set()):
            return True, (*state, action), None
        return False, state, "not possible here"

    def subtask_done(self, state: tuple, subtask: str) -> bool:
        return self.done_at_start or (self.goal_path is not None and state == self.goal_path)

    def goal_status(self, state: tuple):
        return int(self.subtask_done(state, SUBTASK)), 1


@dataclass
class ToyLLM:
    proposals: dict[int, list[str]]  # depth of the expanded node -> the k sample texts
    futures: list[str] = field(default_factory=lambda: ["DONE"])

    def complete(self, request):
        text = request.messages[-1].content
        history = text.split("Actions so far:\n", 1)[1].split("\n")
        depth = 0 if history[0] == "(none)" else len([h for h in history if h.startswith("[")])
        if request.purpose == "future":
            return LLMResponse(tuple(self.futures[i % len(self.futures)] for i in range(request.n)))
        samples = self.proposals.get(depth, ["no idea"])
        return LLMResponse(tuple(samples[i % len(samples)] for i in range(request.n)))


EDGES = [
    ("edge-already-done", "the subtask holds at the start: no request, no try",
     ToyWorld({}, done_at_start=True), ToyLLM({}), SearchConfig()),
    ("edge-open-list-empty", "every candidate is invalid: the open list runs dry",
     ToyWorld({}), ToyLLM({0: ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Grab] <cup> (9)"]}), SearchConfig()),
    ("edge-unparseable-proposals", "no sample holds a script line: no candidate, nothing tried",
     ToyWorld({}), ToyLLM({0: ["walk to the cabinet", "", "[Walk] <cabinet> (3) now"]}), SearchConfig()),
    ("edge-identical-samples", "identical samples are one candidate, in order of first appearance",
     ToyWorld({0: {"[Open] <cabinet> (3)"}}, goal_path=("[Open] <cabinet> (3)",)),
     ToyLLM({0: ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Walk] <cabinet> (3)"]}), SearchConfig()),
    ("edge-depth-limit", "nodes at max_depth are tried but not expanded",
     ToyWorld({0: {"[Walk] <cabinet> (3)"}, 1: {"[Open] <cabinet> (3)"}, 2: {"[Grab] <cup> (9)"}}),
     ToyLLM({0: ["[Walk] <cabinet> (3)"], 1: ["[Open] <cabinet> (3)"], 2: ["[Grab] <cup> (9)"]}),
     SearchConfig(max_depth=2)),
    ("edge-expansion-budget", "after max_expansions expansions the scored nodes are still tried",
     ToyWorld({d: {"[Walk] <cabinet> (3)", "[Open] <cabinet> (3)"} for d in range(5)}),
     ToyLLM({d: ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)"] for d in range(5)}),
     SearchConfig(max_expansions=2)),
    ("edge-backtrack-to-a-sibling", "an invalid best candidate is pruned; its sibling leads to the goal",
     ToyWorld({0: {"[Walk] <cabinet> (3)"}, 1: {"[Grab] <cup> (9)"}},
              goal_path=("[Walk] <cabinet> (3)", "[Grab] <cup> (9)")),
     ToyLLM({0: ["[Grab] <cup> (9)", "[Walk] <cabinet> (3)"], 1: ["[Open] <cabinet> (3)", "[Grab] <cup> (9)"]}),
     SearchConfig(candidates=2)),
]


def edge_inputs(costs_config: dict, record_world, record_llm) -> list[tuple[str, str, dict]]:
    """(case, description, input) per edge; ``record_*`` wrap the toy world and LLM as transcripts."""
    return [(edge[0], edge[1], edge_input(edge, edge[4], costs_config, record_world, record_llm)) for edge in EDGES]


def edge_input(edge: tuple, config: SearchConfig, costs_config: dict, record_world, record_llm) -> dict:
    """The input of one edge's toy world and LLM searched under ``config``, recorded as transcripts."""
    from reference.embedding import HashGramEmbedder
    from reference.expert import ExpertIndex, ExpertSegment

    index = ExpertIndex([ExpertSegment(s["goal"], s["subtask"], tuple(s["actions"]), tuple(s["observations"]))
                         for s in EXPERT], HashGramEmbedder(), costs_config["top_k"], costs_config["temperature"],
                        costs_config["alpha"])
    _, _, world, llm, _ = edge
    recording_world, recording_llm = record_world(world, ()), record_llm(llm)
    astar_search(recording_world, recording_llm, index, GOAL, SUBTASK, (), 0, config)
    return {"goal": GOAL, "subtask": SUBTASK, "seed": 0, "embedding": "hashgram-v1", "expert": EXPERT,
            "config": {"search": config.as_dict(), "costs": costs_config},
            "llm": recording_llm.calls, "world": recording_world.transcript}
