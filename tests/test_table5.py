"""DAHLIA Table V on the kitchen: the scripted LLM's kitchen skills, errors and reporter; `lhref bench table5`."""

from __future__ import annotations

import json

import pytest

from llm_stub.tabletop import kitchen as kitchen_stub
from llm_stub.tabletop import model as stub
from llm_stub.tabletop.kitchen import TARGETS, read, skill
from reference import dahlia
from reference.cli import main
from reference.harness.kitchen import KitchenWorld, kitchen_env, plan_interface
from reference.harness.tabletop import tabletop_env
from reference.llm import LLMRequest, Message, chat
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


def _report(env, seed=0, before=None, images=True):
    """The reporter's verdict on the scene now, from the kitchen camera's images (the text holds only names)."""
    world = KitchenWorld(env)
    view = dahlia.observation_text(world.observe())
    shots = (before or world.images()) + world.images()
    text = dahlia.prompts.reporter_prompt("", [], env.instruction, "", "status ok", view, view)
    request = LLMRequest((Message("system", "r"), Message("user", text, shots if images else ())), "report", seed=seed)
    return json.loads(stub.ScriptedTabletopLLM().complete(request).texts[0])


@pytest.mark.parametrize("task", KITCHEN_TASK_NAMES)
def test_reporter_rejects_the_start_and_confirms_the_oracle(task):
    env = kitchen_env(task, 3)
    first = _report(env)
    assert not first["success"] and first["residuals"]
    env.run_oracle()
    assert _report(env) == {"success": True, "residuals": []}


def test_the_reporter_sees_only_names_and_pictures():
    """No joint reading, limit or on flag reaches the reporter's text; without images it confirms nothing."""
    env = kitchen_env("slider_cabinet", 0)
    view = dahlia.observation_text(KitchenWorld(env).observe())
    assert "camera:" in view and all(word not in view for word in ('"q"', "limits", '"on"', "position"))
    env.run_oracle()
    assert _report(env, images=False) == {"success": False, "residuals": []}
    import llm_stub.tabletop.kitchen_reporter as reporter
    import llm_stub.tabletop.kitchen_vision as kitchen_vision
    for module in (reporter, kitchen_vision):
        source = open(module.__file__, encoding="utf-8").read()
        assert "from worlds" not in source and "import worlds" not in source and "kitchen_tasks" not in source


def test_a_quarter_turn_of_a_square_block_is_invisible_to_the_camera():
    """A limit of perceiving: a block turned by 90 degrees looks as it did, so an untouched block passes."""
    env = _first("rotate_block", lambda e: e.episode.params["degrees"] == 90)
    assert not env.success() and _report(env)["success"]
    env = _first("rotate_block", lambda e: e.episode.params["degrees"] == 45)
    assert not env.success() and not _report(env)["success"]


def test_repair_turns_the_knob_the_reporter_names_by_the_missing_angle():
    """A knob turned too little shows which way it opens, so the reporter names the rest of the turn."""
    env = _first("top_burner", lambda e: _opens_negatively(e, f"{e.episode.params['burner']} burner knob"))
    _run(env, _plan(env, small=True))  # 20 degrees of 45
    residual = _report(env)["residuals"][0]
    assert "a further -2" in residual["target"]  # about -25 degrees still to go
    feedback = dahlia.render_feedback(1, "ok", None, dahlia.parse_report(json.dumps(_report(env))))
    text = _request(env, 0, feedback).messages[1].content
    answer = stub.ScriptedTabletopLLM().complete(LLMRequest(chat("p", text), "code_plan", seed=0)).texts[0]
    assert residual["object"] in answer and "rotate_obj" in answer
    _run(env, dahlia.extract_code(answer))
    assert env.success() and _report(env)["success"]


def test_an_untouched_knob_gets_no_amount_and_the_planner_writes_a_fresh_plan():
    env = _first("top_burner", lambda e: _opens_negatively(e, f"{e.episode.params['burner']} burner knob"))
    knob = f"{env.episode.params['burner']} burner knob"
    env.kitchen.fixture(kitchen_stub._find(env.api.get_obj_names(), knob)).q = 0.0  # exactly off (scenes start near it)
    _run(env, _plan(env, wrong_way=True))  # turned against its limit: it did not move
    residual = _report(env)["residuals"][0]
    assert residual["action"] == "turned" and "a further" not in residual["target"]
    feedback = dahlia.render_feedback(1, "ok", None, dahlia.parse_report(json.dumps(_report(env))))
    answer = stub.ScriptedTabletopLLM().complete(LLMRequest(chat("p", _request(env, 0, feedback).messages[1].content),
                                                            "code_plan", seed=0)).texts[0]
    assert "get_joint_limits" in answer or "direction = 1" in answer  # a whole plan, not a blind turn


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
