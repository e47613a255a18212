"""Every DAHLIA prompt template (DAHLIA Appendix A; Sec. III-B, III-C, III-D). The `dahlia.prompt` vectors pin them.

The TTA* templates live in `reference/prompts.py`; DAHLIA's are kept here so each
module holds one paper's prompts. The planner prompt has Appendix A's sections in
its order: Existing Method Explanations (generated from the callables'
signatures and docstrings, so the prompt and the code cannot drift), Orientations
in the Coordinate System, General Requirements, Task Examples (ordered by the
caller), Feedback (Sec. III-D, only when there is some), Current Task.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence

from reference.quoting import quote_list

RULE = "# " + "-" * 40

# Appendix A, "Orientations in the Coordinate System".
AXES = ("left: y-    right: y+    front: x+\n"
        "rear: x-    top: z+     bottom: z-")

# Appendix A, "General Requirements" (verbatim, re-wrapped): the rules, then the chain-of-thought guidance,
# which DAHLIA (random) omits (Sec. IV: "omits CoT guidance").
REQUIREMENTS_RULES = (
    "You are writing Python code for robot manipulation, refer to the code style in the examples below. "
    "You can use the existing APIs above, you must NOT import other packages. Our coordinate system is 3D "
    "cartesian system, but still pay attention to the orientations. Object sizes are important in some tasks as "
    "they determine object positions, so remember to get them in advance. When you are not sure about objects or "
    "positions, you had better use parse_obj_name() and parse_position(), and clarify your return format demand.")
COT_GUIDANCE = (
    "The examples below are ordered from simple to complex; use them as a curriculum to infer reusable planning "
    "patterns, and reason step-by-step (in comments) to adapt these patterns to the current task rather than "
    "copying code verbatim.")
GENERAL_REQUIREMENTS = REQUIREMENTS_RULES + " " + COT_GUIDANCE


def general_requirements(cot: bool = True) -> str:
    return GENERAL_REQUIREMENTS if cot else REQUIREMENTS_RULES

# Appendix A, the reporter's requirements (verbatim, re-wrapped): its own opening and closing sentences around
# "...(same instruction as planner)...", which we fill with the planner's General Requirements.
REPORTER_INTRO = ("You are judging whether the task is completed based on the given snapshots before and after "
                  "planning execution. Refer to the code examples below.")
REPORTER_FEEDBACK = ("If you find the task is not complete, provide additional feedback for replanning. This should "
                     "involve: objects to operate, the positions, the actions to take, and the target to achieve.")
REPORTER_SCHEMA = (
    'Answer with one JSON object: {"success": true|false, "residuals": [{"object": <object name>, '
    '"location": [x, y, z], "action": <one of stacked, put, moved, placed, uncovered>, "target": <object name, '
    'area name or [x, y, z]>}]}. Judge only what the snapshots show; an object you cannot see is unknown.')

# CaP (Liang et al.) prompts carry no rules section: the API, then examples, then the task.
CAP_HEADER = "# Python robot manipulation code. Use only the functions below; do not import anything."


def section(title: str, body: str) -> str:
    return f"{RULE}\n# {title}\n{RULE}\n{body.rstrip()}\n"


def method_explanation(name: str, function: Callable) -> str:
    """One entry of "Existing Method Explanations": the signature line, then the docstring as comments.

    The API's docstrings open with their own signature line (``get_obj_pos(obj) -> list``);
    when a docstring does not, the signature comes from `inspect.signature`.
    """
    try:
        fallback = name + str(inspect.signature(function))
    except (TypeError, ValueError):
        fallback = name + "(...)"
    return explain(name, inspect.getdoc(function) or "", fallback)


def explain(name: str, doc: str, fallback: str) -> str:
    """The text of one entry from a (dedented) docstring; `dahlia.prompt` vectors give ``doc`` directly."""
    lines = doc.splitlines()
    if lines and lines[0].startswith(name + "("):
        head, rest = lines[0], lines[1:]
    else:
        head, rest = fallback, lines
    return "\n".join([head] + [f"    # {line}".rstrip() for line in rest if line.strip()])


def explain_all(docs: Mapping[str, str]) -> str:
    """Appendix A's first section from plain docstrings, in name order (what a port computes)."""
    return "\n".join(explain(name, docs[name], name + "(...)") for name in sorted(docs))


def method_explanations(callables: Mapping[str, Callable]) -> str:
    """Appendix A's first section, in name order (stable for the vectors)."""
    return "\n".join(method_explanation(name, callables[name]) for name in sorted(callables))


