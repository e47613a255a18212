"""Format examples: one worked answer in a purpose's grammar, on a different task, for a measurement.

`with_format_example(request)` appends to the request's last user message a short example answer
in the grammar docs/porting.md defines for the purpose (the same grammar the parser reads), for a
task the benchmarks never pose ("put the cup in the sink", "wash the mug"), so the example shows the
format and not the answer. `lhref corpus collect --format-examples` sends requests changed this way
and records them as they were sent (a different request, so a different key): the corpus then holds
the same requests with and without an example, and `lhref corpus rates` compares them.

The benchmarks' prompts do not carry these examples; this module exists to decide whether they
should (docs/benchmarks.md, "Parse rates on the corpus of real answers"). Household purposes only:
the DAHLIA prompts already hold worked examples (the curriculum and the LMPs' own).
"""

from __future__ import annotations

from dataclasses import replace

from reference.llm import LLMRequest

INTRO = "For example, for a different task ({task}), an answer in this format is:\n"

# purpose -> (the example's task, its answer). Every answer parses with the purpose's parser
# (tests/test_parse_corpus.py checks it), and none names a room, object or id of a benchmark task
# that the request's own observation would give.
EXAMPLES: dict[str, tuple[str, str]] = {
    "plan": ("Goal: Put the cup in the sink.",
             "Navigate(kitchen)\nAcquire(cup, kitchen_table)\nPlace(cup, sink)"),
    "alternatives": ("Subtask: Acquire(cup, kitchen_table); rest of the plan: Place(cup, sink)",
                     "Acquire(cup, kitchen_counter)\nPlace(cup, sink)\n\nAcquire(cup, dishwasher)\nPlace(cup, sink)"),
    "propose_actions": ("Subtask: Navigate(kitchen), seeing kitchen (11)", "[Walk] <kitchen> (11)"),
    "future": ("Subtask: Place(cup, sink), next action [Walk] <sink> (4)", "[PutIn] <cup> (8) <sink> (4)"),
    "cot_plan": ("Goal: Put the cup in the sink, seeing cup (8) and sink (4)",
                 "The goal needs the cup inside the sink; I can see both.\nPlan:\n[Walk] <cup> (8)\n[Grab] <cup> (8)\n"
                 "[Walk] <sink> (4)\n[PutIn] <cup> (8) <sink> (4)"),
    "program": ("Goal: Put the apple in the fridge, seeing fridge (5) but not the apple",
                "# put apple in fridge\n[Walk] <fridge> (5)\nassert close to <fridge> (5) else: [Walk] <fridge> (5)\n"
                "[Open] <fridge> (5)\nCONTINUE"),
    "program_replan": ("Goal: Put the apple in the fridge, stopped at CONTINUE, now seeing apple (9)",
                       "# put apple in fridge\n[Walk] <apple> (9)\nassert close to <apple> (9) else: [Walk] <apple> (9)\n"
                       "[Grab] <apple> (9)\n[Walk] <fridge> (5)\n[PutIn] <apple> (9) <fridge> (5)"),
    "goal_conditions": ("Goal: Put the cup in the sink and switch on the tv.", "INSIDE(cup, sink)\nSTATE(tv, ON)"),
    "object_locations": ("Not seen yet: cup, fridge",
                         "cup: inside kitchen_cabinet 40, on kitchen_table 20\nfridge: in kitchen 5\nopens: fridge"),
}


def example_text(purpose: str) -> str:
    task, answer = EXAMPLES[purpose]
    return "\n" + INTRO.format(task=task) + answer + "\n"


def with_format_example(request: LLMRequest) -> LLMRequest:
    """``request`` with its purpose's example appended to the last user message (KeyError: no example)."""
    text = example_text(request.purpose)
    messages = list(request.messages)
    last = max(i for i, m in enumerate(messages) if m.role == "user")
    messages[last] = replace(messages[last], content=messages[last].content.rstrip("\n") + "\n" + text)
    return replace(request, messages=tuple(messages))
