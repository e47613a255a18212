"""DAHLIA Sec. III-A/C/D with a fake LLM and a toy world: episodes, LMPs, feedback, hostile plans."""

import json

import pytest

from reference import dahlia
from reference.dahlia_report import Report, Residual, ReportError, parse_report, render_feedback
from reference.llm import LLMError, LLMResponse


class ToyError(ValueError):
    pass


class ToyWorld:
    """Two blocks and a zone; put moves a block onto the zone (z grows with the stack)."""

    instruction = "Stack all blocks in the green zone."

    def __init__(self):
        self.pos = {"small red block with obj_id 2": [0.4, -0.2, 0.02], "small blue block with obj_id 3": [0.6, 0.2, 0.02],
                    "green zone with obj_id 1": [0.5, 0.0, 0.0]}

    def object_names(self):
        return sorted(self.pos)

    def observe(self):
        return {"objects": [{"name": n, "position": p} for n, p in sorted(self.pos.items())]}

    def images(self):
        return ()

    def put_first_on_second(self, obj1, obj2):
        """put_first_on_second(obj1, obj2) -> None
        Put obj1 on obj2.
        """
        if obj1 not in self.pos or (isinstance(obj2, str) and obj2 not in self.pos):
            raise ToyError(f"no object {obj1!r}")
        on_zone = sum(1 for p in self.pos.values() if p[:2] == [0.5, 0.0] and p[2] > 0)
        self.pos[obj1] = [0.5, 0.0, 0.02 + 0.04 * on_zone]

    def get_obj_names(self):
        """get_obj_names() -> list of str
        Names of the objects.
        """
        return self.object_names()

    def interface(self):
        return dahlia.PlanInterface({"put_first_on_second": self.put_first_on_second, "get_obj_names": self.get_obj_names},
                                    frozenset({"put_first_on_second"}), (ToyError,), "x in [0.25, 0.75]")


class FakeLLM:
    """Answers by purpose from queues; records every request."""

    def __init__(self, **answers):
        self.answers = {k: list(v) for k, v in answers.items()}
        self.requests = []

    def complete(self, request):
        self.requests.append(request)
        queue = self.answers.get(request.purpose)
        if not queue:
            raise LLMError(f"no answer for {request.purpose}")
        return LLMResponse((queue.pop(0) if len(queue) > 1 else queue[0],))


STACK = "for b in [n for n in get_obj_names() if 'block' in n]:\n    put_first_on_second(b, 'green zone with obj_id 1')\n"
DONE = json.dumps({"success": True, "residuals": []})
NOT_DONE = json.dumps({"success": False, "residuals": [{"object": "small blue block with obj_id 3",
                                                          "location": [0.6, 0.2, 0.02], "action": "stacked",
                                                          "target": "green zone with obj_id 1"}]})


def run(llm, variant=dahlia.FULL, **config):
    world = ToyWorld()
    return world, dahlia.run_dahlia(world, world.interface(), llm, variant, dahlia.Config(**config))


def test_one_episode_when_the_reporter_confirms_success():
    llm = FakeLLM(code_plan=[f"```python\n{STACK}```"], report=[DONE])
    world, result = run(llm)
    assert result.reported_success and len(result.episodes) == 1
    assert [a["call"] for a in result.episodes[0].actions] == ["put_first_on_second"] * 2
    assert world.pos["small red block with obj_id 2"][2] == pytest.approx(0.06)  # second on the stack


def test_feedback_of_a_failed_episode_is_in_the_next_prompt():
    llm = FakeLLM(code_plan=["put_first_on_second('small red block with obj_id 2', 'green zone with obj_id 1')\n",
                             "put_first_on_second('small blue block with obj_id 3', 'green zone with obj_id 1')\n"],
                  report=[NOT_DONE, DONE])
    _, result = run(llm)
    assert [e.status for e in result.episodes] == ["ok", "ok"] and result.reported_success
    plans = [r for r in llm.requests if r.purpose == "code_plan"]
    assert "Feedback" not in plans[0].messages[1].content
    second = plans[1].messages[1].content
    assert ("episode 1: a small blue block with obj_id 3 at (0.600, 0.200, 0.020) is not yet stacked on "
            "green zone with obj_id 1.") in second
    assert second.index("Feedback from the Previous Episodes") < second.index("Current Task")


