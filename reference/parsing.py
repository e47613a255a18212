"""Reading LLM output: plans, alternative plans, script actions, future sequences, script plans.

Every parser follows the grammar of docs/porting.md ("The grammar of LLM text"), over ASCII:
a text is split into lines at "\n" only, one "\r" at the end of a line is dropped (so "\r\n"
works), white space is " " and "\t" only, digits are 0-9, and the case rules are explicit
(``DONE``, ``CONTINUE``, ``Plan:``, ``assert close to ... else:`` in any ASCII case; subtask
names start with A-Z; everything else is kept as written).

Parsers never raise on model text: every line that does not parse is returned in
``rejected`` so callers can count and report it, and the run goes on.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_WS = "[ \t]*"
_MARKER = r"(?:(?:[-*]|[0-9]+[.)])[ \t]*)?"  # "- ", "* ", "1. ", "2) ", or none
# "Navigate(kitchen)", "2. Acquire(plate,fridge)", "- Place(plate, table)."
_LABEL = r"(?:[Ss]ubtask:[ \t]*)?"  # the prompts' "Subtask:" label, as real models echo it, or none
_SUBTASK = re.compile(rf"{_WS}{_MARKER}{_LABEL}([A-Z][A-Za-z]*){_WS}\(([^()]*)\){_WS}\.?{_WS}", re.ASCII)
# one argument of a script line: "<plate> (12)", "<kitchen cabinet>(1.12)"
_CLASS = r"[A-Za-z0-9_]+(?:[ \t]+[A-Za-z0-9_]+)*"
_ID = r"[0-9]+(?:\.[0-9]+)?"
_ARGUMENT = re.compile(rf"{_WS}<({_CLASS})>{_WS}\(({_ID})\)", re.ASCII)
# "[PutIn] <plate> (12) <dishwasher> (7)": a verb and zero to two arguments
_ACTION = re.compile(rf"{_WS}{_MARKER}\[([A-Za-z]+)\]((?:{_WS}<{_CLASS}>{_WS}\({_ID}\)){{0,2}}){_WS}", re.ASCII)
_DONE = re.compile(rf"{_WS}DONE{_WS}\.?{_WS}", re.ASCII | re.IGNORECASE)


def lines_of(text: str) -> list[str]:
    """Lines split at "\n" only; one "\r" at the end of each line is dropped."""
    return [line[:-1] if line.endswith("\r") else line for line in text.split("\n")]


def is_blank(line: str) -> bool:
    return not line.strip(" \t")


@dataclass
class Parsed:
    items: list = field(default_factory=list)
    rejected: list[str] = field(default_factory=list)


def normalise_subtask(name: str, arguments: str) -> str:
    """``Acquire( plate ,fridge )`` -> ``Acquire(plate, fridge)``: the canonical text the task tree compares (D5).

    Arguments are split at ",", stripped of " " and "\t", empty ones dropped, and joined with ", ".
    """
    args = [a.strip(" \t") for a in arguments.split(",") if a.strip(" \t")]
    return f"{name}({', '.join(args)})"


def parse_plan(text: str) -> Parsed:
    """One subtask per line; blank lines are ignored, anything else that is not a subtask is rejected."""
    return _plan_of_lines(lines_of(text))


def _plan_of_lines(lines: list[str]) -> Parsed:
    out = Parsed()
    for line in lines:
        if is_blank(line):
            continue
        match = _SUBTASK.fullmatch(line)
        if match:
            out.items.append(normalise_subtask(match.group(1), match.group(2)))
        else:
            out.rejected.append(line)
    return out


def parse_alternatives(text: str) -> Parsed:
    """Blocks of non-blank lines separated by blank lines; each block is one alternative plan."""
    out = Parsed()
    block: list[str] = []
    for line in [*lines_of(text), ""]:  # a blank line after the last one closes the last block
        if not is_blank(line):
            block.append(line)
            continue
        if block:
            plan = _plan_of_lines(block)  # the block's lines as split: joining and splitting again would drop a second CR
            out.rejected += plan.rejected
            if plan.items:
                out.items.append(plan.items)
            block = []
    return out


def normalise_action(match: re.Match) -> str:
    """A matched script line with single spaces: ``[Verb] <class> (id) <class> (id)``."""
    parts = [f"[{match.group(1)}]"]
    for argument in _ARGUMENT.finditer(match.group(2)):
        parts.append(f"<{' '.join(argument.group(1).split())}> ({argument.group(2)})")
    return " ".join(parts)


def script_line(line: str) -> str | None:
    """The normalised script line, or None when ``line`` is not one."""
    match = _ACTION.fullmatch(line)
    return normalise_action(match) if match else None


def parse_action(text: str) -> tuple[str | None, list[str]]:
    """The first script line in ``text`` (normalised), and the non-blank lines before it that did not parse."""
    rejected = []
    for line in lines_of(text):
        if is_blank(line):
            continue
        action = script_line(line)
        if action is not None:
            return action, rejected
        rejected.append(line)
    return None, rejected


def parse_future(text: str) -> tuple[int | None, list[str]]:
    """|LLM(obs, a, G)| of Eq. 7: the number of script lines; with none, a DONE line means 0; else None."""
    count, rejected, done = 0, [], False
    for line in lines_of(text):
        if is_blank(line):
            continue
        if _ACTION.fullmatch(line):
            count += 1
        elif _DONE.fullmatch(line):
            done = True
        else:
            rejected.append(line)
    if count == 0 and not done:
        return None, rejected
    return count, rejected


# ---- baseline plans (reference/baselines/cot.py, progprompt.py) ------------------------------------------

_CONTINUE = re.compile(rf"{_WS}CONTINUE{_WS}\.?{_WS}", re.ASCII | re.IGNORECASE)
_PLAN_START = re.compile(rf"{_WS}plan:{_WS}", re.ASCII | re.IGNORECASE)
_ASSERT = re.compile(rf"{_WS}assert[ \t]+close[ \t]+to[ \t]+<({_CLASS})>{_WS}\(([0-9]+)\)[ \t]+else:{_WS}(.*?){_WS}",
                     re.ASCII | re.IGNORECASE)


@dataclass(frozen=True)
class PlanStep:
    """One line of a script plan: ``action`` (normalised line), ``assert`` (close-to target, recovery
    line), ``header`` (a ``# ...`` comment naming a part of the goal), ``continue``, or ``bad`` (unparseable)."""

    kind: str
    text: str
    recovery: str | None = None


def parse_script_plan(text: str) -> list[PlanStep]:
    """A CoT plan (the lines after the last ``Plan:`` line, if any) or a ProgPrompt program, in order.

    Unparseable lines are kept as ``bad`` steps: the executor meets them where they stand, as an
    environment meets a line it cannot run.
    """
    lines = lines_of(text)
    starts = [i for i, line in enumerate(lines) if _PLAN_START.fullmatch(line)]
    if starts:
        lines = lines[starts[-1] + 1:]
    steps = []
    for line in lines:
        if is_blank(line):
            continue
        stripped = line.strip(" \t")
        if stripped.startswith("#"):
            steps.append(PlanStep("header", stripped))
        elif _CONTINUE.fullmatch(line):
            steps.append(PlanStep("continue", "CONTINUE"))
        elif (m := _ASSERT.fullmatch(line)) and (recovery := script_line(m.group(3))) is not None:
            steps.append(PlanStep("assert", f"<{' '.join(m.group(1).split())}> ({m.group(2)})", recovery))
        elif (action := script_line(line)) is not None:
            steps.append(PlanStep("action", action))
        else:
            steps.append(PlanStep("bad", stripped))
    return steps
