"""TTA* Sec. III-B: A* search with LLM action proposals inside one subtask.

    "Given the current observation and action history, the LLM proposes a set of
    candidate actions. Each candidate is then scored by a heuristic function. The
    algorithm then expands the candidate with the best evaluation score, and this
    evaluation-expansion cycle is iteratively applied to the newly generated
    candidates. If the subtask cannot be completed within a preset number of search
    iterations, it is deemed a failure."

A search node is an action proposed after its parent's path. Expanding a node
asks the LLM for k candidate next actions (one request, n = k) and scores each
with f = g + h (Eq. 1; Eq. 7's future samples are one request per candidate,
n = m). The open list is ordered by (f, insertion counter). A popped node's action
is tried on its parent's state snapshot: an invalid action is counted (Exec) and
pruned; a valid one gives the node its state, and the search ends when the
subtask's termination condition holds. Nodes at the depth limit are not
expanded; once the expansion budget is spent, the nodes already scored are still
tried. See docs/spec-notes.md, "A* inside a subtask".
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field
from typing import Any, Protocol

from reference import prompts
from reference.costs import Score
from reference.expert import ExpertIndex, Relevant
from reference.llm import LLM, LLMRequest
from reference.parsing import parse_action, parse_future

K_CANDIDATES = 3  # Sec. IV-B: "we sample 3 actions at each expansion step"
MAX_DEPTH = 5  # Sec. IV-B: "and set the maximum search depth to 5"
MAX_EXPANSIONS = 8  # the "preset number of search iterations" (not given in the paper)
FUTURE_SAMPLES = 3  # m of Eq. 7 (not given in the paper)
SAMPLING_TEMPERATURE = 0.8  # proposals and futures are samples, so T > 0 (not given in the paper)


class SubtaskWorld(Protocol):
    """What the search needs of a world; states are opaque immutable snapshots."""

    def observation_text(self, state: Any) -> str: ...

    def attempt(self, state: Any, action: str) -> tuple[bool, Any, str | None]: ...

    def subtask_done(self, state: Any, subtask: str) -> bool: ...


@dataclass(frozen=True)
class Candidate:
    """What an evaluation may look at to score one proposed action."""

    relevant: Relevant  # D_rel of this subtask search
    subtask: str
    history: tuple[str, ...]  # the parent's path
    observation: str  # the parent's observation (where the action would be taken)
    action: str
    votes: int  # how many of the k samples proposed this action
    samples: int  # k
    future_lengths: tuple[int, ...] | None  # Eq. 7's sampled futures, when the evaluation asked for them


class Evaluation(Protocol):
    """Orders the open list: lower f first. ``needs_futures`` asks the search for Eq. 7's samples."""

    needs_futures: bool

    def score(self, candidate: Candidate) -> Score: ...


class TTAEvaluation:
    """TTA* Eq. 1: f = g + h against D_expert (the full method)."""

    needs_futures = True

    def __init__(self, index: ExpertIndex) -> None:
        self.index = index

    def score(self, c: Candidate) -> Score:
        return self.index.score(c.relevant, c.subtask, c.history, c.observation, c.action, c.future_lengths)


@dataclass(frozen=True)
class SearchConfig:
    candidates: int = K_CANDIDATES
    max_depth: int = MAX_DEPTH
    max_expansions: int = MAX_EXPANSIONS
    future_samples: int = FUTURE_SAMPLES
    temperature: float = SAMPLING_TEMPERATURE

    def as_dict(self) -> dict:
        return {"candidates": self.candidates, "max_depth": self.max_depth, "max_expansions": self.max_expansions,
                "future_samples": self.future_samples, "temperature": self.temperature}


@dataclass(eq=False)
class SearchNode:
    action: str | None  # None at the root
    parent: SearchNode | None
    depth: int  # number of actions on the path, this one included
    score: Score | None = None
    state: Any = None  # known once the action has been tried (or at the root)

    def path(self) -> list[str]:
        actions, node = [], self
        while node is not None and node.action is not None:
            actions.append(node.action)
            node = node.parent
        return actions[::-1]


