"""docs/porting.md states the prompt templates exactly: filling its placeholders gives the texts of reference.prompts."""

import re
from pathlib import Path

import pytest

from reference import prompts

DOC = (Path(__file__).resolve().parent.parent / "docs" / "porting.md").read_text(encoding="utf-8")
BLOCKS = dict(re.findall(r"<!-- prompt: (\S+) -->\n```text\n(.*?)\n```", DOC, flags=re.S))
CONSTANTS = {name: BLOCKS[name] for name in ("SUBTASK_VOCABULARY", "SCRIPT_PLAN_RULES", "PROGRAM_EXAMPLE")}


def fill(template: str, **values: str) -> str:
    values = {**CONSTANTS, **values}
    return re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], template)


def test_the_constants_are_the_code_s():
    assert BLOCKS["PLANNER_SYSTEM"] == prompts.PLANNER_SYSTEM and BLOCKS["ACTOR_SYSTEM"] == prompts.ACTOR_SYSTEM
    assert CONSTANTS == {"SUBTASK_VOCABULARY": prompts.SUBTASK_VOCABULARY,
                         "SCRIPT_PLAN_RULES": prompts.SCRIPT_PLAN_RULES, "PROGRAM_EXAMPLE": prompts.PROGRAM_EXAMPLE}
    for name, text in prompts.PLANNER_STYLES.items():
        assert f"- `{name}`: `{text}`" in DOC


HISTORIES = [[], ["[Walk] <kitchen> (11)"], ["[Walk] <kitchen> (11)", "[Open] <fridge> (45)"]]


@pytest.mark.parametrize("history", HISTORIES)
def test_every_template_filled_in_is_the_request_the_code_builds(history):
    block = "\n".join(history) if history else "(none)"
    obs = "kitchen: fridge (closed)\nrooms: kitchen (11)"
    cases = [
        ("plan", prompts.plan_prompt("Put the plate away.", obs, "thorough"), prompts.PLANNER_SYSTEM,
         dict(goal="Put the plate away.", observation=obs, style_text=prompts.PLANNER_STYLES["thorough"])),
        ("alternatives", prompts.alternatives_prompt("G", "Acquire(plate, fridge)", history, 2), prompts.PLANNER_SYSTEM,
         dict(goal="G", subtask="Acquire(plate, fridge)", count="2",
              rest="\n".join(history) if history else "(nothing: this is the last subtask)")),
        ("propose_actions", prompts.propose_actions_prompt("G", "S(x)", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", subtask="S(x)", observation=obs, history=block)),
        ("future", prompts.future_prompt("G", "S(x)", obs, history, "[Grab] <plate> (1)"), prompts.ACTOR_SYSTEM,
         dict(goal="G", subtask="S(x)", observation=obs, history=block, action="[Grab] <plate> (1)")),
        ("cot_plan", prompts.cot_plan_prompt("G", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block, failure_line="")),
        ("cot_plan", prompts.cot_plan_prompt("G", obs, history, "[Open] <fridge> (45)"), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block, failure_line="The previous plan failed at: [Open] <fridge> (45)\n")),
        ("program", prompts.program_prompt("G", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block)),
        ("program_replan", prompts.program_replan_prompt("G", obs, history, ["# a", "[Walk] <a> (1)"], "[Walk] <b> (2)"),
         prompts.ACTOR_SYSTEM, dict(goal="G", observation=obs, history=block, remaining="# a\n[Walk] <a> (1)",
                                    failure="[Walk] <b> (2)")),
    ]
    for name, messages, system, values in cases:
        assert [m.role for m in messages] == ["system", "user"]
        assert messages[0].content == system, name
        assert messages[1].content == fill(BLOCKS[name], **values), name
