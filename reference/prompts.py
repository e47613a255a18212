"""Every TTA* prompt template. Templates are part of the spec: the `tta.*` and `astar.*` vectors pin them.

Each builder returns the chat messages of one request. Prompts are plain text in
labelled sections (``Goal:``, ``Observation:``, ...), the way an LLM is usually
prompted; the scripted LLM reads those sections, as a real model would, and
nothing else.
"""

from __future__ import annotations

from collections.abc import Sequence

from reference.llm import Message, chat

SUBTASK_VOCABULARY = """\
Navigate(place)            walk to a room or to an object
Acquire(object, location)  take the object from where it is (a container, a surface or a room)
Place(object, target)      put the held object on or into the target
Open(object)               open a container or a door
Close(object)              close it
SwitchOn(object)           switch an appliance on
SwitchOff(object)          switch it off"""

# TTA* Sec. III-A: "We use the LLM to act as multiple planners with different styles."
PLANNER_STYLES = {
    "direct": "Write the shortest plan that reaches the goal.",
    "thorough": "Write a careful plan: go to each place before acting there and close what you open.",
    "search-first": "Write a plan that first looks for each object where it is most likely to be.",
}

PLANNER_SYSTEM = ("You are a household task planner for a robot in a home. You decompose a goal into "
                  "high-level subtasks written in a fixed format.")

ACTOR_SYSTEM = ("You control a robot in a home through script actions such as [Walk] <kitchen> (11), "
                "[Open] <fridge> (45), [Grab] <plate> (12), [PutIn] <plate> (12) <dishwasher> (7). "
                "Objects are written <class> (id) as they appear in the observation.")


def _history_block(history: Sequence[str]) -> str:
    return "\n".join(history) if history else "(none)"


def plan_prompt(goal: str, observation: str, style: str) -> tuple[Message, ...]:
    """TTA* Sec. III-A plan proposal, one planner style per request."""
    user = (f"Goal: {goal}\n"
            f"Observation:\n{observation}\n"
            f"Style: {PLANNER_STYLES[style]}\n"
            f"Subtasks:\n{SUBTASK_VOCABULARY}\n"
            "Write the plan as one subtask per line and nothing else.")
    return chat(PLANNER_SYSTEM, user)


def alternatives_prompt(goal: str, subtask: str, rest_of_plan: Sequence[str], count: int) -> tuple[Message, ...]:
    """TTA* Sec. III-A expansion: 'The LLM is then used to infer alternative locations for the target object.'"""
    rest = "\n".join(rest_of_plan) if rest_of_plan else "(nothing: this is the last subtask)"
    user = (f"Goal: {goal}\n"
            f"Subtask: {subtask}\n"
            f"Rest of the plan:\n{rest}\n"
            f"The object may not be where this subtask looks for it. Give up to {count} other likely "
            "locations. For each, write the alternative subtask followed by the rest of the plan, one "
            "subtask per line, and separate the alternatives with a blank line.")
    return chat(PLANNER_SYSTEM, user)


def propose_actions_prompt(goal: str, subtask: str, observation: str, history: Sequence[str]) -> tuple[Message, ...]:
    """TTA* Sec. III-B: 'Given the current observation and action history, the LLM proposes a set of candidate actions.'"""
    user = (f"Goal: {goal}\n"
            f"Subtask: {subtask}\n"
            f"Observation:\n{observation}\n"
            f"Actions so far:\n{_history_block(history)}\n"
            "Write the next action as one script line.")
    return chat(ACTOR_SYSTEM, user)


def future_prompt(goal: str, subtask: str, observation: str, history: Sequence[str], action: str) -> tuple[Message, ...]:
    """TTA* Eq. 7: LLM(obs(s_n), a, G), a sampled sequence of the actions still needed after ``action``."""
    user = (f"Goal: {goal}\n"
            f"Subtask: {subtask}\n"
            f"Observation:\n{observation}\n"
            f"Actions so far:\n{_history_block(history)}\n"
            f"Next action: {action}\n"
            "After this action, which actions are still needed to finish the subtask? Write them as "
            "script lines, one per line, or write DONE if none are needed.")
    return chat(ACTOR_SYSTEM, user)


# =============================================================================================
# Baseline prompts (TTA* Sec. IV-B baselines). Not used by TTA*; the `baselines.*` vectors pin them.
# =============================================================================================

SCRIPT_PLAN_RULES = ("Objects are written <class> (id) as they appear in the observation; you do not know the ids of "
                     "objects you cannot see. If the plan needs something you cannot see yet, write the actions up "
                     "to the point where you will see it (walk to the room, open the container) and end with the "
                     "line CONTINUE. If the goal will hold after your plan, end without CONTINUE.")


def cot_plan_prompt(goal: str, observation: str, history: Sequence[str], failure: str = "") -> tuple[Message, ...]:
    """CoT (Wei et al. 2022) as TTA* Sec. IV-B runs it: reason step by step, then the whole plan in one pass.

    ``failure`` names the step where the previous plan failed (global replanning), if it did.
    """
    user = (f"Goal: {goal}\n"
            f"Observation:\n{observation}\n"
            f"Actions so far:\n{_history_block(history)}\n"
            + (f"The previous plan failed at: {failure}\n" if failure else "")
            + f"{SCRIPT_PLAN_RULES}\n"
            "Let's think step by step about what the goal needs, then write the whole plan after a line "
            "'Plan:', one script line per line.")
    return chat(ACTOR_SYSTEM, user)


# ProgPrompt (Singh et al. 2023): a program with a comment per goal part and assertions with recovery actions.
PROGRAM_EXAMPLE = """\
# put cup in sink
[Walk] <cup> (8)
assert close to <cup> (8) else: [Walk] <cup> (8)
[Grab] <cup> (8)
[Walk] <sink> (4)
assert close to <sink> (4) else: [Walk] <sink> (4)
[PutIn] <cup> (8) <sink> (4)"""


def program_prompt(goal: str, observation: str, history: Sequence[str]) -> tuple[Message, ...]:
    """ProgPrompt (Singh et al. 2023): a program-style plan, one comment per part of the goal, assertions before acting."""
    user = (f"Goal: {goal}\n"
            f"Observation:\n{observation}\n"
            f"Actions so far:\n{_history_block(history)}\n"
            f"{SCRIPT_PLAN_RULES}\n"
            "Write the plan as a program: a comment line '# ...' for each part of the goal, script lines, and "
            "before an action an assertion 'assert close to <class> (id) else: <recovery script line>'. "
            f"An example program for 'put the cup in the sink':\n{PROGRAM_EXAMPLE}")
    return chat(ACTOR_SYSTEM, user)


def program_replan_prompt(goal: str, observation: str, history: Sequence[str], remaining: Sequence[str],
                          failure: str) -> tuple[Message, ...]:
    """ProgPrompt local replanning: rewrite the program from the failure point; the remaining parts are kept."""
    user = (f"Goal: {goal}\n"
            f"Observation:\n{observation}\n"
            f"Actions so far:\n{_history_block(history)}\n"
            f"Stopped at: {failure}\n"
            f"Remaining program:\n" + "\n".join(remaining) + "\n"
            f"{SCRIPT_PLAN_RULES}\n"
            "Continue the program from this point: write the remaining parts again, each '# ...' comment "
            "followed by its script lines and assertions.")
    return chat(ACTOR_SYSTEM, user)