def test_stops_after_max_episodes_and_open_loop_variants_run_once():
    _, result = run(FakeLLM(code_plan=[STACK], report=[NOT_DONE]), max_episodes=3)
    assert len(result.episodes) == 3 and not result.reported_success
    for variant in (dahlia.PLANNER_ONLY, dahlia.CAP):
        llm = FakeLLM(code_plan=[STACK], report=[NOT_DONE])
        _, result = run(llm, variant)
        assert len(result.episodes) == 1
        assert all("Feedback" not in r.messages[1].content for r in llm.requests if r.purpose == "code_plan")


@pytest.mark.parametrize("plan, status, kind", [
    ("import os\n", "rejected", "PlanRejected"),
    ("().__class__\n", "rejected", "PlanRejected"),
    ("for x in [1:\n", "rejected", "PlanRejected"),
    ("while True:\n    pass\n", "budget_exceeded", "StepBudgetExceeded"),
    ("put_first_on_second('ghost', 'green zone with obj_id 1')\n", "error", "ToyError"),
    ("", "no_code", "NoCode"),
])
def test_hostile_or_broken_plans_become_failed_episodes_with_feedback(plan, status, kind):
    llm = FakeLLM(code_plan=[plan], report=[NOT_DONE])
    _, result = run(llm, max_episodes=2)
    first = result.episodes[0]
    assert first.status == status and first.error["type"] == kind
    assert any(kind in line for line in first.feedback)
    assert not result.reported_success


def test_the_reporter_alone_decides_and_reads_the_sandbox_status():
    """Sec. III-D: the reporter's verdict ends the loop even after a plan error; the error is in its prompt."""
    llm = FakeLLM(code_plan=["x = 1 / 0\n", STACK], report=[DONE])
    _, result = run(llm, max_episodes=3)
    assert [e.status for e in result.episodes] == ["error"] and result.reported_success
    reporter_text = [r for r in llm.requests if r.purpose == "report"][0].messages[1].content
    assert "status error" in reporter_text and "ZeroDivisionError" in reporter_text
    llm = FakeLLM(code_plan=[STACK, STACK], report=[NOT_DONE, DONE])
    _, result = run(llm, max_episodes=3)
    assert [e.status for e in result.episodes] == ["ok", "ok"] and result.reported_success


def test_the_replanning_prompt_carries_the_previous_plan_and_the_feedback():
    first = "put_first_on_second('small red block with obj_id 2', 'green zone with obj_id 1')\n"
    llm = FakeLLM(code_plan=[first, STACK], report=[NOT_DONE, DONE])
    run(llm, max_episodes=3)
    plans = [r.messages[1].content for r in llm.requests if r.purpose == "code_plan"]
    assert "Code Plan of the Previous Episode" not in plans[0]
    section = plans[1].split("# Code Plan of the Previous Episode\n")[1]
    assert section.split("# Feedback from the Previous Episodes")[0].count(first.strip()) == 1
    assert "is not yet stacked on green zone with obj_id 1." in plans[1]
    llm = FakeLLM(code_plan=[first], report=[NOT_DONE])
    run(llm, dahlia.PLANNER_ONLY)
    assert len([r for r in llm.requests if r.purpose == "code_plan"]) == 1


def test_a_failed_grasp_is_a_failed_action_in_the_log():
    """An action that returns False (the tabletop's failed grasp: nothing moved) is logged ``ok: false``."""
    world = ToyWorld()
    calls = []

    def put(obj1, obj2):
        calls.append(obj1)
        if len(calls) == 1:
            return False
        return world.put_first_on_second(obj1, obj2)
    put.__doc__ = world.put_first_on_second.__doc__
    interface = dahlia.PlanInterface({"put_first_on_second": put, "get_obj_names": world.get_obj_names},
                                     frozenset({"put_first_on_second"}), (ToyError,), "")
    result = dahlia.run_dahlia(world, interface, FakeLLM(code_plan=[STACK], report=[DONE]), dahlia.FULL)
    assert [a["ok"] for a in result.episodes[0].actions] == [False, True]


