"""LLM-MCTS (Zhao et al. 2023, "Large Language Models as Commonsense Knowledge for Large-Scale Task
Planning"; as a TTA* baseline, Sec. IV-B): MCTS over low-level actions whose world model and policy
prior both come from the LLM.

    "LLM-MCTS uses the LLM as a commonsense world model (a belief over object locations) and as a
    heuristic policy" (Zhao et al. Sec. 4); "LLM-MCTS, a tree-search-based method, also performs
    holistic replanning" (TTA* Sec. IV-B).

One episode, as Zhao et al. built it:
1. The agent reads the goal once (`goal_conditions` request): the conditions it will reward and
   stop on. It never sees the true goal predicates.
2. Before each real action it asks the LLM where the things its goal names but it has not seen
   are likely to be (`object_locations` request, conditioned on what it has seen; asked again only
   when that set or the rooms visited change), and runs `SIMULATIONS` simulations. Each simulation
   samples a world from that belief and its memory (`belief.sample_world`, root sampling),
   descends the tree by PUCT Q + C_PUCT * P * sqrt(N) / (1 + N(a)), replaying the path's actions in
   its sampled world (simulated attempts); a node not yet expanded asks the LLM for k actions on the
   sampled world's observation (`propose_actions` with the whole goal, P = share of samples). The
   value of a node is the share of the agent's goal conditions its sampled state satisfies.
3. The most visited root action among those executable in some sampled world is the only one sent to
   the real world (an action the real world refused is not chosen again from the same observation); what the agent then
   observes updates its memory. The tree is not kept: its deeper nodes were expanded on imagined
   things (ids of furniture it has not seen), which the real world would refuse. The episode ends when its memory shows every condition it read
   (its own judgement that it is done), or on a budget.
Simulated attempts run on the agent's belief world, handed in as ``simulator`` (the symbolic
executor applied to the agent's own scene document); the true world sees only real actions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from reference import prompts
from reference.baselines.belief import Memory, known_world, parse_belief, parse_conditions, sample_world
from reference.baselines.episode import Budget, Episode
from reference.baselines.llm_mcts_prompts import belief_prompt, goal_conditions_prompt
from reference.llm import LLM, LLMRequest
from reference.parsing import parse_action
from reference.rng import seeded_rng

SIMULATIONS = 4  # simulations per real action (not given in TTA*)
C_PUCT = 1.0  # exploration constant of PUCT
CANDIDATES = 3  # LLM samples per expansion: the same k as TTA*'s A* (Sec. IV-B)
TEMPERATURE = 0.8  # the same sampling temperature as TTA*'s proposals
MAX_STEPS = 40  # real actions per task; a whole hard task takes 10-30


@dataclass(frozen=True)
class MCTSConfig:
    simulations: int = SIMULATIONS
    c_puct: float = C_PUCT
    candidates: int = CANDIDATES
    temperature: float = TEMPERATURE
    max_steps: int = MAX_STEPS

    def as_dict(self) -> dict:
        return {"simulations": self.simulations, "c_puct": self.c_puct, "candidates": self.candidates,
                "temperature": self.temperature, "max_steps": self.max_steps}


@dataclass(eq=False)
class TreeNode:
    priors: dict[str, float] = field(default_factory=dict)
    children: dict[str, "TreeNode"] = field(default_factory=dict)
    worked: dict[str, int] = field(default_factory=dict)  # simulations in which the action was executable
    refused: dict[str, int] = field(default_factory=dict)  # simulations in which it was not
    visits: dict[str, int] = field(default_factory=dict)
    totals: dict[str, float] = field(default_factory=dict)
    expanded: bool = False


class _Agent:
    """The episode's agent-side state: its goal reading, memory and belief."""

    def __init__(self, goal, llm, simulator, seed, config, ep) -> None:
        self.goal, self.llm, self.sim, self.seed, self.config, self.ep = goal, llm, simulator, seed, config, ep
        self.memory = Memory()
        self.conditions = []
        self.belief = None
        self._belief_key = None
        self.failed: set = set()  # (observation, action) the real world refused: not chosen again there

    def call(self, messages, purpose, n, temperature):
        self.ep.llm_calls += 1
        return self.llm.complete(LLMRequest(messages, purpose, n, temperature, self.seed)).texts

    def read_goal(self) -> None:
        self.conditions = parse_conditions(self.call(goal_conditions_prompt(self.goal), "goal_conditions", 1, 0.0)[0])

    def unseen(self) -> list[str]:
        known = self.memory.classes()
        names = [c.obj for c in self.conditions if c.obj] + [c.target for c in self.conditions]
        return sorted({n for n in names if n not in known})

    def update_belief(self) -> None:
        unseen = self.unseen()
        key = (tuple(unseen), tuple(sorted(self.memory.visited)))
        if key == self._belief_key and self.belief is not None:
            return
        self._belief_key = key
        if not unseen:
            self.belief = parse_belief("")
            return
        text = self.call(belief_prompt(self.goal, self.memory.text(), unseen), "object_locations", 1, 0.0)[0]
        self.belief = parse_belief(text)

    def satisfied(self, state) -> float:
        if not self.conditions:
            return 1.0
        return self.sim.satisfied(state, self.conditions) / len(self.conditions)

    def done(self) -> bool:
        """Its judgement on what it has observed: every condition it read holds in its memory."""
        return self.satisfied(self.sim.load(known_world(self.memory))) >= 1.0


