"""The scripted tabletop LLM and reporter (docs/llm-stub.md, tabletop card): reads only its prompt, seeded, documented slips."""

import dataclasses
import json
import math

import pytest

from llm_stub.tabletop import model as stub
from llm_stub.tabletop import adapt
from llm_stub.tabletop.plans import Slips, Writer, break_syntax
from llm_stub.tabletop.repair import repair_plan
from llm_stub.tabletop.tasks import colour_of, family_of, kind_of
from reference import dahlia
from reference.harness.tabletop import TabletopWorld, plan_interface, tabletop_env
from reference.llm import LLMRequest, Message, chat
from reference.sandbox import run_plan
from worlds.tabletop import TASK_NAMES

PLANNER = dahlia.PLANNER_SYSTEM


def planner_text(task, seed, variant=dahlia.FULL, feedback=()):
    env = tabletop_env(task, seed)
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(stub.ScriptedTabletopLLM(), interface, seed)
    doc = dahlia.api_doc(interface, lmps.callables())
    request = dahlia.planner_request(variant, doc, dahlia.arrange_examples(dahlia.CURRICULUM, variant, seed),
                                     env.api.get_obj_names(), env.instruction, feedback, seed)
    return env, request


def writer_for(env, slips):
    names = env.api.get_obj_names()
    family, slots = family_of(env.instruction)
    covers = any(kind_of(n) in ("cloth", "basket") for n in names)
    return family, Writer(slots, slips, sorted({colour_of(n) for n in names if kind_of(n) != "cloth"}), covers)


def test_every_task_instruction_maps_to_a_family():
    for task in TASK_NAMES:
        assert family_of(tabletop_env(task, 0).instruction) is not None, task


@pytest.mark.parametrize("task", TASK_NAMES)
def test_slip_free_plan_of_every_family_runs_in_the_sandbox(task):
    env = tabletop_env(task, 1)
    family, writer = writer_for(env, Slips())
    interface = plan_interface(env.api)
    outcome = run_plan(getattr(writer, family)(), interface.callables, set(interface.action_names),
                       error_types=interface.error_types)
    assert outcome.status == "ok", outcome.error
    assert outcome.actions


def test_every_slip_kind_changes_the_plan_of_some_family():
    for kind in ("colour", "size", "geometry", "concept", "forget", "helper"):
        changed = []
        for task in TASK_NAMES:
            env = tabletop_env(task, 2)
            family, plain = writer_for(env, Slips())
            _, slipped = writer_for(env, Slips(**{kind: True}))
            changed.append(getattr(plain, family)() != getattr(slipped, family)())
        assert any(changed), kind


def test_syntax_slip_is_rejected_with_a_line():
    code = break_syntax("for i in range(2):\n    print(i)\n")
    outcome = run_plan(code, {}, set())
    assert outcome.status == "rejected" and outcome.error["line"] == 1


def test_same_request_same_answer_and_the_answer_depends_only_on_the_request():
    _, request = planner_text("B", 3)
    llm = stub.ScriptedTabletopLLM()
    first = llm.complete(request).texts
    rebuilt = LLMRequest(chat(request.messages[0].content, request.messages[1].content), "code_plan",
                         seed=request.seed)
    assert stub.ScriptedTabletopLLM().complete(rebuilt).texts == first
    assert len(stub.ScriptedTabletopLLM().complete(dataclasses.replace(request, n=3)).texts) == 3


def adaptation_of(request):
    text = request.messages[1].content
    names, instruction = stub.current_task(text)
    return adapt.nearest(stub.shown_examples(text), instruction, f"objects = {names!r}", family_of(instruction)[0])


def test_the_nearest_example_is_found_from_the_texts():
    """A paraphrase of the task is the nearest example; an unseen structure is far from every example."""
    _, request = planner_text("H", 0)
    near = adaptation_of(request)
    assert "bowl that shares its color" in near.example.instruction and near.skill_gap == 0
    _, request = planner_text("G9", 0)
    far = adaptation_of(request)
    assert far.novelty > near.novelty + 0.3 and far.skill_gap == 1.0
    assert adapt.cosine(adapt.words("stack the red blocks"), adapt.words("stack the red blocks")) == pytest.approx(1)
    assert adapt.cosine(adapt.words("stack red"), adapt.words("bowls")) == 0