def test_parse_function_supplies_a_missing_helper_and_its_helpers_with_a_depth_limit():
    helper = "def stack_all(zone):\n    for b in blocks_of():\n        put_first_on_second(b, zone)\n"
    inner = "def blocks_of():\n    return [n for n in get_obj_names() if 'block' in n]\n"
    llm = FakeLLM(code_plan=["stack_all('green zone with obj_id 1')\n"], parse_function=[helper, inner], report=[DONE])
    world, result = run(llm)
    assert result.episodes[0].status == "ok" and result.episodes[0].helpers == [helper, inner]
    assert len(result.episodes[0].actions) == 2
    llm = FakeLLM(code_plan=["stack_all('green zone with obj_id 1')\n"], parse_function=[helper, inner], report=[DONE])
    _, result = run(llm, function_depth=1, max_episodes=1)
    assert result.episodes[0].status == "error" and "depth limit 1" in result.episodes[0].error["message"]


def test_parse_function_answer_that_defines_nothing_is_a_name_error_with_the_plan_line():
    llm = FakeLLM(code_plan=["x = 1\nhelper()\n"], parse_function=["print('no def')"], report=[NOT_DONE])
    _, result = run(llm, max_episodes=1)
    error = result.episodes[0].error
    assert error["type"] == "NameError" and error["line"] == 2 and "does not define 'helper'" in error["message"]


def test_lmp_answers_are_checked_and_bad_ones_are_plan_errors():
    code = ("names = parse_obj_name('the blocks, as a list', 'objects = [small red block with obj_id 2]')\n"
            "for n in names:\n    put_first_on_second(n, 'green zone with obj_id 1')\n")
    llm = FakeLLM(code_plan=[code], parse_obj_name=["['small red block with obj_id 2']"], report=[DONE])
    _, result = run(llm)
    assert result.episodes[0].status == "ok" and len(result.episodes[0].actions) == 1
    for answer in ("I think the red one", "['small red block with obj_id 2', 'small red block with obj_id 7']",
                   "''"):  # not a literal; a name that is not in the context (Table II: "chosen out from str2"; E7)
        llm = FakeLLM(code_plan=[code], parse_obj_name=[answer], report=[NOT_DONE])
        _, result = run(llm, max_episodes=1)
        assert result.episodes[0].error["type"] == "LMPError" and result.episodes[0].error["line"] == 1, answer


def test_unreadable_reporter_answer_is_a_failed_judgement_not_a_crash():
    _, result = run(FakeLLM(code_plan=[STACK], report=["looks fine to me"]), max_episodes=2)
    assert len(result.episodes) == 2 and "could not be used" in result.episodes[0].feedback[0]


def test_llm_failure_of_the_planner_makes_the_run_an_error():
    _, result = run(FakeLLM(report=[DONE]))
    assert [e.status for e in result.episodes] == ["llm_error"] and not result.reported_success
    assert result.error and "planner LLM failed in episode 1" in result.error
    _, result = run(FakeLLM(code_plan=[STACK], report=[DONE]))
    assert result.error is None


