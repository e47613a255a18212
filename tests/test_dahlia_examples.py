"""DAHLIA's curriculum (Sec. III-B.4): every example runs in the sandbox on the scene it was written for."""

import pytest

from reference import dahlia
from reference.harness.tabletop import plan_interface, tabletop_env
from reference.dahlia_examples import CURRICULUM, strip_cot
from reference.sandbox import run_plan
from llm_stub.tabletop import ScriptedTabletopLLM


def run_example(example):
    env = tabletop_env(*example.scene)
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(ScriptedTabletopLLM(), interface, seed=0)
    callables = {**interface.callables, **lmps.callables()}
    before = {o["name"]: o["position"] for o in env.scene()["objects"]}
    outcome = run_plan(example.render(), callables, set(interface.action_names),
                       error_types=interface.error_types + (dahlia.LMPError,))
    return env, before, outcome


def test_at_least_six_examples_ordered_simple_to_complex():
    assert len(CURRICULUM) >= 6
    assert [e.complexity for e in CURRICULUM] == sorted(e.complexity for e in CURRICULUM)
    assert len({e.title for e in CURRICULUM}) == len(CURRICULUM)


@pytest.mark.parametrize("example", CURRICULUM, ids=lambda e: f"{e.complexity}-{e.scene[0]}{e.scene[1]}")
def test_example_runs_cleanly_on_its_scene_and_moves_blocks(example):
    env, before, outcome = run_example(example)
    assert outcome.status == "ok", outcome.error
    assert list(example.objects) == [o for o in before], "the objects line is the scene's visible objects"
    moved = [a for a in outcome.actions if a["call"] == "put_first_on_second"]
    assert moved and all(a["ok"] for a in moved)


def test_stacking_examples_build_bottom_up_and_the_uncovering_example_solves_its_scene():
    """Example 2 teaches stack_blocks: each put targets the block put before it. Example 7 uncovers the
    block hidden under the cloth of A seed 2 and stacks it too (the grasps of that scene all succeed)."""
    env, _, outcome = run_example(CURRICULUM[1])
    puts = [a["args"] for a in outcome.actions]
    assert puts[0][1] == "blue zone with obj_id 1" and all(b[1] == a[0] for a, b in zip(puts, puts[1:]))
    env, before, outcome = run_example(CURRICULUM[6])
    assert "small yellow block with obj_id 4" not in before
    assert any(a["args"][0] == "small yellow block with obj_id 4" for a in outcome.actions)
    assert env.success(), env.score().as_dict()


def test_example_one_uses_the_lmps_as_appendix_a_shows():
    env, before, outcome = run_example(CURRICULUM[0])
    after = {o["name"]: o["position"] for o in env.scene()["objects"]}
    yellow = [n for n in before if " yellow block" in n]
    assert yellow and all(0.25 <= after[n][0] <= 0.5 and 0.0 <= after[n][1] <= 0.5 for n in yellow)
    assert all(after[n] == before[n] for n in before if n not in yellow)


def test_examples_contain_cot_comments_and_stripping_removes_only_them():
    for example in CURRICULUM:
        assert "# Think:" in example.code
        stripped = strip_cot(example.code)
        assert "#" not in "".join(line.split("#")[0] if "'" not in line else "" for line in stripped.splitlines() if line.strip().startswith("#"))
        assert [ln for ln in example.code.splitlines() if not ln.strip().startswith("#")] == stripped.splitlines()
