"""The Table V checkers on hand-built final states: each subtask satisfied and violated."""

from __future__ import annotations

import copy
import math

import pytest

from worlds.tabletop.kitchen_env import KitchenEnv
from worlds.tabletop.kitchen_tasks import KITCHEN_TASK_NAMES, check


def _episode(task: str, seed: int = 3):
    env = KitchenEnv()
    env.reset(task, seed)
    return env.initial_state(), env.episode.params


def _fixture(state: dict, prefix: str) -> dict:
    return next(f for f in state["fixtures"] if f["name"].startswith(prefix + " with"))


def _set_opening(state: dict, prefix: str, amount: float) -> dict:
    """A copy of the state with the fixture opened by `amount` in its opening direction."""
    state = copy.deepcopy(state)
    rec = _fixture(state, prefix)
    rec["q"] = amount if rec["limits"][1] > 0 else -amount
    return state


OPENINGS = {  # task -> (fixture prefix from params, satisfied opening, violated openings)
    "open_slide_door": (lambda p: "sliding door", 0.13, (0.0, 0.11)),
    "open_drawer": (lambda p: "drawer", 0.11, (0.0, 0.09)),
    "slider_cabinet": (lambda p: "slider cabinet", 0.16, (0.0, 0.14)),
    "microwave": (lambda p: "microwave door", math.radians(50), (0.0, math.radians(40))),
    "hinge_cabinet": (lambda p: f"{p['side']} hinge cabinet door", math.radians(65), (0.0, math.radians(55))),
    "top_burner": (lambda p: f"{p['burner']} burner knob", math.radians(45), (0.0, math.radians(20), math.radians(60))),
    "bottom_burner": (lambda p: f"{p['burner']} burner knob", math.radians(52), (math.radians(-45), math.radians(90))),
}


@pytest.mark.parametrize("task", sorted(OPENINGS))
def test_joint_checkers(task):
    initial, params = _episode(task)
    prefix, good, bads = OPENINGS[task]
    assert not check(task, initial, initial, params).success
    assert check(task, initial, _set_opening(initial, prefix(params), good), params).success
    for bad in bads:
        assert not check(task, initial, _set_opening(initial, prefix(params), bad), params).success


def test_a_knob_turned_the_wrong_way_fails_even_by_45_degrees():
    initial, params = _episode("top_burner")
    final = copy.deepcopy(initial)
    rec = _fixture(final, f"{params['burner']} burner knob")
    rec["q"] = -math.copysign(math.radians(45), rec["limits"][1] or rec["limits"][0])
    assert not check("top_burner", initial, final, params).success


def test_the_wrong_knob_fails():
    initial, params = _episode("bottom_burner")
    other = next(f["name"].split(" with")[0] for f in initial["fixtures"]
                 if f["kind"] == "knob" and not f["name"].startswith(params["burner"] + " burner"))
    assert not check("bottom_burner", initial, _set_opening(initial, other, math.radians(45)), params).success


@pytest.mark.parametrize("task,prefix", [("turn_on_switch", "switch"), ("light", "light switch")])
def test_switch_checkers_read_the_flag(task, prefix):
    initial, params = _episode(task)
    final = copy.deepcopy(initial)
    assert not check(task, initial, final, params).success
    _fixture(final, prefix)["on"] = True
    assert check(task, initial, final, params).success
    if task == "turn_on_switch":  # the button lighting up is not the switch
        wrong = copy.deepcopy(initial)
        _fixture(wrong, "button")["on"] = True
        assert not check(task, initial, wrong, params).success


def test_kettle_checker():
    initial, params = _episode("kettle")
    final = copy.deepcopy(initial)
    plate = _fixture(final, f"{params['burner']} burner")
    final["kettle"]["pos"] = [plate["anchor"][0] + 0.03, plate["anchor"][1] - 0.03]
    assert check("kettle", initial, final, params).success
    final["kettle"]["pos"] = [plate["anchor"][0] + 0.04, plate["anchor"][1] + 0.04]
    assert not check("kettle", initial, final, params).success


def _block(state, colour):
    return next(o for o in state["objects"] if o["color"] == colour)


def test_lift_checker_needs_the_right_block_held_5_cm_up():
    initial, params = _episode("lift_block")
    final = copy.deepcopy(initial)
    block = _block(final, params["color"])
    block["pos"][2] = 0.08 + block["size"] / 2
    assert not check("lift_block", initial, final, params).success  # high but not held
    final["held"] = block["id"]
    assert check("lift_block", initial, final, params).success
    block["pos"][2] = 0.03 + block["size"] / 2
    assert not check("lift_block", initial, final, params).success  # held too low
    other = next(o for o in final["objects"] if o["color"] != params["color"])
    final["held"], other["pos"][2] = other["id"], 0.1
    assert not check("lift_block", initial, final, params).success  # the wrong block


def test_rotate_checker_direction_and_angle():
    initial, params = _episode("rotate_block")
    sign = -1 if params["direction"] == "right" else 1
    start = _block(initial, params["color"])["yaw"]
    for turn, ok in ((params["degrees"], True), (params["degrees"] + 12, True), (params["degrees"] / 2, False),
                     (-params["degrees"], False), (0, False)):
        final = copy.deepcopy(initial)
        _block(final, params["color"])["yaw"] = start + sign * math.radians(turn)
        assert check("rotate_block", initial, final, params).success is ok, turn


def test_every_subtask_has_a_checker_test():
    covered = set(OPENINGS) | {"turn_on_switch", "light", "kettle", "lift_block", "rotate_block"}
    assert covered == set(KITCHEN_TASK_NAMES)
