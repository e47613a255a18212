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

`astar_search` is the loop (open list, pop, try, goal test, skips, expand);
`expand` is one expansion (propose, merge identical samples, sample futures,
score). Neither builds a trace: `SearchTrace` records what they did, one call
per event, beside the algorithm.
"""

from __future__ import annotations

import heapq
import itertools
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


class UnreadableSubtask(ValueError):
    """The world cannot read the subtask text (its ``subtask_done`` raised ValueError): the node fails (G2)."""


@dataclass(frozen=True)
class SearchConfig:
    candidates: int = K_CANDIDATES
    max_depth: int = MAX_DEPTH
    max_expansions: int = MAX_EXPANSIONS
    future_samples: int = FUTURE_SAMPLES
    temperature: float = SAMPLING_TEMPERATURE

    def __post_init__(self) -> None:
        for name in ("candidates", "max_depth", "max_expansions", "future_samples"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"search config: {name} must be an integer >= 1, got {value!r}")
        if isinstance(self.temperature, bool) or not isinstance(self.temperature, (int, float)) \
                or not 0 <= self.temperature < float("inf"):
            raise ValueError(f"search config: temperature must be a finite number >= 0, got {self.temperature!r}")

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
    future_lengths: tuple[int, ...] | None = None  # Eq. 7's samples, when the evaluation asked for them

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
    events: list[dict] = field(default_factory=list)  # trace: expansions and tries in the order they happened


class SearchTrace:
    """What the search did, recorded beside it: expansions, tries, unparseable LLM lines.

    ``events`` interleaves the two in the order they happened, so that the open list can be
    rebuilt at any moment (the episode viewer draws it): ``{"expand": i, "observation": text}``
    pushed the candidates of ``expansions[i]``, numbered on from the previous pushes (the
    insertion counter of the open list), seen from ``text``; ``{"try": j, "popped": n}`` popped
    candidate ``n`` and tried it as ``tries[j]``.
    """

    def __init__(self, start_state: Any) -> None:
        self.result = SearchResult(False, [], start_state)

    def rejected(self, lines: int) -> None:
        self.result.rejected_lines += lines

    def expanded(self, node: SearchNode, children: list[SearchNode], observation: str) -> None:
        self.result.events.append({"expand": len(self.result.expansions), "observation": observation})
        self.result.expansions.append({"history": node.path(), "candidates": [
            {"action": child.action,
             "future_lengths": None if child.future_lengths is None else list(child.future_lengths),
             **child.score.as_dict()} for child in children]})

    def tried(self, node: SearchNode, f_value: float, popped: int, ok: bool, reason: str | None) -> None:
        self.result.events.append({"try": len(self.result.tries), "popped": popped})
        self.result.tried += 1
        self.result.valid += int(ok)
        self.result.tries.append({"history": node.parent.path(), "action": node.action, "f": f_value,
                                  "valid": ok, "reason": reason})

    def finish(self, reason: str, success: bool, goal_node: SearchNode | None = None) -> SearchResult:
        """The result; on success by search, ``goal_node``'s path and state (already done: none, the start state)."""
        self.result.success, self.result.reason = success, reason
        if goal_node is not None:
            self.result.actions, self.result.state = goal_node.path(), goal_node.state
        return self.result


@dataclass(frozen=True)
class SubtaskSearch:
    """Everything an expansion needs besides the node: the request context, D_rel and the evaluation."""

    world: SubtaskWorld
    llm: LLM
    goal: str
    subtask: str
    seed: int
    config: SearchConfig
    evaluation: Evaluation
    relevant: Relevant


def _subtask_done(world: SubtaskWorld, state: Any, subtask: str) -> bool:
    """Alg. 3's termination condition of the subtask; a world that cannot read the subtask text, in the start
    state or in any state the search reaches, makes it `UnreadableSubtask` (A3)."""
    try:
        return world.subtask_done(state, subtask)
    except ValueError as exc:
        raise UnreadableSubtask(str(exc)) from exc


