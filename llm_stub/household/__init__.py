"""The scripted household LLM (docs/llm-stub.md, household card), mirroring `worlds.household`.

    model.py        `ScriptedHouseholdLLM`: the TTA* prompts (plan, alternatives, propose_actions, future)
    baselines.py    the baselines' prompts (CoT, ProgPrompt, LLM-MCTS), with the same knowledge and errors
    error_model.py  the card's error rates, its two assumptions and one request's `Sample`
    knowledge.py    what it knows: its own location priors, kinds and phrasings (never the world's tables)
    skills.py       which action comes next for a subtask, from the prompt's observation and history
    text.py         reading the prompt's sections, observation and history
"""

from llm_stub.household.error_model import Assumptions
from llm_stub.household.model import ScriptedHouseholdLLM

__all__ = ["Assumptions", "ScriptedHouseholdLLM"]