@dataclass
class SearchResult:
    success: bool
    actions: list[str]  # the path that completed the subtask ([] on failure or when already done)
    state: Any  # the found state on success, else the state the search started from
    tried: int = 0  # actions tried in the world (Exec's denominator)
    valid: int = 0  # of which executable (Exec's numerator)
    expansions: list[dict] = field(default_factory=list)  # trace: one entry per expansion
    tries: list[dict] = field(default_factory=list)  # trace: one entry per tried action
    rejected_lines: int = 0  # LLM output lines that did not parse
    reason: str = ""  # why the search stopped


def astar_search(world: SubtaskWorld, llm: LLM, index: ExpertIndex, goal: str, subtask: str, state: Any,
                 seed: int = 0, config: SearchConfig = SearchConfig(),
                 evaluation: Evaluation | None = None) -> SearchResult:
    """Search for actions that complete ``subtask`` from ``state`` (TTA* Sec. III-B).

    ``evaluation`` orders the open list; the default is TTA*'s f = g + h (the ablations of
    Table II are other evaluations, in `reference.baselines`).
    """
    evaluation = evaluation or TTAEvaluation(index)
    result = SearchResult(False, [], state)
    if world.subtask_done(state, subtask):  # an already-satisfied subtask costs nothing
        result.success, result.reason = True, "already done"
        return result
    relevant = index.relevant(subtask, world.observation_text(state))  # D_rel, once per subtask search
    open_list: list[tuple[float, int, SearchNode]] = []
    counter = 0

    def expand(node: SearchNode) -> None:
        nonlocal counter
        history, observation = node.path(), world.observation_text(node.state)
        request = LLMRequest(prompts.propose_actions_prompt(goal, subtask, observation, history),
                             "propose_actions", config.candidates, config.temperature, seed)
        votes: dict[str, int] = {}  # identical samples are one candidate, in order of first appearance
        for text in llm.complete(request).texts:
            action, rejected = parse_action(text)
            result.rejected_lines += len(rejected) or int(action is None)  # an empty answer is one bad line
            if action is not None:
                votes[action] = votes.get(action, 0) + 1
        entry = {"history": history, "candidates": []}
        for action, count in votes.items():
            lengths = None
            if evaluation.needs_futures:
                futures = llm.complete(LLMRequest(prompts.future_prompt(goal, subtask, observation, history, action),
                                                  "future", config.future_samples, config.temperature, seed))
                lengths = []
                for text in futures.texts:
                    length, rejected = parse_future(text)
                    result.rejected_lines += len(rejected)
                    if length is not None:
                        lengths.append(length)
                lengths = tuple(lengths)
            child_score = evaluation.score(Candidate(relevant, subtask, tuple(history), observation, action, count,
                                                     config.candidates, lengths))
            child = SearchNode(action, node, node.depth + 1, child_score)
            heapq.heappush(open_list, (child_score.f, counter, child))  # ties: first proposed first
            counter += 1
            entry["candidates"].append({"action": action, "future_lengths": None if lengths is None else list(lengths),
                                        **child_score.as_dict()})
        result.expansions.append(entry)

    expand(SearchNode(None, None, 0, state=state))
    while open_list:
        f_value, _, node = heapq.heappop(open_list)
        ok, new_state, reason = world.attempt(node.parent.state, node.action)  # tried on the parent's snapshot
        result.tried += 1
        result.tries.append({"history": node.parent.path(), "action": node.action, "f": f_value,
                             "valid": ok, "reason": reason})
        if not ok:
            continue  # invalid: counted against Exec and pruned
        result.valid += 1
        node.state = new_state
        if world.subtask_done(new_state, subtask):
            result.success, result.actions, result.state, result.reason = True, node.path(), new_state, "done"
            return result
        if node.depth >= config.max_depth:
            continue  # at the depth limit: not expanded
        if len(result.expansions) >= config.max_expansions:
            continue  # budget spent: only nodes already scored are still tried
        expand(node)
    result.reason = "expansion budget spent" if len(result.expansions) >= config.max_expansions else "open list empty"
    return result
