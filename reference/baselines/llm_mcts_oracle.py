"""LLM-MCTS-oracle: the upper-bound variant of LLM-MCTS (Zhao et al. 2023; TTA* Sec. IV-B) that
simulates on snapshots of the TRUE world and rewards and stops on the TRUE goal predicates.

It is not the method of Zhao et al. (that is `reference.baselines.llm_mcts`, which simulates on
worlds sampled from the LLM's belief and rewards the agent's own reading of the goal); it is kept,
and reported apart, as an upper bound: what LLM-MCTS would reach with a perfect world model and a
perfect goal reading (docs/benchmarks.md, "Who sees what").

    "LLM-MCTS, a tree-search-based method, also performs holistic replanning" (TTA* Sec. IV-B);
    "Existing methods typically conduct a global search directly on the action space ... where each
    expansion requires expensive LLM calls" (Sec. II-B).

Before every real action the agent runs `SIMULATIONS` simulations from the current state. A
simulation descends by PUCT, Q(s,a) + C_PUCT * P(a|s) * sqrt(N(s)) / (1 + N(s,a)); at a node not
yet expanded it asks the LLM (the whole goal as the subtask, k samples) for its actions: the prior
policy P is the share of samples proposing an action; the LLM's commonsense belief over object
locations is what those samples express (open the likely container, walk to the likely room).
Actions are tried on world snapshots; the value of a node is the fraction of goal conditions its
state satisfies (the simulator's reward). The most visited valid action is executed for real and
its subtree kept (docs/spec-notes.md ("Baselines"), P7-P8).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from reference import prompts
from reference.baselines.episode import Budget, Episode
from reference.baselines.llm_mcts import MCTSConfig, puct_choice  # shared with the belief version
from reference.llm import LLM, LLMRequest
from reference.parsing import parse_action
from reference.tta import HouseholdWorld

@dataclass(eq=False)
class TreeNode:
    state: Any
    history: list[str]
    value: float  # the state's reward: goal conditions satisfied / total
    children: dict[str, TreeNode | None] = field(default_factory=dict)  # None: tried and invalid
    priors: dict[str, float] = field(default_factory=dict)
    visits: dict[str, int] = field(default_factory=dict)
    totals: dict[str, float] = field(default_factory=dict)
    expanded: bool = False


def reward(world: HouseholdWorld, state: Any) -> float:
    satisfied, total = world.goal_status(state)
    return satisfied / total if total else 0.0


def run_llm_mcts_oracle(goal: str, world: HouseholdWorld, state: Any, llm: LLM, seed: int = 0,
                 config: MCTSConfig = MCTSConfig(), budget: Budget = Budget(), real_world=None) -> dict:
    """One LLM-MCTS-oracle episode from ``state``; ``world.goal_status`` is read at every node (oracle).

    Simulation tries go to ``world`` (snapshots), the chosen actions to ``real_world`` (default: the same).
    """
    ep = Episode(state, budget)
    root = TreeNode(state, [], reward(world, state))
    while root.value < 1.0:
        if len(ep.history) >= config.max_steps or not ep.can_act():
            ep.reason = "action budget spent"
            break
        for _ in range(config.simulations):
            if not simulate(world, llm, goal, seed, config, ep, root):
                break
        valid = [a for a, child in root.children.items() if child is not None and root.visits.get(a, 0) > 0]
        if not valid:
            ep.reason = "no valid action found" if ep.expansions < budget.expansions else "expansion budget spent"
            break
        action = max(valid, key=lambda a: (root.visits[a], -list(root.children).index(a)))  # ties: first proposed
        ok, _ = ep.act(real_world or world, action)  # the real step; its snapshot result is the same
        ep.trace.append({"action": action, "visits": dict(root.visits), "ok": ok})
        root = root.children[action]
    else:
        ep.reason = "goal reached"
    return ep.result(world)


def simulate(world, llm, goal, seed, config, ep: Episode, root: TreeNode) -> bool:
    """One simulation: select by PUCT, expand one node with the LLM, back the value up. False: budget spent."""
    path: list[tuple[TreeNode, str]] = []
    node = root
    while True:
        if node.value >= 1.0:
            leaf_value = 1.0
            break
        if not node.expanded:
            if ep.expansions >= ep.budget.expansions or not ep.can_call():
                return False
            expand(world, llm, goal, seed, config, ep, node)
            leaf_value = node.value
            break
        action = select(node, config.c_puct)
        if action is None:
            leaf_value = node.value  # every proposed action is invalid here: a dead end
            break
        path.append((node, action))
        if action not in node.children:  # first visit: try it on the snapshot
            ok, new_state, _ = world.attempt(node.state, action)
            node.children[action] = TreeNode(new_state, node.history + [action], reward(world, new_state)) if ok else None
            if not ok:
                leaf_value = 0.0
                break
        node = node.children[action]
    for parent, action in path:
        parent.visits[action] = parent.visits.get(action, 0) + 1
        parent.totals[action] = parent.totals.get(action, 0.0) + leaf_value
    return True


def select(node: TreeNode, c_puct: float) -> str | None:
    """PUCT over the node's proposed actions that are not known to be invalid; ties: first proposed."""
    return puct_choice(node, c_puct, lambda action: action in node.children and node.children[action] is None)


def expand(world, llm, goal, seed, config, ep: Episode, node: TreeNode) -> None:
    """The LLM as prior policy: k samples of the next action for the whole goal; P = share of samples."""
    request = LLMRequest(prompts.propose_actions_prompt(goal, goal, world.observation_text(node.state), node.history),
                         "propose_actions", config.candidates, config.temperature, seed)
    ep.llm_calls += 1
    ep.expansions += 1
    votes: dict[str, int] = {}
    for text in llm.complete(request).texts:
        action, _ = parse_action(text)
        if action is not None:
            votes[action] = votes.get(action, 0) + 1
    node.priors = {a: v / config.candidates for a, v in votes.items()}
    node.expanded = True
