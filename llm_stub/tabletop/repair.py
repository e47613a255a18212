"""Repair plans of the scripted tabletop LLM: what it writes when the prompt carries reporter feedback.

DAHLIA Sec. III-D: the next plan is written from "the relevant object, its current
location, the intended target, and the missing or incorrect action". The stub
reads the latest episode's feedback lines (the sentence form of
`reference.dahlia_report`): residuals become one targeted action each; for
structures whose slots depend on each other (alternating stacks, grids, circles,
lines, fixtures) it clears the blocks and rebuilds; after a plan error it writes a
fresh plan.
"""

from __future__ import annotations

import re

from llm_stub.tabletop.tasks import AREAS

REBUILD = frozenset({"alternating", "pyramid", "cube", "circle_zone", "circle_ball", "concentric", "bisector",
                     "fixtures"})
SKIP_RESIDUAL = 0.05  # a residual the repair plan forgets
SENTENCE = re.compile(r"^an? (?P<obj>.+?) at \((?P<loc>[^)]*)\) is not yet (?P<action>\w+) (?P<prep>\w+) "
                      r"(?P<target>.+)\.$")
CLEAR = """\
# Think: the structure is wrong; clear its blocks to free spots, then build it again.
for n in [n for n in get_obj_names() if ' block ' in n]:
    put_first_on_second(n, get_random_free_pos(targ=None))
"""


def latest_lines(feedback: str) -> list[str]:
    """The feedback lines of the most recent episode, without the '# episode N: ' prefix."""
    parsed = [(int(m.group(1)), m.group(2).strip()) for m in
              re.finditer(r"^# episode (\d+): (.*)$", feedback, flags=re.M)]
    if not parsed:
        return []
    last = max(n for n, _ in parsed)
    return [line for n, line in parsed if n == last]


def repair_plan(family: str, feedback: str, rng) -> tuple[str, str]:
    """('targeted', code) | ('rebuild', clearing prefix) | ('fresh', '')."""
    lines = latest_lines(feedback)
    if any(line.startswith("the plan stopped") for line in lines):
        return "fresh", ""
    residuals = [m.groupdict() for m in (SENTENCE.match(line) for line in lines) if m]
    if not residuals:
        return "fresh", ""
    if family in REBUILD:
        return "rebuild", CLEAR
    code = ["# Think: fix exactly the residuals the reporter listed, in its order."]
    for r in residuals:
        if rng.random() < SKIP_RESIDUAL:
            continue
        code.append(f"put_first_on_second({r['obj']!r}, {_target(r)})")
    return "targeted", "\n".join(code) + "\n"


def _target(residual: dict) -> str:
    target = residual["target"]
    for name, box in sorted(AREAS.items()):
        if f"the {name} area" == target:
            inner = [box[0] + 0.02, box[1] + 0.02, box[2] - 0.02, box[3] - 0.02]
            return f"get_random_free_pos(targ=None, search_area={inner!r})"
    if target.startswith("a free position"):
        return "get_random_free_pos(targ=None)"
    point = re.match(r"^\(([-\d.]+), ([-\d.]+), ([-\d.]+)\)$", target)
    if point:
        return repr([float(v) for v in point.groups()])
    return repr(target)
