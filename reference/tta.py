"""The TTA* agent (TTA* Sec. III, Fig. 2): plan proposals -> task tree -> expansion -> execution with A*.

    1. "We use the LLM to act as multiple planners with different styles" (Sec. III-A): one
       `plan` request per planner style, parsed into subtask sequences.
    2. Alg. 1 merges them into a task tree (`task_tree.construct`), and the siblings are ordered
       so that the leftmost branch is where most planners agree (`task_tree.order_by_agreement`, D9).
    3. Alg. 2 gives every failure-prone node (an ``Acquire`` with a location, G1) alternative
       branches from one `alternatives` request per target (`task_tree.expand`).
    4. Alg. 3 executes the tree depth first with backtracking (`task_tree.execute_loop`, the
       recursion-free form of `task_tree.execute`, so any tree size is safe); running a node is the
       subtask A* of Sec. III-B (`astar.astar_search`) from the current world state, and a node
       succeeds when the A* reaches the subtask's termination condition.

With no subtask in any plan there is no tree to execute: the episode's status is FAILURE with no
visits (G5), the verdict Alg. 3 gives an empty tree (D1).

The world never rolls back (D3): each successful subtask leaves the world in its found state.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from reference import metrics, prompts
from reference.astar import Evaluation, SearchConfig, UnreadableSubtask, astar_search
from reference.expert import ExpertIndex
from reference.llm import LLM, LLMRequest
from reference.parsing import parse_alternatives, parse_plan
from reference.task_tree import (Node, Status, construct, execute_loop, expand, find_failures, leftmost_path,
                                 order_by_agreement, subtask_type)
from reference.tree_json import ids_of, node_ids, tree_to_json

PLANNER_STYLES = tuple(prompts.PLANNER_STYLES)  # three planners, one request each
PLAN_TEMPERATURE = 0.7  # planners are samples of one model, so T > 0 (not given in the paper)
ALTERNATIVES_PER_TARGET = 2  # "a plate may also appear in a cabinet or on a table" (Sec. III-A)
FAILURE_PRONE_TYPES = ("Acquire",)  # "actions whose success depends on uncertain object existence or location"


def located_subtask_rule(types: Sequence[str]) -> Callable[[str], bool]:
    """The paper's "predefined action-type rules" as the world states them (G1, H16).

    A subtask is failure-prone when its type is one of ``types`` and it names a
    location: a second argument, the slot Alg. 2's alternatives replace.
    ``Acquire(plate, fridge)`` is failure-prone; ``Acquire(plate)`` is not.
    """
    wanted = frozenset(types)
    return lambda subtask: subtask_type(subtask) in wanted and len(subtask_arguments(subtask)) >= 2


def subtask_arguments(subtask: str) -> list[str]:
    """The comma-separated arguments between a subtask's first '(' and its last ')', stripped; [] without them."""
    opening, closing = subtask.find("("), subtask.rfind(")")
    if opening < 0 or closing < opening:
        return []
    return [a.strip(" \t") for a in subtask[opening + 1:closing].split(",") if a.strip(" \t")]


class HouseholdWorld(Protocol):
    """What the agent needs of a world; states are opaque immutable snapshots."""

    def observation_text(self, state: Any) -> str: ...

    def attempt(self, state: Any, action: str) -> tuple[bool, Any, str | None]: ...

    def subtask_done(self, state: Any, subtask: str) -> bool: ...  # ValueError for a subtask it cannot read

    def goal_status(self, state: Any) -> tuple[int, int]: ...  # (goal conditions satisfied, total)


@dataclass(frozen=True)
class TTAConfig:
    styles: tuple[str, ...] = PLANNER_STYLES
    plan_temperature: float = PLAN_TEMPERATURE
    alternatives: int = ALTERNATIVES_PER_TARGET
    failure_prone: tuple[str, ...] = FAILURE_PRONE_TYPES
    search: SearchConfig = SearchConfig()

    def as_dict(self) -> dict:
        return {"styles": list(self.styles), "plan_temperature": self.plan_temperature,
                "alternatives": self.alternatives, "failure_prone": list(self.failure_prone),
                "search": self.search.as_dict()}


@dataclass
class SubtaskRun:
    node_id: str
    subtask: str
    ok: bool
    actions: list[str]
    tried: int
    valid: int
    reason: str
    expansions: list[dict] = field(default_factory=list)
    tries: list[dict] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)  # expansions and tries interleaved (`astar.SearchTrace`)

    def summary(self) -> dict:
        return {"id": self.node_id, "subtask": self.subtask, "ok": self.ok, "actions": self.actions,
                "tried": self.tried, "valid": self.valid, "reason": self.reason}


