"""DAHLIA Table V on the kitchen: the scripted LLM's kitchen skills, errors and reporter; `lhref bench table5`."""

from __future__ import annotations

import json
import math

import pytest

from llm_stub import tabletop as stub
from llm_stub import tabletop_kitchen as kitchen_stub
from llm_stub.tabletop_kitchen import TARGETS, read, skill
from llm_stub.tabletop_kitchen_reporter import read_view
from reference import dahlia
from reference.cli import main
from reference.harness.kitchen import kitchen_env, plan_interface
from reference.harness.tabletop import tabletop_env
from reference.llm import LLMRequest, chat
from reference.sandbox import run_plan
from worlds.tabletop import TASK_NAMES
from worlds.tabletop.kitchen_tasks import KITCHEN_TASK_NAMES


def _request(env, seed, feedback=()):
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(stub.ScriptedTabletopLLM(), interface, seed)
    doc = dahlia.api_doc(interface, lmps.callables())
    return dahlia.planner_request(dahlia.FULL, doc, dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.FULL, seed),
                                  env.api.get_obj_names(), env.instruction, feedback, seed)


def _run(env, code):
    interface = plan_interface(env.api)
    return run_plan(code, interface.callables, set(interface.action_names), error_types=interface.error_types)


def _plan(env, wrong_way=False, small=False, target=None):
    names = env.api.get_obj_names()
    task, slots = read(env.instruction)
    wanted, verb = TARGETS[task]
    obj = target or kitchen_stub._find(names, "kettle" if verb == "carry" else wanted.format(*slots))
    extra = kitchen_stub._find(names, f"{slots[0]} burner") if verb == "carry" else None
    return skill(verb, obj, extra, slots, wrong_way, small)


def test_the_prompt_documents_the_kitchen_api_from_its_docstrings():
    env = kitchen_env("top_burner", 0)
    text = _request(env, 0).messages[1].content
    for signature in ("slide_obj(obj, distance)", "rotate_obj(obj, angle)", "press_obj(obj)", "lift_obj(obj, height)",
                      "get_joint_state(obj)", "get_joint_limits(obj)", "is_obj_on(obj)"):
        assert signature in text


def test_tabletop_instructions_never_reach_the_kitchen_skills():
    for task in TASK_NAMES:
        assert read(tabletop_env(task, 0).instruction) is None, task
    for task in KITCHEN_TASK_NAMES:
        assert read(kitchen_env(task, 0).instruction)[0] == task


@pytest.mark.parametrize("task", KITCHEN_TASK_NAMES)
def test_slip_free_plan_solves_the_subtask(task):
    env = kitchen_env(task, 1)
    outcome = _run(env, _plan(env))
    assert outcome.status == "ok" and env.success(), (task, outcome.error, env.score().unmet)


def _first(task, want):
    """The first seed whose scene makes the condition true (scenes differ by seed, the stub must cope)."""
    for seed in range(40):
        env = kitchen_env(task, seed)
        if want(env):
            return env
    raise AssertionError("no such scene")


def _opens_negatively(env, base):
    return env.api.get_joint_limits(kitchen_stub._find(env.api.get_obj_names(), base))[1] == 0


def test_the_documented_errors_fail_the_subtask():
    env = _first("top_burner", lambda e: _opens_negatively(e, f"{e.episode.params['burner']} burner knob"))
    _run(env, _plan(env, wrong_way=True))
    assert not env.success()  # guessed counter-clockwise: the knob stays at its limit
    env = kitchen_env("bottom_burner", 0)
    _run(env, _plan(env, small=True))
    assert not env.success()  # 20 degrees is too small an angle
    env = kitchen_env("bottom_burner", 0)
    other = next(n for n in env.api.get_obj_names() if n.split(" with")[0].endswith("burner knob")
                 and not n.startswith(env.episode.params["burner"]))
    _run(env, _plan(env, target=other))
    assert not env.success()  # the wrong knob
    env = kitchen_env("rotate_block", 2)
    _run(env, _plan(env, wrong_way=True))
    assert not env.success()
    env = _first("microwave", lambda e: _opens_negatively(e, "microwave door"))
    _run(env, _plan(env, wrong_way=True))
    assert not env.success()


def test_every_error_kind_shows_up_at_its_seeded_rate():
    seen = {"wrong knob": 0, "wrong direction": 0, "too small": 0}
    for seed in range(60):
        env = kitchen_env("top_burner", seed)
        code = kitchen_stub.write_plan(env.api.get_obj_names(), env.instruction, "",
                                       stub.seeded_rng("kitchen-test", seed))
        seen["wrong knob"] += f"'{env.episode.params['burner']} burner knob" not in code
        seen["wrong direction"] += "assume knobs turn on counter-clockwise" in code
        seen["too small"] += "math.radians(20)" in code
    assert all(0 < n < 20 for n in seen.values()), seen