def test_slip_rates_grow_with_novelty_and_unexplained_length_and_nothing_else():
    example = adapt.ShownExample("objects = []", "x", "y = 1", reasoning=2)
    near = adapt.Adaptation(example, 0.9, 0.0, 2)
    far = adapt.Adaptation(example, 0.3, 0.5, 2)
    unexplained = adapt.Adaptation(example, 0.9, 0.0, 0)
    base = stub.slip_rates("stack_by_size", near, 6, 6)
    assert stub.slip_rates("stack_by_size", far, 6, 6)["concept"] > base["concept"]
    assert stub.slip_rates("stack_by_size", near, 12, 6)["concept"] > base["concept"]
    assert stub.slip_rates("stack_by_size", unexplained, 6, 6)["concept"] == pytest.approx(base["concept"] * 6 / 4)
    flat = stub.Mechanism(novelty_power=0.0)
    assert stub.slip_rates("stack_by_size", far, 6, 6, flat) == stub.slip_rates("stack_by_size", near, 6, 6, flat)


def test_reasoning_comments_and_similar_examples_change_the_rates_but_the_order_does_not():
    _, full = planner_text("D", 0, dahlia.FULL)
    text = full.messages[1].content
    examples = stub.shown_examples(text)
    names, instruction = stub.current_task(text)
    line = f"objects = {names!r}"
    with_cot = adapt.nearest(examples, instruction, line, "stack_selected")
    stripped = [dataclasses.replace(e, reasoning=0) for e in examples]
    assert adapt.nearest(stripped, instruction, line, "stack_selected").explained == 0 < with_cot.explained
    reordered = adapt.nearest(list(reversed(examples)), instruction, line, "stack_selected")
    assert (reordered.similarity, reordered.explained, reordered.example) == (
        with_cot.similarity, with_cot.explained, with_cot.example)


def test_the_stub_has_no_constant_keyed_to_a_variant_or_to_one_variants_prompt():
    """No multiplier for CoT cues, curriculum order, a relevant example or a requirements section: the
    names are gone and no rule looks up a section that only some variants' prompts have."""
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent / "llm_stub"
    sources = {p.name: p.read_text(encoding="utf-8") for p in (root / "tabletop").glob("*.py")}
    for name, source in sources.items():
        for banned in ("COT_CUES", "CURRICULUM_ORDER", "RELEVANT_EXAMPLE", "REQUIREMENTS", "UNCOVER_EXAMPLE",
                       "General Requirements", "Orientations", "# Think:\" in", "planner-only", "\"random\"",
                       "\"cap\"", "\"full\""):
            assert banned not in source, (name, banned)


def test_measured_slip_frequencies_match_the_documented_rates():
    """The model card's rates, measured: 4000 draws at fixed rates give their frequencies."""
    from reference.rng import seeded_rng
    rates = {"concept": 0.3, "geometry": 0.1}
    draws = [stub.draw_slips(seeded_rng(0, "measure", i), "stack_by_size", rates, 0.2) for i in range(4000)]
    for kind, want in (("concept", 0.3), ("geometry", 0.1), ("forget", 0.2), ("colour", stub.PARSE_RATE),
                       ("size", stub.PARSE_RATE), ("helper", stub.HELPER_RATE), ("syntax", stub.SYNTAX_RATE)):
        got = sum(getattr(d, kind) for d in draws) / len(draws)
        assert abs(got - want) < 3 * (want * (1 - want) / len(draws)) ** 0.5 + 0.002, (kind, got, want)


def test_reading_the_current_task_and_examples_from_both_prompt_layouts():
    env, full = planner_text("A", 2)
    _, cap = planner_text("A", 2, dahlia.CAP)
    for request in (full, cap):
        names, instruction = stub.current_task(request.messages[1].content)
        assert names == env.api.get_obj_names() and instruction == env.instruction
        assert len(stub.examples_of(request.messages[1].content)) == len(dahlia.CURRICULUM)


