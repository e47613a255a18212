"""Reading LLM output: plans, alternative plans, script actions, future sequences.

Parsers never raise on model text: every line that does not parse is returned in
``rejected`` so callers can count and report it, and the run goes on.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

# "Navigate(kitchen)", "2. Acquire(plate,fridge)", "- Place(plate, table)", "Subtask: Open(fridge)" (the label
# the prompts use, as real models echo it: "Subtask:" or "subtask:", then the subtask)
_SUBTASK = re.compile(r"^\s*(?:[-*]|\d+[.)])?\s*(?:[Ss]ubtask:\s*)?([A-Z][A-Za-z]*)\s*\(([^()]*)\)\s*\.?\s*$")
# "[PutIn] <plate> (12) <dishwasher> (7)"; "(1.12)" is accepted as VirtualHome writes it
_ACTION = re.compile(r"^\s*(?:[-*]|\d+[.)])?\s*(\[[A-Za-z]+\](?:\s*<[^<>]+>\s*\(\d+(?:\.\d+)?\)){0,2})\s*$")
_DONE = re.compile(r"^\s*done\.?\s*$", re.IGNORECASE)


@dataclass
class Parsed:
    items: list = field(default_factory=list)
    rejected: list[str] = field(default_factory=list)


def normalise_subtask(name: str, arguments: str) -> str:
    """``Acquire( plate ,fridge )`` -> ``Acquire(plate, fridge)``: the canonical text the task tree compares (D5)."""
    args = [a.strip() for a in arguments.split(",") if a.strip()]
    return f"{name}({', '.join(args)})"


def parse_plan(text: str) -> Parsed:
    """One subtask per line; blank lines are ignored, anything else that is not a subtask is rejected."""
    out = Parsed()
    for line in text.splitlines():
        if not line.strip():
            continue
        match = _SUBTASK.match(line)
        if match:
            out.items.append(normalise_subtask(match.group(1), match.group(2)))
        else:
            out.rejected.append(line)
    return out


def parse_alternatives(text: str) -> Parsed:
    """Blocks of subtask lines separated by blank lines; each block is one alternative plan."""
    out = Parsed()
    for block in re.split(r"\n\s*\n", text.strip()):
        plan = parse_plan(block)
        out.rejected += plan.rejected
        if plan.items:
            out.items.append(plan.items)
    return out


def normalise_action(line: str) -> str:
    """Single spaces between the parts of a script line."""
    verb, _, rest = line.strip().partition("]")
    parts = re.findall(r"<[^<>]+>\s*\(\d+(?:\.\d+)?\)", rest)
    return " ".join([verb + "]"] + [" ".join(p.replace("(", " (").split()) for p in parts])


def parse_action(text: str) -> tuple[str | None, list[str]]:
    """The first script line in ``text`` (normalised), and the non-blank lines before it that did not parse."""
    rejected = []
    for line in text.splitlines():
        if not line.strip():
            continue
        match = _ACTION.match(line)
        if match:
            return normalise_action(match.group(1)), rejected
        rejected.append(line)
    return None, rejected


def parse_future(text: str) -> tuple[int | None, list[str]]:
    """|LLM(obs, a, G)| of Eq. 7: the number of script lines; ``DONE`` alone is 0; no usable line is None."""
    count, rejected, done = 0, [], False
    for line in text.splitlines():
        if not line.strip():
            continue
        if _ACTION.match(line):
            count += 1
        elif _DONE.match(line):
            done = True
        else:
            rejected.append(line)
    if count == 0 and not done:
        return None, rejected
    return count, rejected


# ---- baseline plans (reference/baselines/cot.py, progprompt.py) ------------------------------------------

_CONTINUE = re.compile(r"^\s*continue\.?\s*$", re.IGNORECASE)
_ASSERT = re.compile(r"^\s*assert\s+close\s+to\s+(<[^<>]+>\s*\(\d+\))\s+else:\s*(.+?)\s*$", re.IGNORECASE)


@dataclass(frozen=True)
class PlanStep:
    """One line of a script plan: ``action`` (normalised line), ``assert`` (close-to target, recovery
    line), ``header`` (a ``# ...`` comment naming a part of the goal), ``continue``, or ``bad`` (unparseable)."""

    kind: str
    text: str
    recovery: str | None = None


def parse_script_plan(text: str) -> list[PlanStep]:
    """A CoT plan (the lines after a ``Plan:`` line, if any) or a ProgPrompt program, in order.

    Unparseable lines are kept as ``bad`` steps: the executor meets them where they stand, as an
    environment meets a line it cannot run.
    """
    lines = text.splitlines()
    starts = [i for i, l in enumerate(lines) if l.strip().lower() == "plan:"]
    if starts:
        lines = lines[starts[-1] + 1:]
    steps = []
    for line in lines:
        if not line.strip():
            continue
        if line.strip().startswith("#"):
            steps.append(PlanStep("header", line.strip()))
        elif _CONTINUE.match(line):
            steps.append(PlanStep("continue", "CONTINUE"))
        elif (m := _ASSERT.match(line)) and _ACTION.match(m.group(2)):
            steps.append(PlanStep("assert", " ".join(m.group(1).replace("(", " (").split()),
                                  normalise_action(_ACTION.match(m.group(2)).group(1))))
        elif m := _ACTION.match(line):
            steps.append(PlanStep("action", normalise_action(m.group(1))))
        else:
            steps.append(PlanStep("bad", line.strip()))
    return steps
