"""The agent's simulator for belief worlds (LLM-MCTS, global A*'s own stopping test): the symbolic
executor applied to a scene document the agent built itself (`reference.baselines.belief`).

It knows nothing of the task: it loads the agent's document, executes script lines on it, renders
the same observation text the real world renders, and counts how many of the agent's own goal
conditions a state satisfies (class level, as the task goals are).
"""

from __future__ import annotations

from worlds.household.execute import attempt as attempt_action
from worlds.household.observation import observe_partial, render_text
from worlds.household.scene import State

from reference.baselines.belief import CHARACTER_ID


class BeliefSimulator:
    def load(self, document: dict) -> State:
        return State.from_dict(document, CHARACTER_ID)

    def attempt(self, state: State, action: str):
        return attempt_action(state, action)

    def observation_text(self, state: State) -> str:
        graph = state.graph
        rooms = sorted((graph.nodes[r].class_name, r) for r in graph.rooms)
        return render_text(observe_partial(state)) + "\nrooms: " + "; ".join(f"{n} ({i})" for n, i in rooms)

    def satisfied(self, state: State, conditions) -> int:
        return sum(_holds(state, c) for c in conditions)


def _holds(state: State, condition) -> bool:
    targets = set(state.nodes_of_class(condition.target))
    if condition.relation == "STATE":
        return any(state.has_state(t, condition.state) for t in targets)
    held = set(state.held())
    return any(n not in held and targets & set(state.targets(n, condition.relation))
               for n in state.nodes_of_class(condition.obj))