def astar_search(world: SubtaskWorld, llm: LLM, index: ExpertIndex, goal: str, subtask: str, state: Any,
                 seed: int = 0, config: SearchConfig = SearchConfig(),
                 evaluation: Evaluation | None = None) -> SearchResult:
    """Search for actions that complete ``subtask`` from ``state`` (TTA* Sec. III-B).

    ``evaluation`` orders the open list; the default is TTA*'s f = g + h (the ablations of
    Table II are other evaluations, in `reference.baselines`). Raises `UnreadableSubtask`
    when the world cannot read ``subtask``.
    """
    trace = SearchTrace(state)
    if _subtask_done(world, state, subtask):
        return trace.finish("already done", success=True)  # an already-satisfied subtask costs nothing
    relevant = index.relevant(subtask, world.observation_text(state))  # D_rel, once per subtask search
    task = SubtaskSearch(world, llm, goal, subtask, seed, config, evaluation or TTAEvaluation(index), relevant)

    open_list: list[tuple[float, int, SearchNode]] = []  # ordered by (f, insertion counter)
    insertion = itertools.count()  # ties: first proposed first

    def push_children(node: SearchNode) -> None:
        children = expand(node, task, trace)
        trace.expanded(node, children, world.observation_text(node.state))
        for child in children:
            heapq.heappush(open_list, (child.score.f, next(insertion), child))

    push_children(SearchNode(None, None, 0, state=state))
    expansions = 1
    while open_list:
        f_value, number, node = heapq.heappop(open_list)
        ok, new_state, reason = world.attempt(node.parent.state, node.action)  # on the parent's snapshot
        trace.tried(node, f_value, number, ok, reason)
        if not ok:
            continue  # invalid: counted against Exec and pruned
        node.state = new_state
        if _subtask_done(world, new_state, subtask):
            return trace.finish("done", success=True, goal_node=node)
        if node.depth >= config.max_depth:
            continue  # at the depth limit: not expanded
        if expansions >= config.max_expansions:
            continue  # budget spent: only nodes already scored are still tried
        push_children(node)
        expansions += 1
    return trace.finish("expansion budget spent" if expansions >= config.max_expansions else "open list empty",
                        success=False)


def expand(node: SearchNode, task: SubtaskSearch, trace: SearchTrace) -> list[SearchNode]:
    """One expansion: k proposals, identical ones merged, each candidate scored (with Eq. 7's futures)."""
    history, observation = node.path(), task.world.observation_text(node.state)
    votes = propose(task, observation, history, trace)
    children = []
    for action, count in votes.items():
        lengths = sample_future_lengths(task, observation, history, action, trace) \
            if task.evaluation.needs_futures else None
        score = task.evaluation.score(Candidate(task.relevant, task.subtask, tuple(history), observation, action,
                                                count, task.config.candidates, lengths))
        children.append(SearchNode(action, node, node.depth + 1, score, future_lengths=lengths))
    return children


def propose(task: SubtaskSearch, observation: str, history: list[str], trace: SearchTrace) -> dict[str, int]:
    """Sec. III-B "the LLM proposes a set of candidate actions": one request with n = k.

    Each sample's first script line is its action; identical actions are one
    candidate with a vote count, in order of first appearance.
    """
    request = LLMRequest(prompts.propose_actions_prompt(task.goal, task.subtask, observation, history),
                         "propose_actions", task.config.candidates, task.config.temperature, task.seed)
    votes: dict[str, int] = {}
    for text in task.llm.complete(request).texts:
        action, rejected = parse_action(text)
        trace.rejected(len(rejected) or int(action is None))  # an empty answer is one bad line
        if action is not None:
            votes[action] = votes.get(action, 0) + 1
    return votes


def sample_future_lengths(task: SubtaskSearch, observation: str, history: list[str], action: str,
                          trace: SearchTrace) -> tuple[int, ...]:
    """Eq. 7's |LLM(obs(s_n), a, G)|_i: one request with n = m; unparseable samples are left out."""
    request = LLMRequest(prompts.future_prompt(task.goal, task.subtask, observation, history, action),
                         "future", task.config.future_samples, task.config.temperature, task.seed)
    lengths = []
    for text in task.llm.complete(request).texts:
        length, rejected = parse_future(text)
        trace.rejected(len(rejected))
        if length is not None:
            lengths.append(length)
    return tuple(lengths)