def test_repair_plan_targets_the_residuals_of_the_latest_episode():
    feedback = ("# episode 1: a small red block with obj_id 3 at (0.400, 0.100, 0.020) is not yet stacked on "
                "green zone with obj_id 1.\n"
                "# episode 2: a small blue block with obj_id 4 at (0.400, 0.100, 0.020) is not yet moved to the "
                "top right area.\n"
                "# episode 2: a gray cloth with obj_id 6 at (0.3, 0.1, 0.04) is not yet moved to a free position to "
                "uncover what lies beneath.\n")
    kind, code = repair_plan("stack_all", feedback, _NoSkip())
    assert kind == "targeted"
    assert "obj_id 3" not in code
    assert "put_first_on_second('small blue block with obj_id 4', get_random_free_pos(targ=None, search_area=" in code
    assert "put_first_on_second('gray cloth with obj_id 6', get_random_free_pos(targ=None))" in code
    assert repair_plan("pyramid", feedback, _NoSkip())[0] == "rebuild"
    assert repair_plan("stack_all", "# episode 1: the plan stopped (error) with NameError at line 2: x",
                       _NoSkip()) == ("fresh", "")


class _NoSkip:
    def random(self):
        return 0.99


def snapshot(env):
    world = TabletopWorld(env)
    return world.observe(), world.images()


def _judge(instruction, before, after):
    """The reporter's answer for two snapshots (observation text, images) of a scene."""
    (view_before, images_before), (view_after, images_after) = before, after
    text = dahlia.prompts.reporter_prompt("", dahlia.arrange_examples(dahlia.CURRICULUM, dahlia.FULL, 0), instruction,
                                          "", "status ok", dahlia.observation_text(view_before),
                                          dahlia.observation_text(view_after))
    request = LLMRequest((Message("system", "r"), Message("user", text, images_before + images_after)), "report")
    return json.loads(stub.ScriptedTabletopLLM().complete(request).texts[0])


def test_reporter_mostly_confirms_the_oracles_result_and_rejects_the_initial_scenes():
    """It perceives, so it errs: over A-J and G1-G10, seeds 0-2, it confirms most scenes the oracle solved
    and rejects every initial scene that is not already done."""
    confirmed = solved = rejected = 0
    for task in TASK_NAMES:
        for seed in range(3):
            env = tabletop_env(task, seed)
            before = snapshot(env)
            initially_done = env.success()
            if not initially_done:
                rejected += not _judge(env.instruction, before, before)["success"]
            env.run_oracle()
            if env.success():
                solved += 1
                confirmed += _judge(env.instruction, before, snapshot(env))["success"]
    assert rejected == 60
    assert confirmed >= 0.7 * solved, (confirmed, solved)


def test_reporter_without_pictures_cannot_confirm_anything():
    env = tabletop_env("A", 0)
    env.run_oracle()
    view, _ = snapshot(env)
    assert _judge(env.instruction, (view, ()), (view, ())) == {"success": False, "residuals": []}


def test_reporter_does_not_see_hidden_blocks_but_reports_a_draped_cloth():
    env = tabletop_env("A", 2)  # a cloth hides the yellow block
    shot = snapshot(env)
    verdict = _judge(env.instruction, shot, shot)
    assert all("yellow" not in r["object"] for r in verdict["residuals"])
    assert verdict["residuals"][0]["object"] == "gray cloth with obj_id 6"
    assert verdict["residuals"][0]["action"] == "moved"


def test_perceived_positions_are_within_a_pixel_or_two_of_the_truth():
    from llm_stub.tabletop import vision
    env = tabletop_env("F", 3)
    view, images = snapshot(env)
    camera = vision.read_camera(dahlia.observation_text(view))
    rgb, depth = (vision.decode_png(vision.png_from_data_url(u)) for u in images)
    seen = vision.perceive(rgb, depth, camera, env.api.get_obj_names())
    truth = {o["name"]: o["position"] for o in env.scene()["objects"]}
    blocks = [r for r in seen.records if r["kind"] == "block"]
    assert blocks and rgb.shape[:2] == depth.shape
    for r in blocks:  # names may be swapped between blocks of one colour: compare with the nearest such block
        near = min(math.dist(r["position"][:2], p[:2]) for n, p in truth.items() if " block " in n)
        assert near <= 2.0 / camera.px_per_m


