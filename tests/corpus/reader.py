"""The reader's label: would a person read an answer as a valid answer for its purpose?

The rules are those of tests/corpus/README.md ("The reader's label"), written out here so that the
label is mechanical and reproducible. They are deliberately independent of the project's parsers
(nothing here imports `reference.parsing`, `reference.dahlia` or the report parser): they say what
a person reading the request and the answer would accept, ignoring the decoration a person skips
over (list markers, "Step 1:", markdown emphasis and back-quotes, a leading label such as
"Subtask:" or "Answer:", a final period, prose before or after the answer). Whether the answer is a
*good* plan is not asked: that is the benchmark's score, not the format's.

``python tests/corpus/reader.py`` writes tests/corpus/reader_labels.json, one row per answer of every
corpus file, in corpus order: file, call, sample, purpose, the label and the rule that decided it.
"""

from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).parent
LABELS = HERE / "reader_labels.json"

SUBTASKS = {"Navigate": 1, "Acquire": 2, "Place": 2, "Open": 1, "Close": 1, "SwitchOn": 1, "SwitchOff": 1}
PLACEHOLDERS = {"place", "object", "location", "target", "container", "surface", "appliance", "room"}
NAME = r"[A-Za-z0-9_]+(?: [A-Za-z0-9_]+)*"

_DECORATION = re.compile(r"^(?:[-*\u2022>]+\s*|\d+[.)]\s*|step\s*\d+\s*[:.)-]\s*)+", re.IGNORECASE)
_LABEL = re.compile(r"^(?:subtask|next action|action|answer|alternative(?: subtask)?)\s*\d*\s*:\s*", re.IGNORECASE)
_CALL = re.compile(r"^([A-Za-z]+)\s*\(([^()]*)\)$")
_ACTION_LINE = re.compile(rf"^\[([A-Za-z]+)\](?:\s*<({NAME})>\s*\(\d+(?:\.\d+)?\)){{0,2}}$")
_HAS_ACTION = re.compile(r"\[[A-Za-z]+\]")
_ASSERT = re.compile(rf"^assert close to <{NAME}>\s*\(\d+\) else:\s*(.*)$", re.IGNORECASE)
_CONDITION = re.compile(r"^(?:(INSIDE|ON)\(\s*(\w+)\s*,\s*(\w+)\s*\)|STATE\(\s*(\w+)\s*,\s*(ON|OFF)\s*\))$", re.IGNORECASE)
_BELIEF_LINE = re.compile(r"^(\w+)\s*:\s*(.+)$")
_CHOICE = re.compile(r"^(?:inside|on|in)\s+(\w+)\s+\d+(?:\.\d+)?$", re.IGNORECASE)
_FENCE = re.compile(r"```[A-Za-z0-9_-]*[ \t]*\n(.*?)(?:```|\Z)", re.DOTALL)


def clean(line: str) -> str:
    """A line as a person reads it: decoration, emphasis and a leading label taken off."""
    text = line.strip().replace("**", "").replace("__", "").strip("`").strip()
    text = _DECORATION.sub("", text)
    text = _LABEL.sub("", text).strip().strip("`").strip()
    return text[:-1].rstrip() if text.endswith(".") else text


def lines(text: str) -> list[str]:
    return [clean(line) for line in text.splitlines()]


# `lhref corpus collect --format-examples` appends its example after this phrase (reference/harness/format_examples.py)
EXAMPLE_INTRO = "\nFor example, for a different task ("


def user_text(request) -> str:
    """The request as asked, without an appended format example."""
    return "\n".join(m.content for m in request.messages if m.role == "user").split(EXAMPLE_INTRO)[0]


def example_lines(request) -> set[str]:
    """The lines of the format example's answer appended to the request, if any."""
    text = "\n".join(m.content for m in request.messages if m.role == "user")
    if EXAMPLE_INTRO not in text:
        return set()
    return {line for line in lines(text.split(EXAMPLE_INTRO, 1)[1].split("\n", 1)[1]) if line}


def copies_example(request, answer_lines) -> bool:
    """Every line the rule read is a line of the format example: the example copied, not an answer."""
    shown = example_lines(request)
    return bool(shown) and bool(answer_lines) and all(line in shown for line in answer_lines)


def unknown_objects(request, action_lines) -> list[str]:
    """``<class> (id)`` arguments the request never shows as ``class (id)``: ids the answer invented."""
    text = user_text(request)
    found = re.findall(rf"<({NAME})>\s*\((\d+(?:\.\d+)?)\)", "\n".join(action_lines))
    return [f"{c} ({i})" for c, i in found if f"{c} ({i})" not in text]


# ---- household ------------------------------------------------------------------------------

def subtask_lines(block: list[str]) -> list[tuple[str, list[str]]]:
    calls = []
    for line in block:
        m = _CALL.match(line)
        if m:
            calls.append((m.group(1), [a.strip() for a in m.group(2).split(",") if a.strip()]))
    return calls


