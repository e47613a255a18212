"""The subtask label real models echo from the prompts ("Subtask: Acquire(mug, kitchen_table)").

SmolLM2-135M's answers to alternatives requests (tests/corpus/) repeat the prompt's ``Subtask:``
field before a well-formed subtask; a person reads that line as the subtask. The rule is exact:
``Subtask:`` or ``subtask:`` after the optional bullet, nothing else.
"""

from reference.parsing import parse_alternatives, parse_plan


def test_the_subtask_label_is_accepted_in_its_two_spellings():
    parsed = parse_plan("Subtask: Acquire(toothbrush, bathroom_cabinet)\n- subtask: Open(fridge)\n2. Subtask:Close(fridge)")
    assert parsed.items == ["Acquire(toothbrush, bathroom_cabinet)", "Open(fridge)", "Close(fridge)"]
    assert parsed.rejected == []


def test_other_labels_and_spellings_are_still_rejected():
    lines = ["SUBTASK: Open(fridge)", "Other tasks: Acquire(toothbrush)", "Subtasks: Open(fridge)",
             "Subtask: open the fridge", "Subtask:"]
    parsed = parse_plan("\n".join(lines))
    assert parsed.items == [] and parsed.rejected == lines


def test_a_labelled_alternative_is_one_alternative():
    text = "Subtask: Acquire(mug, kitchen_table)\nPlace(mug, sink)\n\nSubtask: Acquire(mug, cabinet)\nPlace(mug, sink)"
    assert parse_alternatives(text).items == [["Acquire(mug, kitchen_table)", "Place(mug, sink)"],
                                              ["Acquire(mug, cabinet)", "Place(mug, sink)"]]
