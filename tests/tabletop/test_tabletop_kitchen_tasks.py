"""The Table V subtasks: seeded scenes with distractors, determinism, oracles, the harness's bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from worlds.tabletop.errors import TabletopError
from worlds.tabletop.kitchen_env import KitchenEnv
from worlds.tabletop.kitchen_tasks import CALVIN, FRANKA, KITCHEN_TASK_NAMES

ROOT = Path(__file__).resolve().parents[2]


def _run(task: str, seed: int) -> tuple[str, str, bool]:
    env = KitchenEnv()
    env.reset(task, seed)
    start = env.state_hash()
    env.run_oracle()
    return start, env.state_hash(), env.success()


def test_the_twelve_subtasks_are_named_as_in_the_issue():
    assert CALVIN == ("lift_block", "rotate_block", "turn_on_switch", "open_slide_door", "open_drawer")
    assert FRANKA == ("microwave", "kettle", "light", "top_burner", "bottom_burner", "slider_cabinet",
                      "hinge_cabinet")


@pytest.mark.parametrize("task", KITCHEN_TASK_NAMES)
def test_oracle_solves_a_few_seeds_and_nothing_starts_solved(task):
    for seed in range(4):
        env = KitchenEnv()
        env.reset(task, seed)
        assert not env.success(), (task, seed)
        env.run_oracle()
        assert env.success(), (task, seed, env.score().unmet)


@pytest.mark.parametrize("task", KITCHEN_TASK_NAMES)
def test_same_seed_same_episode(task):
    assert _run(task, 7) == _run(task, 7)
    assert _run(task, 7)[0] != _run(task, 8)[0]  # the seed matters


def test_identical_under_another_hash_seed():
    code = ("import json; from worlds.tabletop.kitchen_env import KitchenEnv\n"
            "from worlds.tabletop.kitchen_tasks import KITCHEN_TASK_NAMES\nout = []\n"
            "for t in KITCHEN_TASK_NAMES:\n e = KitchenEnv(); e.reset(t, 5); e.run_oracle()\n"
            " out.append((e.instruction, e.state_hash()))\nprint(json.dumps(out))\n")
    runs = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": h}).stdout for h in ("0", "4242")]
    assert runs[0] == runs[1] and len(json.loads(runs[0])) == 12


def test_scenes_hold_distractors_of_the_target_kind():
    env = KitchenEnv()
    names = env.reset("top_burner", 0).get_obj_names()
    assert sum(n.split(" with")[0].endswith("burner knob") for n in names) == 4
    assert sum(n.split(" with")[0].endswith(" switch") for n in names) == 2  # light and fan
    assert sum(n.split(" with")[0].endswith("hinge cabinet door") for n in names) == 2
    names = env.reset("turn_on_switch", 0).get_obj_names()
    assert any(n.startswith("button ") for n in names) and any(n.startswith("switch ") for n in names)
    assert sum(" block " in n for n in names) == 3


def test_opening_directions_vary_with_the_seed():
    signs = set()
    for seed in range(12):
        api = KitchenEnv().reset("top_burner", seed)
        knob = next(n for n in api.get_obj_names() if n.split(" with")[0].endswith("burner knob"))
        signs.add(api.get_joint_limits(knob)[1] > 0)
    assert signs == {True, False}


def test_instructions_name_their_slots():
    env = KitchenEnv()
    env.reset("hinge_cabinet", 1)
    assert env.instruction == f"Open the {env.episode.params['side']} door of the hinge cabinet."
    env.reset("rotate_block", 1)
    p = env.episode.params
    assert env.instruction.startswith(f"Rotate the {p['color']} block {p['degrees']} degrees to the {p['direction']}")


@pytest.mark.parametrize("task,seed", [("A", 0), ("kitchen", 0), (3, 0), ("open_drawer", -1), ("open_drawer", True),
                                       ("open_drawer", 1.5)])
def test_reset_rejects_bad_task_or_seed(task, seed):
    with pytest.raises(TabletopError):
        KitchenEnv().reset(task, seed)


def test_env_before_reset_is_an_error():
    with pytest.raises(TabletopError):
        KitchenEnv().scene()


def test_scene_shows_joint_readings_and_held_blocks():
    env = KitchenEnv()
    api = env.reset("lift_block", 2)
    block = next(n for n in api.get_obj_names() if " block " in n)
    for _ in range(3):
        api.lift_obj(block, 0.12)
    rec = next(o for o in env.scene()["objects"] if o["name"] == block)
    assert rec["held"] and rec["position"][2] == pytest.approx(0.12 + 0.02)
    drawer = next(o for o in env.scene()["objects"] if o.get("kind") == "drawer")
    assert set(drawer) >= {"q", "limits", "position", "joint"}


def test_render_draws_the_fixtures_where_they_are():
    env = KitchenEnv()
    env.reset("open_drawer", 0)
    closed = env.render_png()
    assert closed.startswith(b"\x89PNG\r\n\x1a\n") and closed == env.render_png()
    env.run_oracle()
    assert env.success() and env.render_png() != closed  # the drawer's handle moved
