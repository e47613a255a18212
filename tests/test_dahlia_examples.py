"""DAHLIA's examples (Sec. III-B.4): each runs on its scene, and none of them leaks a benchmark episode."""

import re

import pytest

from reference import dahlia
from reference.commands.dahlia import TABLE3, TABLE4
from reference.dahlia_examples import CURRICULUM, EXAMPLE_SEEDS, EXTRA, POOL, strip_cot
from reference.harness.tabletop import plan_interface, tabletop_env
from reference.sandbox import run_plan
from llm_stub.tabletop import ScriptedTabletopLLM
from llm_stub.tabletop.tasks import SEEN, family_of

BENCHMARK_SEEDS = range(50)  # the seeds of Tables III and IV


def run_example(example):
    env = tabletop_env(*example.scene)
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(ScriptedTabletopLLM(), interface, seed=0)
    callables, outcomes = dahlia.track_outcomes({**interface.callables, **lmps.callables()}, interface.action_names)
    before = {o["name"]: o["position"] for o in env.scene()["objects"]}
    outcome = run_plan(example.render(), callables, set(interface.action_names),
                       error_types=interface.error_types + (dahlia.LMPError,))
    outcome.actions = dahlia.mark_failed_actions(outcome.actions, outcomes)
    return env, before, outcome


def words(text: str) -> set[str]:
    return set(re.findall(r"[a-z]+", text.lower())) - {"with", "obj", "id"}


def jaccard(a, b) -> float:
    return len(a & b) / len(a | b) if a | b else 1.0


def object_kinds(names) -> set[tuple[str, int]]:
    """The scene as a multiset of (name without its id, count): two scenes of the same objects compare equal."""
    bare = [re.sub(r" with obj_id \d+$", "", n) for n in names]
    return {(b, bare[:i + 1].count(b)) for i, b in enumerate(bare)}


def test_at_least_six_examples_ordered_simple_to_complex_and_the_pool_is_larger():
    assert len(CURRICULUM) >= 6
    assert [e.complexity for e in POOL] == sorted(e.complexity for e in POOL)
    assert len({e.title for e in POOL}) == len(POOL)
    assert len(POOL) > len(CURRICULUM) and POOL[:len(CURRICULUM)] == CURRICULUM and EXTRA


@pytest.mark.parametrize("example", POOL, ids=lambda e: f"{e.complexity}-{e.scene[0]}{e.scene[1]}")
def test_example_runs_cleanly_on_its_scene_and_moves_blocks(example):
    env, before, outcome = run_example(example)
    assert outcome.status == "ok", outcome.error
    assert list(example.objects) == [o for o in before], "the objects line is the scene's visible objects"
    moved = [a for a in outcome.actions if a["call"] == "put_first_on_second"]
    assert moved and any(a["ok"] for a in moved), "a failed grasp is ok: false; some puts succeed"


def test_examples_are_apart_from_every_benchmark_episode():
    """No example's (objects, seed, instruction) equals or nearly equals an episode of Tables III/IV at any of
    their seeds: the seeds are disjoint, and the instruction is far from the episode's even where the objects
    coincide (small scenes repeat their objects across seeds)."""
    assert max(BENCHMARK_SEEDS) < EXAMPLE_SEEDS.start
    for example in POOL:
        assert example.scene[1] in EXAMPLE_SEEDS and example.scene[0] in TABLE3
    checked = 0
    for task in TABLE3 + TABLE4:
        for seed in BENCHMARK_SEEDS:
            env = tabletop_env(task, seed)
            names, instruction = env.api.get_obj_names(), env.instruction
            for example in POOL:
                assert (task, seed) != example.scene
                near_text = jaccard(words(example.instruction), words(instruction))
                assert near_text < 0.7, (example.title, task, seed, instruction)
                same_objects = jaccard(object_kinds(example.objects), object_kinds(names)) >= 0.8
                assert not (same_objects and near_text >= 0.5), (example.title, task, seed)
                checked += 1
    assert checked == 20 * len(BENCHMARK_SEEDS) * len(POOL)


def test_the_leak_check_catches_a_near_copy():
    """The measure above flags the kind of example the curriculum once had (scene A/0, reworded)."""
    env = tabletop_env("A", 0)
    copy_text = env.instruction.replace("Stack all blocks", "Stack all the blocks")
    assert jaccard(words(copy_text), words(env.instruction)) >= 0.7
    assert jaccard(object_kinds(env.api.get_obj_names()), object_kinds(env.api.get_obj_names())) >= 0.8


def test_no_example_teaches_an_unseen_task():
    """Every example is of the original pool; none reads as a G1-G10 instruction or uses their geometry
    (rotated frames, trigonometry, normalised layouts)."""
    for example in POOL:
        found = family_of(example.instruction)
        assert found is None or found[0] in SEEN
        for cue in ("math.", "get_obj_rot", "denormalize", "circle", "pyramid", "cube", "fixture", "line"):
            assert cue not in example.code and cue not in example.instruction.lower(), (example.title, cue)


def test_stacking_examples_build_bottom_up_and_the_uncovering_example_solves_its_scene():
    """Example 2 teaches stack_blocks: each put targets the block put before it. Example 7 uncovers the
    block hidden under the cloth of its scene and stacks it too."""
    env, _, outcome = run_example(CURRICULUM[1])
    puts = [a["args"] for a in outcome.actions]
    assert puts[0][1] == "green zone with obj_id 2" and all(b[1] == a[0] for a, b in zip(puts, puts[1:]))
    env, before, outcome = run_example(CURRICULUM[6])
    assert "small yellow block with obj_id 3" not in before
    assert any(a["args"][0] == "small yellow block with obj_id 3" for a in outcome.actions)


def test_example_one_uses_the_lmps_as_appendix_a_shows_and_its_failed_grasp_is_logged():
    """On its scene the second grasp fails (the world's seeded 2%): that put is ``ok: false`` and moved nothing."""
    env, before, outcome = run_example(CURRICULUM[0])
    after = {o["name"]: o["position"] for o in env.scene()["objects"]}
    purple = [n for n in before if " purple block" in n]
    placed = {a["args"][0] for a in outcome.actions if a["ok"]}
    failed = {a["args"][0] for a in outcome.actions if not a["ok"]}
    assert placed | failed == set(purple) and failed == {"small purple block with obj_id 3"}
    assert all(0.25 <= after[n][0] <= 0.5 and 0.0 <= after[n][1] <= 0.5 for n in placed)
    assert all(after[n] == before[n] for n in before if n not in placed)


def test_examples_contain_cot_comments_and_stripping_removes_only_them():
    for example in POOL:
        assert "# Think:" in example.code
        stripped = strip_cot(example.code)
        assert not any(line.strip().startswith("#") for line in stripped.splitlines())
        assert [ln for ln in example.code.splitlines() if not ln.strip().startswith("#")] == stripped.splitlines()