def test_report_schema_parsing_and_rendering():
    report = parse_report("Here:\n```json\n" + NOT_DONE + "\n```")
    assert report == Report(False, (Residual("small blue block with obj_id 3", (0.6, 0.2, 0.02), "stacked",
                                             "green zone with obj_id 1"),))
    assert parse_report('{"success": true}').residuals == ()
    as_point = parse_report('{"success": false, "residuals": [{"object": "orange block", "location": [0, 0, 0], '
                            '"action": "placed", "target": [0.5, 0.1, 0.02]}]}')
    assert as_point.residuals[0].sentence() == "an orange block at (0.000, 0.000, 0.000) is not yet placed at (0.500, 0.100, 0.020)."
    for bad in ["", "{}", '{"success": "yes"}', '{"success": false, "residuals": [{"object": "a"}]}',
                '{"success": false, "residuals": [{"object": "a", "action": "put", "target": "b", "location": [1, 2]}]}']:
        with pytest.raises(ReportError):
            parse_report(bad)
    lines = render_feedback(2, "error", {"type": "NameError", "message": "x", "line": 4}, Report(False, ()))
    assert lines == ["episode 2: the plan stopped (error) with NameError at line 4: x"]


def test_random_variants_draw_from_the_wider_pool_by_seed_and_drop_every_cot_cue():
    full = dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.FULL, 0)
    assert [t for t, _ in full] == [e.title for e in sorted(dahlia.CURRICULUM, key=lambda e: e.complexity)]
    assert any("# Think:" in code for _, code in full)
    drawn = [dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.RANDOM, s) for s in range(8)]
    assert all(len(a) == len(dahlia.CURRICULUM) for a in drawn)
    assert all("#" not in code.split("\n", 2)[2] for arrangement in drawn for _, code in arrangement)
    assert len({tuple(t for t, _ in a) for a in drawn}) > 1
    pool_only = {e.title for e in dahlia.POOL} - {e.title for e in dahlia.CURRICULUM}
    assert any(t in pool_only for a in drawn for t, _ in a), "the draw reaches beyond the curriculum"
    assert dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.RANDOM, 3) == drawn[3]
    assert dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.CAP, 3) == drawn[3], "CaP and random see the same"
    doc = dahlia.prompts
    random_prompt = doc.planner_prompt("", drawn[0], [], "Stack all blocks in the red zone.", cot=False)
    assert "curriculum" not in random_prompt and "step-by-step" not in random_prompt
    assert "step-by-step" in doc.planner_prompt("", full, [], "Stack all blocks in the red zone.")


def test_cap_has_only_the_lmps_code_as_policies_had():
    llm = FakeLLM(code_plan=[STACK], report=[DONE])
    run(llm, dahlia.CAP)
    plan = [r for r in llm.requests if r.purpose == "code_plan"][0].messages[1].content
    assert "parse_obj_name(" in plan and "parse_position(" in plan and "parse_completion" not in plan
    assert "General Requirements" not in plan and "Orientations" not in plan


from hypothesis import given, settings, strategies as st

ANSWERS = st.one_of(st.text(max_size=300), st.sampled_from([
    "```python\nimport os\n```", "def f(:\n", "[" * 500, "{'success': True}", '{"success": true, "residuals": 5}',
    "x" * 60_000, "while True:\n    pass\n", "parse_obj_name('a', 'b')\n", "helper()\n",
    "def helper():\n    return put_first_on_second\n", "def put_first_on_second():\n    pass\n", STACK, DONE]))


class ArbitraryLLM:
    def __init__(self, answers):
        self.answers = answers

    def complete(self, request):
        return LLMResponse((self.answers.get(request.purpose, ""),))


@settings(max_examples=60, deadline=None)
@given(st.dictionaries(st.sampled_from(["code_plan", "report", "parse_obj_name", "parse_position", "parse_function",
                                        "parse_completion"]), ANSWERS))
def test_no_llm_output_crashes_the_loop(answers):
    world, result = run(ArbitraryLLM(answers), max_episodes=2)
    assert 1 <= len(result.episodes) <= 2
    assert all(e.status in {"ok", "rejected", "error", "budget_exceeded", "no_code", "llm_error"} for e in result.episodes)
    last = result.episodes[-1]
    assert result.reported_success == bool(last.report and last.report["success"])
    assert (result.error is not None) == (last.status == "llm_error")


def test_a_response_without_text_is_an_llm_error_episode():
    class Broken:
        def complete(self, request):
            return LLMResponse((None,))
    _, result = run(Broken())
    assert [e.status for e in result.episodes] == ["llm_error"]