def examples_block(examples: Sequence[tuple[str, str]]) -> str:
    """Numbered examples as Appendix A shows them: '# i. <title>' then the example code."""
    parts = [f"# {i}. {title}\n{code.rstrip()}" for i, (title, code) in enumerate(examples, start=1)]
    return "\n\n".join(parts) if parts else "# (no examples)"


def current_task(object_names: Sequence[str], instruction: str) -> str:
    """The task the planner must solve, written as the examples are: the objects line (`quote_list`), then the
    instruction."""
    return f"objects = {quote_list(object_names)}\n# {instruction}"


def feedback_block(feedback: Sequence[str]) -> str:
    return "\n".join(f"# {line}" for line in feedback)


def planner_prompt(api_doc: str, examples: Sequence[tuple[str, str]], object_names: Sequence[str],
                   instruction: str, feedback: Sequence[str] = (), previous_code: str = "", cot: bool = True) -> str:
    """DAHLIA Appendix A: the planner prompt, sections in the paper's order. Replanning (Sec. III-D: the planner
    "refine[s] its actions"): the previous episode's code plan, then the feedback of every earlier episode."""
    parts = [section("Existing Method Explanations", api_doc),
             section("Orientations in the Coordinate System", AXES),
             section("General Requirements", general_requirements(cot)),
             section("Task Examples", examples_block(examples))]
    if previous_code.strip():
        parts.append(section("Code Plan of the Previous Episode", previous_code))
    if feedback:
        parts.append(section("Feedback from the Previous Episodes", feedback_block(feedback)))
    parts.append(section("Current Task", current_task(object_names, instruction)))
    return "\n".join(parts)


def cap_prompt(api_doc: str, examples: Sequence[tuple[str, str]], object_names: Sequence[str],
               instruction: str) -> str:
    """DAHLIA Sec. IV's CaP baseline: the API and randomly ordered examples, no rules, no axes, no feedback."""
    return "\n".join([CAP_HEADER, api_doc.rstrip(), "", examples_block(examples), "",
                      current_task(object_names, instruction), ""])


def reporter_prompt(api_doc: str, examples: Sequence[tuple[str, str]], instruction: str, code: str, execution: str,
                    before: str, after: str, cot: bool = True) -> str:
    """DAHLIA Sec. III-D + Appendix A: "basically the same structure" as the planner's, except the inputs
    (instruction, plan, paired observations) and the requirements."""
    requirements = "\n".join([REPORTER_INTRO, general_requirements(cot), REPORTER_FEEDBACK, REPORTER_SCHEMA])
    return "\n".join([
        section("Existing Method Explanations", api_doc),
        section("Orientations in the Coordinate System", AXES),
        section("Requirements", requirements),
        section("Task Examples", examples_block(examples)),
        section("Task Instruction", instruction),
        section("Executed Code Plan", code or "(no code)"),
        section("Execution Result", execution),
        section("Observation Before Execution", before),
        section("Observation After Execution", after),
    ])


# --------------------------------------------------------------------------- LMP prompts (DAHLIA Table II)

LMP_SYSTEM = "You are a helper language-model program of a robot planner. Answer with what is asked and nothing else."


def parse_obj_name_prompt(dsc: str, ctxt: str) -> str:
    """Table II parse_obj_name(dsc, ctxt): filter object names of the context by a description."""
    return (f"{section('Context', ctxt)}{section('Query', dsc)}"
            "# Answer with a Python literal (a list of str or one str) chosen from the context.\n")


def parse_position_prompt(dsc: str, frame_doc: str) -> str:
    """Table II parse_position(dsc): a location description to coordinates."""
    return (f"{section('Orientations in the Coordinate System', AXES)}{section('Workspace', frame_doc)}"
            f"{section('Query', dsc)}# Answer with a Python literal (a list of numbers or a list of lists).\n")


def parse_function_prompt(name: str, usage: str, api_doc: str) -> str:
    """Table II parse_function(dsc): implement a missing helper as Code as Policies does."""
    return (f"{section('Existing Method Explanations', api_doc)}"
            f"{section('Function To Write', f'{name}: used as' + chr(10) + usage)}"
            f"# Write only the Python definition `def {name}(...):` using the methods above; no imports.\n")


def parse_completion_prompt(dsc: str, ctxt: str) -> str:
    """Table II parse_completion(dsc, ctxt): is the described goal met in the context?"""
    return (f"{section('Context', ctxt)}{section('Goal', dsc)}"
            "# Answer with one JSON object as the reporter does: {\"success\": true|false, \"residuals\": [...]}.\n")
