"""LLM-MCTS's two extra prompts (Zhao et al. 2023): the goal read into conditions, and the belief
over where unseen things are. Plain text in labelled sections, like every other prompt."""

from __future__ import annotations

from collections.abc import Sequence

from reference.llm import Message, chat

WORLD_MODEL_SYSTEM = ("You are the commonsense world model of a household robot. You know where things "
                      "usually are in a home.")


def goal_conditions_prompt(goal: str) -> tuple[Message, ...]:
    """The agent's own reading of the goal: the conditions it rewards and stops on."""
    user = (f"Goal: {goal}\n"
            "Write the conditions that hold once the goal is done, one per line, each as INSIDE(object, "
            "container), ON(object, surface) or STATE(appliance, ON), with class names as in "
            "kitchen_table.")
    return chat(WORLD_MODEL_SYSTEM, user)


def belief_prompt(goal: str, memory: str, unseen: Sequence[str]) -> tuple[Message, ...]:
    """Zhao et al.'s LLM belief: likely places of the things not yet seen, given what was seen."""
    user = (f"Goal: {goal}\n"
            f"Seen so far:\n{memory}\n"
            f"Not seen yet: {', '.join(unseen)}\n"
            "For each thing not seen yet, say where it probably is, with relative weights: an object as "
            "'plate: inside kitchen_cabinet 50, on kitchen_table 15', a piece of furniture as "
            "'dishwasher: in kitchen 3, in dining_room 1'. Then one line 'opens: ...' naming the furniture "
            "among them that opens.")
    return chat(WORLD_MODEL_SYSTEM, user)