def run_llm_mcts(goal: str, world, state: Any, llm: LLM, seed: int = 0, config: MCTSConfig = MCTSConfig(),
                 budget: Budget = Budget(), simulator=None) -> dict:
    """One LLM-MCTS episode from ``state``; ``simulator`` executes actions on the agent's belief worlds."""
    if simulator is None:
        raise ValueError("LLM-MCTS needs a simulator for its belief worlds")
    ep = Episode(state, budget)
    agent = _Agent(goal, llm, simulator, seed, config, ep)
    agent.memory.update(world.observation_text(state))
    if not ep.can_call():
        ep.reason = "LLM call budget spent"
        return ep.result(world)
    agent.read_goal()
    while True:
        if agent.done():
            ep.reason = "the agent judges the goal done"
            break
        if len(ep.history) >= config.max_steps or not ep.can_act():
            ep.reason = "action budget spent"
            break
        if not ep.can_call():
            ep.reason = "LLM call budget spent"
            break
        agent.update_belief()
        root = TreeNode()  # a fresh tree: its root actions are proposed on what the agent sees now
        for i in range(config.simulations):
            if not ep.can_call() and not root.expanded:
                break
            rng = seeded_rng("llm-mcts-belief", seed, len(ep.history), i)
            simulate(agent, root, simulator.load(sample_world(agent.memory, agent.belief, agent.conditions, rng)),
                     ep.history)
        here = world.observation_text(ep.state)
        visited = [a for a in root.priors if root.worked.get(a, 0) > 0 and (here, a) not in agent.failed]
        if not visited:
            ep.reason = "no action proposed"
            break
        action = max(visited, key=lambda a: (root.visits[a], -list(root.priors).index(a)))  # ties: first proposed
        ok, _ = ep.act(world, action)  # the only action that reaches the real world
        if not ok:
            agent.failed.add((here, action))
        ep.trace.append({"action": action, "visits": dict(root.visits), "ok": ok})
        agent.memory.update(world.observation_text(ep.state))
    return ep.result(world)


def simulate(agent: _Agent, root: TreeNode, state, history: list[str]) -> None:
    """One simulation in one sampled world: select by PUCT, expand one node with the LLM, back the value up."""
    path: list[tuple[TreeNode, str]] = []
    node, depth_history = root, list(history)
    while True:
        value = agent.satisfied(state)
        if value >= 1.0:
            break
        if not node.expanded:
            if agent.ep.can_call():
                expand(agent, node, state, depth_history)
            break
        banned = {a for o, a in agent.failed if o == agent.sim.observation_text(state)} if node is root else set()
        action = select(node, agent.config.c_puct, banned)
        if action is None:
            break
        path.append((node, action))
        ok, new_state, _ = agent.sim.attempt(state, action)
        counts = node.worked if ok else node.refused
        counts[action] = counts.get(action, 0) + 1
        if not ok:
            value = 0.0  # invalid in this sampled world
            break
        state = new_state
        depth_history.append(action)
        node = node.children.setdefault(action, TreeNode())
    for parent, action in path:
        parent.visits[action] = parent.visits.get(action, 0) + 1
        parent.totals[action] = parent.totals.get(action, 0.0) + value


def select(node: TreeNode, c_puct: float, banned=frozenset()) -> str | None:
    """PUCT over the node's proposed actions, leaving out those that failed in every sampled world
    tried so far and those the real world refused here; ties: first proposed."""
    return puct_choice(node, c_puct, lambda action: action in banned or (node.refused.get(action, 0)
                                                                          and not node.worked.get(action, 0)))


def puct_choice(node, c_puct: float, skip) -> str | None:
    """argmax over ``node.priors`` not ``skip``ped of Q + c_puct * P * sqrt(N + 1) / (1 + n); ties: first proposed."""
    total = sum(node.visits.values())
    best, best_score = None, -math.inf
    for action, prior in node.priors.items():
        if skip(action):
            continue
        n = node.visits.get(action, 0)
        q = node.totals.get(action, 0.0) / n if n else 0.0
        score = q + c_puct * prior * math.sqrt(total + 1) / (1 + n)
        if score > best_score:
            best, best_score = action, score
    return best


def expand(agent: _Agent, node: TreeNode, state, history: list[str]) -> None:
    """The LLM as prior policy: k samples of the next action for the whole goal on the sampled world."""
    config = agent.config
    messages = prompts.propose_actions_prompt(agent.goal, agent.goal, agent.sim.observation_text(state), history)
    agent.ep.expansions += 1
    votes: dict[str, int] = {}
    for text in agent.call(messages, "propose_actions", config.candidates, config.temperature):
        action, _ = parse_action(text)
        if action is not None:
            votes[action] = votes.get(action, 0) + 1
    node.priors = {a: v / config.candidates for a, v in votes.items()}
    node.expanded = True