def test_png_decoder_reads_every_filter_type():
    """The reporter's PNG reader undoes all five row filters (our camera writes filter 0 only)."""
    import struct
    import zlib
    from llm_stub.tabletop import vision
    from worlds.tabletop.png import _chunk
    rows = [bytes([0, 10, 20, 30, 40, 50, 60]), bytes([1, 10, 20, 30, 1, 1, 1]), bytes([2, 5, 5, 5, 5, 5, 5]),
            bytes([3, 0, 0, 0, 0, 0, 0]), bytes([4, 1, 2, 3, 4, 5, 6])]
    png = (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 5, 8, 2, 0, 0, 0))
           + _chunk(b"IDAT", zlib.compress(b"".join(rows))) + _chunk(b"IEND", b""))
    image = vision.decode_png(png)
    assert image[0].tolist() == [[10, 20, 30], [40, 50, 60]]
    assert image[1].tolist() == [[10, 20, 30], [11, 21, 31]]  # Sub
    assert image[2].tolist() == [[15, 25, 35], [16, 26, 36]]  # Up
    assert image[3].tolist() == [[7, 12, 17], [11, 19, 26]]  # Average: prev // 2 + left // 2
    assert image[4, 0].tolist() == [8, 14, 20]  # Paeth with nothing on the left: the pixel above


def test_the_reporter_knows_none_of_the_checkers_constants():
    """Its modules import no world and contain no number the task checkers use (pitches, tolerances,
    thresholds, area scale), so it cannot judge by the checkers' own rules."""
    import ast
    import importlib
    from pathlib import Path
    checker_values = set()
    for name in ("goals", "generated_structures", "generated_circles", "original_stacking", "skills", "scene"):
        module = importlib.import_module(f"worlds.tabletop.tasks.{name}")
        checker_values |= {round(float(v), 6) for k, v in vars(module).items()
                           if k.isupper() and isinstance(v, float) and any(w in k for w in ("TOLERANCE", "PITCH", "SCALE", "THRESHOLD"))}
    assert {0.042, 0.08, 0.015, 1.2} <= checker_values
    root = Path(__file__).resolve().parent.parent / "llm_stub"
    for path in (root / "tabletop" / "reporter.py", root / "tabletop" / "vision.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        numbers = {round(float(n.value), 6) for n in ast.walk(tree)
                   if isinstance(n, ast.Constant) and isinstance(n.value, float)}
        assert not numbers & checker_values, (path.name, numbers & checker_values)
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        assert not {m for m in imported if m.startswith("worlds")}


def test_lmp_answers():
    ctxt = "objects = ['small yellow block with obj_id 1', 'small red block with obj_id 2', 'blue zone with obj_id 3']"
    ask = lambda purpose, text: stub.ScriptedTabletopLLM().complete(LLMRequest(chat("s", text), purpose)).texts[0]
    names = ask("parse_obj_name", dahlia.prompts.parse_obj_name_prompt("movable yellow blocks, return a list", ctxt))
    assert eval(names) == ["small yellow block with obj_id 1"]
    zone = ask("parse_obj_name", dahlia.prompts.parse_obj_name_prompt("the blue zone, return one object name", ctxt))
    assert eval(zone) == "blue zone with obj_id 3"
    box = ask("parse_position", dahlia.prompts.parse_position_prompt("the top right area as a box", ""))
    assert eval(box) == [0.25, 0.0, 0.5, 0.5]
    helper = ask("parse_function", dahlia.prompts.parse_function_prompt("stack_blocks", "stack_blocks(b, z)", ""))
    assert "def stack_blocks(objs, base):" in helper
    unknown = dahlia.extract_code(ask("parse_function", dahlia.prompts.parse_function_prompt("fly", "fly()", "")))
    assert run_plan(unknown + "fly()\n", {}, set()).error["type"] == "ValueError"


def test_the_stub_imports_no_live_world_and_no_algorithm():
    """Design rule: the scripted LLM sees only the request; it never touches a world, the loop or a variant."""
    import ast
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent / "llm_stub"
    for path in sorted((root / "tabletop").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        imported |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert not {m for m in imported if m.startswith(("worlds", "reference.dahlia", "reference.commands",
                                                          "reference.sandbox"))}, path.name


def test_an_unclosed_fence_runs_to_the_end_of_the_answer():
    # an answer cut at its token cap inside the block (docs/spec-notes.md R5)
    assert dahlia.extract_code('Plan:\n```python\nput_first_on_second("red block", "bowl")\nput_fi') == \
        'put_first_on_second("red block", "bowl")\nput_fi\n'
    assert dahlia.extract_code("```python\na = 1\n```\ntext\n```py\nb = 2\n") == "a = 1\n\nb = 2\n"
    assert dahlia.extract_code("```python\na = 1\n```\nno more code") == "a = 1\n"
    assert dahlia.extract_code("just code()\n") == "just code()\n" and dahlia.extract_code("  \n") == ""