def valid_subtask(name: str, args: list[str]) -> bool:
    return (SUBTASKS.get(name) == len(args) and all(re.fullmatch(r"\w+", a) for a in args)
            and not any(a.lower() in PLACEHOLDERS for a in args))


def plan(request, text):
    calls = subtask_lines(lines(text))
    if not calls:
        return False, "plan: no subtask call"
    if not all(valid_subtask(n, a) for n, a in calls):
        return False, "plan: a call that is not a listed subtask with its arguments"
    if copies_example(request, [line for line in lines(text) if _CALL.match(line)]):
        return False, "copy: the format example's lines"
    return True, "plan: every subtask call is a listed subtask with names as arguments"


def alternatives(request, text):
    asked = re.search(r"^Subtask: Acquire\((\w+), (\w+)\)$", user_text(request), re.MULTILINE)
    blocks, block = [], []
    for line in [*lines(text), ""]:
        if line:
            block.append(line)
        elif block:
            blocks.append(block)
            block = []
    for block in blocks:
        calls = subtask_lines(block)
        if not calls or not all(valid_subtask(n, a) for n, a in calls):
            continue
        name, args = calls[0]
        if copies_example(request, [line for line in block if _CALL.match(line)]):
            continue
        if asked is None or (name == "Acquire" and args[0] == asked.group(1) and args[1] != asked.group(2)):
            return True, "alternatives: a block of listed subtasks led by Acquire of the object elsewhere"
    return False, "alternatives: no block of listed subtasks led by Acquire of the object at another place"


def action_lines(text: str) -> list[str]:
    return [line for line in lines(text) if _HAS_ACTION.search(line)]


def propose_actions(request, text):
    found = action_lines(text)
    if not found:
        return False, "action: no bracketed action"
    if not _ACTION_LINE.match(found[0]):
        return False, "action: the first action is not one [Verb] <class> (id) line"
    if copies_example(request, found[:1]):
        return False, "copy: the format example's lines"
    if unknown_objects(request, found[:1]):
        return False, "action: an object id the request does not show"
    return True, "action: the first action is one [Verb] <class> (id) line"


def future(request, text):
    read = [line for line in lines(text) if line]
    found = action_lines(text)
    if not found:
        if any(line.upper() == "DONE" for line in read):
            return True, "future: DONE"
        return False, "future: neither actions nor DONE"
    if not all(_ACTION_LINE.match(line) for line in found):
        return False, "future: an action line that is not one [Verb] <class> (id)"
    if copies_example(request, found):
        return False, "copy: the format example's lines"
    return True, "future: one [Verb] <class> (id) per action line"


def script(request, text, program: bool):
    read = lines(text)
    starts = [i for i, line in enumerate(read) if line.lower() == "plan:" or line.lower() == "plan"]
    part = [line for line in (read[starts[-1] + 1:] if starts else read) if line]
    kinds = []
    for line in part:
        if _ACTION_LINE.match(line):
            kinds.append("action")
        elif line.upper() == "CONTINUE":
            kinds.append("continue")
        elif line.startswith("#"):
            kinds.append("comment")
        elif program and (m := _ASSERT.match(line)) and _ACTION_LINE.match(clean(m.group(1))):
            kinds.append("assert")
        else:
            kinds.append("prose")
    if "action" not in kinds:
        return False, "script: no [Verb] <class> (id) line in the plan"
    last = max(i for i, k in enumerate(kinds) if k in ("action", "continue", "assert"))
    if "prose" in kinds[:last]:
        return False, "script: prose between the plan's lines"
    plan_lines = [line for line, kind in zip(part, kinds) if kind in ("action", "assert")]
    if copies_example(request, [line for line, kind in zip(part, kinds) if kind != "prose"]):
        return False, "copy: the format example's lines"
    if unknown_objects(request, plan_lines):
        return False, "script: an object id the request does not show"
    return True, "script: the plan's lines are actions, comments, assertions, CONTINUE"


def goal_conditions(request, text):
    read = [line for line in lines(text) if re.match(r"^[A-Za-z]+\(", line)]
    if not read:
        return False, "conditions: no condition"
    if not all(_CONDITION.match(line) for line in read):
        return False, "conditions: a call that is not INSIDE/ON(a, b) or STATE(a, ON|OFF)"
    if any(w.lower() in PLACEHOLDERS for line in read for w in re.findall(r"\w+", line.split("(", 1)[1])):
        return False, "conditions: a placeholder of the prompt's format as an argument"
    if copies_example(request, read):
        return False, "copy: the format example's lines"
    return True, "conditions: INSIDE/ON/STATE lines"


