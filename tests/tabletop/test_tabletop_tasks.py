"""Task pool A-J, G1-G10 (DAHLIA Fig. 3): seeded scenes, instruction text, oracles on a few seeds."""

from __future__ import annotations

import re
import string

import pytest

from worlds.tabletop import TASK_NAMES, TASKS, TabletopEnv, TabletopError, frame
from worlds.tabletop.geometry import overlap_area
from worlds.tabletop.objects import footprints

ORACLE_SEEDS = (0, 7)


def test_the_pool_is_fig3s_twenty_tasks_in_order():
    assert TASK_NAMES == tuple("ABCDEFGHIJ") + tuple(f"G{i}" for i in range(1, 11))
    assert all(TASKS[t].family == ("original" if len(t) == 1 else "generated") for t in TASK_NAMES)


@pytest.mark.parametrize("task", TASK_NAMES)
def test_scene_is_seeded_and_instruction_fills_the_template(task):
    a, b, c = TASKS[task].generate(11), TASKS[task].generate(11), TASKS[task].generate(12)
    assert a == b and a != c
    fields = {f for _, f, _, _ in string.Formatter().parse(TASKS[task].template) if f}
    assert set(a.params) == fields  # params are exactly the instruction's slots
    assert a.instruction == TASKS[task].template.format(**a.params)
    assert "{" not in a.instruction and "[" not in a.instruction.replace("[(0,0,0),(a,0,0),(0,a,0)]", "")


@pytest.mark.parametrize("task", TASK_NAMES)
def test_initial_scene_is_on_the_table_apart_and_unsolved(task):
    for seed in (1, 2, 3):
        env = TabletopEnv()
        env.reset(task, seed)
        world = env.world
        solid = [o for o in world.objects.values() if o.kind in ("block", "bowl", "ball", "fixture") and o.level == 0]
        for i, a in enumerate(solid):
            assert all(frame.on_table(x, y) for piece in footprints(a) for x, y in piece)
            for b in solid[i + 1:]:
                assert all(overlap_area(p, q) == 0.0 for p in footprints(a) for q in footprints(b))
        score = env.score()
        assert not score.success and score.goals_total > 0


@pytest.mark.parametrize("task", TASK_NAMES)
def test_oracle_solves_a_few_seeds_through_the_api(task):
    for seed in ORACLE_SEEDS:
        env = TabletopEnv()
        env.reset(task, seed)
        env.run_oracle()
        score = env.score()
        assert score.success, (seed, score.unmet)
        assert score.partial == 1.0


def test_occluders_appear_in_some_scenes_and_hide_what_they_cover():
    hidden = 0
    for task in ("A", "C", "F", "H"):
        for seed in range(10):
            env = TabletopEnv()
            env.reset(task, seed)
            seen = {o["name"] for o in env.scene()["objects"]}
            for rec in env.state()["objects"]:
                if rec["covered_by"] is not None:
                    hidden += 1
                    assert rec["name"] not in seen
    assert hidden > 0


def test_reset_rejects_unknown_tasks_and_bad_seeds():
    env = TabletopEnv()
    for task, seed, message in [("K", 0, "unknown task"), ("g1", 0, "unknown task"), (None, 0, "unknown task"),
                                ("A", -1, "non-negative"), ("A", 1.5, "non-negative"), ("A", True, "non-negative")]:
        with pytest.raises(TabletopError, match=message):
            env.reset(task, seed)
    with pytest.raises(TabletopError, match="reset"):
        env.scene()


def test_scene_is_plain_json_ordered_by_id():
    import json
    env = TabletopEnv()
    env.reset("H", 4)
    scene = env.scene()
    json.dumps(scene, allow_nan=False)
    ids = [int(re.search(r"(\d+)$", o["name"]).group(1)) for o in scene["objects"]]
    assert ids == sorted(ids)
    assert set(scene["objects"][0]) == {"name", "kind", "color", "size_name", "size", "position", "yaw", "level",
                                        "rests_on"}
