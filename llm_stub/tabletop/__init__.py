"""The scripted tabletop LLM (docs/llm-stub.md, tabletop card), mirroring `worlds.tabletop`.

    model.py             `ScriptedTabletopLLM`: code plans, the LMPs' answers and the reporter, by purpose
    tasks.py, plans.py   what it knows of the tasks and how it writes a plan (with its slips)
    adapt.py             how the prompt's examples shape the slips (it adapts the most similar example)
    repair.py            a repair plan from the previous code and the feedback
    reporter.py          the reporter's verdict from the before and after images (vision.py perceives)
    kitchen.py           the CALVIN / Franka Kitchen subtasks (kitchen_reporter.py, kitchen_vision.py)
"""

from llm_stub.tabletop.model import Mechanism, ScriptedTabletopLLM

__all__ = ["Mechanism", "ScriptedTabletopLLM"]