def object_locations(request, text):
    unseen = re.search(r"^Not seen yet: (.*)$", user_text(request), re.MULTILINE)
    asked = {w.strip() for w in unseen.group(1).split(",")} if unseen else None
    good = []
    for line in lines(text):
        m = _BELIEF_LINE.match(line)
        if not m or m.group(1).lower() == "opens":
            continue
        if all(_CHOICE.match(part.strip()) for part in m.group(2).split(",")) and \
                (asked is None or m.group(1) in asked):
            good.append(line)
    if not good:
        return False, "locations: no 'thing: inside|on|in place weight' line for a thing not seen yet"
    if copies_example(request, good):
        return False, "copy: the format example's lines"
    return True, "locations: 'thing: inside|on|in place weight' lines"


# ---- DAHLIA ---------------------------------------------------------------------------------

def code_of(text: str) -> str:
    fence = _FENCE.search(text)
    return fence.group(1) if fence else text


def compiles(code: str):
    try:
        return ast.parse(code)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return None


def documented_names(request) -> set[str]:
    """The API's method names: the prompt's signature lines ``name(args) -> type`` (not the examples' calls)."""
    return set(re.findall(r"^(\w+)\([^()\n]*\)\s*->", user_text(request), re.MULTILINE))


def code_plan(request, text):
    tree = compiles(code_of(text))
    if tree is None or not code_of(text).strip():
        return False, "code: no Python that compiles"
    called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
    if not called & documented_names(request):
        return False, "code: calls none of the documented methods"
    return True, "code: Python that compiles and calls a documented method"


def parse_function(request, text):
    asked = re.search(r"^(\w+): used as$", user_text(request), re.MULTILINE)
    tree = compiles(code_of(text))
    if tree is None:
        return False, "function: no Python that compiles"
    defined = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    if asked and asked.group(1) not in defined:
        return False, "function: does not define the asked function"
    return (True, "function: defines the asked function") if defined else (False, "function: defines no function")


def literal_of(text: str):
    for candidate in (code_of(text).strip(), text.strip()):
        try:
            return True, ast.literal_eval(candidate)
        except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
            continue
    return False, None


def parse_obj_name(request, text):
    ok, value = literal_of(text)
    names = value if isinstance(value, list) else [value]
    if not ok or not names or not all(isinstance(v, str) for v in names):
        return False, "names: not a str or a list of str"
    context = user_text(request)
    if not all(f"'{v}'" in context for v in names):
        return False, "names: a name that is not in the context"
    return True, "names: names from the context"


def _numbers(value, depth=0) -> bool:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return depth > 0
    return isinstance(value, (list, tuple)) and bool(value) and depth < 2 and all(_numbers(v, depth + 1) for v in value)


def parse_position(request, text):
    ok, value = literal_of(text)
    if not ok or not _numbers(value):
        return False, "position: not a list of numbers (or of lists of numbers)"
    return True, "position: a list of numbers"


def report(request, text):
    decoder = json.JSONDecoder()
    for start in [i for i, c in enumerate(text) if c == "{"][:50]:
        try:
            value, _ = decoder.raw_decode(text, start)
        except (ValueError, RecursionError):
            continue
        if isinstance(value, dict) and isinstance(value.get("success"), bool) and \
                isinstance(value.get("residuals", []), list):
            return True, "report: a JSON object with a boolean success"
    return False, "report: no JSON object with a boolean success"


RULES = {
    "plan": plan, "alternatives": alternatives, "propose_actions": propose_actions, "future": future,
    "cot_plan": lambda q, t: script(q, t, False), "program": lambda q, t: script(q, t, True),
    "program_replan": lambda q, t: script(q, t, True),
    "goal_conditions": goal_conditions, "object_locations": object_locations,
    "code_plan": code_plan, "parse_function": parse_function, "parse_obj_name": parse_obj_name,
    "parse_position": parse_position, "report": report, "parse_completion": report,
}


def label(request, text: str) -> tuple[bool, str]:
    rule = RULES.get(request.purpose)
    return (False, "unknown purpose") if rule is None else rule(request, text)


def labels(paths) -> list[dict]:
    from llm_stub.recorded import load_records

    out = []
    for path in paths:
        for call, (request, response) in enumerate(load_records(path), start=1):
            for sample, text in enumerate(response.texts):
                valid, rule = label(request, text)
                out.append({"file": path.name, "call": call, "sample": sample, "purpose": request.purpose,
                            "key": request.key(), "reader_valid": valid, "rule": rule})
    return out


def corpus_files() -> list[Path]:
    return sorted(HERE.glob("*.jsonl"), key=lambda p: p.name)


if __name__ == "__main__":
    rows = labels(corpus_files())
    LABELS.write_text("[\n" + ",\n".join(json.dumps(r, sort_keys=True) for r in rows) + "\n]\n", encoding="utf-8")
    print(f"{sum(r['reader_valid'] for r in rows)} of {len(rows)} answers reader-valid", file=sys.stderr)