@dataclass
class TTAResult:
    success: bool
    gcr: float
    exec_rate: float
    plans: list[list[str]]
    targets: list[str]  # failure-prone node ids (of the constructed tree)
    tree: dict  # the expanded tree, JSON form
    runs: list[SubtaskRun]  # one per visit, in order
    status: str  # Alg. 3's verdict on the tree
    rejected_lines: int  # LLM output lines that did not parse
    final_state: Any = None

    @property
    def actions(self) -> list[str]:
        return [a for run in self.runs for a in run.actions]

    def summary(self) -> dict:
        return {"success": self.success, "gcr": self.gcr, "exec": self.exec_rate, "status": self.status,
                "plans": self.plans, "targets": self.targets, "tree": self.tree,
                "visits": [{"id": r.node_id, "subtask": r.subtask, "ok": r.ok} for r in self.runs],
                "subtasks": [r.summary() for r in self.runs], "actions": self.actions,
                "rejected_lines": self.rejected_lines}


def propose_plans(llm: LLM, goal: str, observation: str, config: TTAConfig, seed: int) -> tuple[list[list[str]], int]:
    """TTA* Sec. III-A: one plan per planner style; returns the plans and the count of unparseable lines."""
    plans, rejected = [], 0
    for style in config.styles:
        request = LLMRequest(prompts.plan_prompt(goal, observation, style), "plan", 1, config.plan_temperature, seed)
        parsed = parse_plan(llm.complete(request).texts[0])
        plans.append(parsed.items)
        rejected += len(parsed.rejected)
    return plans, rejected


def alternatives_proposer(llm: LLM, goal: str, config: TTAConfig, seed: int,
                          counter: list[int]) -> Callable[[Node], Sequence[Sequence[str]]]:
    """Alg. 2 l.5 LLM.Generate(target_node): alternative locations, each continuing with the rest of the trunk."""
    def propose(target: Node) -> list[list[str]]:
        messages = prompts.alternatives_prompt(goal, target.subtask, leftmost_path(target), config.alternatives)
        parsed = parse_alternatives(llm.complete(LLMRequest(messages, "alternatives", 1, config.plan_temperature,
                                                            seed)).texts[0])
        counter[0] += len(parsed.rejected)
        return parsed.items[: config.alternatives]
    return propose


def run_tta(goal: str, world: HouseholdWorld, state: Any, llm: LLM, index: ExpertIndex, seed: int = 0,
            config: TTAConfig = TTAConfig(), evaluation: Evaluation | None = None) -> TTAResult:
    """One TTA* episode from ``state``; returns the metrics and the whole trace.

    ``evaluation`` orders each subtask's open list (default: TTA*'s f = g + h; Table II's
    ablations pass their own, see `reference.baselines`).
    """
    plans, rejected = propose_plans(llm, goal, world.observation_text(state), config, seed)
    root = order_by_agreement(construct(plans), plans)  # Alg. 1, then the trunk by agreement (D9)
    is_failure_prone = located_subtask_rule(config.failure_prone)
    targets: list[Node] = []
    find_failures(root, targets, is_failure_prone)
    target_ids = ids_of(targets)
    counter = [rejected]
    expand(root, is_failure_prone, alternatives_proposer(llm, goal, config, seed, counter))  # Alg. 2
    ids = node_ids(root)
    current = [state]
    runs: list[SubtaskRun] = []

    def run_subtask(node: Node) -> bool:  # Alg. 3 l.4 AStarExecute(node)
        try:
            result = astar_search(world, llm, index, goal, node.subtask, current[0], seed, config.search, evaluation)
        except UnreadableSubtask as exc:  # the world cannot read this subtask: the node fails (G2)
            runs.append(SubtaskRun(ids[id(node)], node.subtask, False, [], 0, 0, f"invalid subtask: {exc}"))
            return False
        counter[0] += result.rejected_lines
        if result.success:
            current[0] = result.state  # D3: the world keeps what was done
        runs.append(SubtaskRun(ids[id(node)], node.subtask, result.success, result.actions, result.tried,
                               result.valid, result.reason, result.expansions, result.tries, result.events))
        return result.success

    if root.is_leaf:
        status = Status.FAILURE  # G5: no planner proposed a subtask; nothing was done
    else:
        status = execute_loop(root, run_subtask).status  # Alg. 3
    satisfied, total = world.goal_status(current[0])
    tried = sum(r.tried for r in runs)
    valid = sum(r.valid for r in runs)
    return TTAResult(metrics.success(satisfied, total), metrics.goal_condition_rate(satisfied, total),
                     metrics.execution_rate(valid, tried), plans, target_ids, tree_to_json(root), runs,
                     status.value, counter[0], current[0])