def test_same_request_same_answer():
    env = kitchen_env("hinge_cabinet", 4)
    request = _request(env, 4)
    rebuilt = LLMRequest(chat(request.messages[0].content, request.messages[1].content), "code_plan", seed=4)
    assert stub.ScriptedTabletopLLM().complete(request).texts == stub.ScriptedTabletopLLM().complete(rebuilt).texts


def _report(env, seed=0):
    view = dahlia.observation_text(env.scene())
    text = dahlia.prompts.reporter_prompt("", [], env.instruction, "", "status ok", view, view)
    return json.loads(stub.ScriptedTabletopLLM().complete(LLMRequest(chat("r", text), "report", seed=seed)).texts[0])


@pytest.mark.parametrize("task", KITCHEN_TASK_NAMES)
def test_reporter_rejects_the_start_and_confirms_the_oracle(task):
    env = kitchen_env(task, 3)
    first = _report(env)
    assert not first["success"] and first["residuals"]
    env.run_oracle()
    assert _report(env) == {"success": True, "residuals": []}


def test_repair_turns_the_knob_the_reporter_names_by_the_missing_angle():
    env = _first("top_burner", lambda e: _opens_negatively(e, f"{e.episode.params['burner']} burner knob"))
    _run(env, _plan(env, wrong_way=True))
    residual = _report(env)["residuals"][0]
    assert "a further -4" in residual["target"]  # about -45 degrees still to go
    feedback = dahlia.render_feedback(1, "ok", None, dahlia.parse_report(json.dumps(_report(env))))
    text = _request(env, 0, feedback).messages[1].content
    answer = stub.ScriptedTabletopLLM().complete(LLMRequest(chat("p", text), "code_plan", seed=0)).texts[0]
    assert residual["object"] in answer and "rotate_obj" in answer
    _run(env, dahlia.extract_code(answer))
    assert env.success()


def test_the_observation_lines_carry_the_joint_readings():
    env = kitchen_env("slider_cabinet", 0)
    records = read_view(dahlia.observation_text(env.scene()))
    cabinet = next(r for r in records if r["kind"] == "slider cabinet")
    assert cabinet["limits"][1] > 0 and math.isfinite(cabinet["q"])


def _json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_bench_table5_json_shape(capsys):
    data = _json(capsys, "bench", "table5", "--seeds", "2", "--tasks", "lift_block,light,top_burner", "--json")
    assert set(data) == {"calvin", "franka_kitchen"}
    assert set(data["calvin"]) == {"lift_block"} and set(data["franka_kitchen"]) == {"light", "top_burner"}
    for cell in [*data["calvin"].values(), *data["franka_kitchen"].values()]:
        assert set(cell) == {"planner_only", "full"} and all(0 <= v <= 100 for v in cell.values())


def test_bench_table5_text_and_oracle(capsys):
    assert main(["bench", "table5", "--seeds", "1", "--tasks", "kettle"]) == 0
    out = capsys.readouterr().out
    assert "Franka Kitchen" in out and "kettle" in out and "[100]" in out
    rates = _json(capsys, "bench", "kitchen-oracle", "--seeds", "2", "--json")
    assert set(rates) == set(KITCHEN_TASK_NAMES)


@pytest.mark.parametrize("args", [["--seeds", "0"], ["--tasks", "lift block"], ["--tasks", ","]])
def test_bench_table5_bad_input_is_one_line_and_exit_2(capsys, args):
    assert main(["bench", "table5", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("lhref: error: ") and err.count("\n") == 1


def test_kitchen_scene_and_run_json(capsys, tmp_path):
    data = _json(capsys, "kitchen", "scene", "--task", "light", "--seed", "2", "--after-oracle", "--json",
                 "--render", str(tmp_path / "scene.png"))
    assert data["success"] and (tmp_path / "scene.png").read_bytes().startswith(b"\x89PNG")
    assert any(r["name"].startswith("light switch") and r["on"] for r in data["scene"]["objects"])
    run = _json(capsys, "kitchen", "run", "--task", "hinge_cabinet", "--seed", "2", "--variant", "planner-only",
                "--json")
    assert run["instruction"].startswith("Open the") and len(run["episodes"]) == 1
    assert isinstance(run["success"], bool)


@pytest.mark.parametrize("args", [["scene", "--task", "A"], ["run", "--task", "light", "--seed", "-2"],
                                  ["run", "--task", "light", "--max-episodes", "0"]])
def test_kitchen_bad_input_is_one_line_and_exit_2(capsys, args):
    assert main(["kitchen", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("lhref: error: ") and err.count("\n") == 1
