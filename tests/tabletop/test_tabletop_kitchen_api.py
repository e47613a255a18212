"""The kitchen API (DAHLIA Sec. IV: the interface wrapped in the tabletop's naming): results and bad arguments."""

from __future__ import annotations

import math

import pytest

from worlds.tabletop.api import TabletopAPI
from worlds.tabletop.errors import TabletopError
from worlds.tabletop.kitchen_api import KitchenAPI
from worlds.tabletop.kitchen_env import KitchenEnv

KITCHEN_METHODS = {"get_joint_state", "get_joint_limits", "is_obj_on", "slide_obj", "rotate_obj", "press_obj",
                   "lift_obj"}


def _env(task: str, seed: int = 0):
    env = KitchenEnv()
    return env, env.reset(task, seed)


def _name(api, base: str) -> str:
    return next(n for n in api.get_obj_names() if n.split(" with obj_id")[0] == base)


def test_public_methods_are_the_tabletop_ones_plus_the_kitchen_verbs():
    public = lambda cls: {n for n in dir(cls) if not n.startswith("_")}  # noqa: E731
    assert public(KitchenAPI) == public(TabletopAPI) | KITCHEN_METHODS
    for name in public(KitchenAPI):
        doc = getattr(KitchenAPI, name).__doc__
        assert doc and doc.startswith(f"{name}("), name  # the prompt's API section is built from these


def test_names_are_ordered_by_obj_id_and_include_fixtures_and_kettle():
    _, api = _env("kettle")
    names = api.get_obj_names()
    ids = [int(n.rsplit(" ", 1)[1]) for n in names]
    assert ids == sorted(ids) and "kettle with obj_id 15" in names
    assert "top left burner knob with obj_id 9" in names


def test_plain_data_out():
    _, api = _env("microwave")
    door = _name(api, "microwave door")
    assert isinstance(api.get_joint_state(door), float)
    assert all(isinstance(v, float) for v in api.get_joint_limits(door))
    assert isinstance(api.get_obj_pos([door, _name(api, "kettle")]), list)
    assert isinstance(api.is_obj_on(_name(api, "light switch")), bool)


def test_knob_turns_by_the_commanded_angle_within_its_limits():
    _, api = _env("top_burner", 1)
    knob = next(n for n in api.get_obj_names() if n.split(" with")[0].endswith("burner knob"))
    lower, upper = api.get_joint_limits(knob)
    direction = 1 if upper > 0 else -1
    start = api.get_joint_state(knob)
    api.rotate_obj(knob, direction * math.radians(30))
    moved = api.get_joint_state(knob) - start
    assert moved == 0.0 or abs(moved - direction * math.radians(30)) <= math.radians(3)  # a slip moves nothing
    api.rotate_obj(knob, direction * 10.0 / 3)  # far past the limit: the limit holds
    assert lower <= api.get_joint_state(knob) <= upper


def test_press_flips_a_light_switch():
    env, api = _env("light", 0)
    light = _name(api, "light switch")
    flips = 0
    for _ in range(4):
        before = api.is_obj_on(light)
        api.press_obj(light)
        flips += api.is_obj_on(light) != before
    assert flips >= 3  # a press can miss now and then, but not often


def test_lift_and_put_back():
    env, api = _env("lift_block", 0)
    block = next(n for n in api.get_obj_names() if " block " in n)
    for _ in range(3):
        api.lift_obj(block, 0.1)
    assert api.get_obj_pos(block)[0][2] == pytest.approx(0.12)
    api.put_first_on_second(block, [0.6, 0.3])
    assert env.kitchen.held is None  # set down first, even when the grasp of the put then fails
    assert api.get_obj_pos(block)[0][2] == pytest.approx(0.02)


def test_rotate_block_changes_its_yaw_in_place():
    env, api = _env("rotate_block", 0)
    block = next(n for n in api.get_obj_names() if " block " in n)
    pos, yaw = api.get_obj_pos(block)[0], env.kitchen.world.by_name(block).yaw
    api.rotate_obj(block, -math.radians(60))
    obj = env.kitchen.world.by_name(block)
    turned = (obj.yaw - yaw + math.pi) % (2 * math.pi) - math.pi
    assert turned == 0.0 or abs(turned + math.radians(60)) < math.radians(5)
    assert math.hypot(obj.x - pos[0], obj.y - pos[1]) < 0.01


BAD_CALLS = [
    ("slide_obj", ("{microwave door}", 0.1)),  # a door does not slide
    ("slide_obj", ("{slider cabinet}", float("nan"))),
    ("slide_obj", ("{slider cabinet}", 5.0)),
    ("slide_obj", ("{slider cabinet}", "0.1")),
    ("slide_obj", ("no such thing", 0.1)),
    ("slide_obj", (["{slider cabinet}"], 0.1)),
    ("rotate_obj", ("{slider cabinet}", 0.5)),
    ("rotate_obj", ("{light switch}", 0.5)),
    ("rotate_obj", ("{microwave door}", True)),
    ("rotate_obj", ("{microwave door}", 100.0)),
    ("press_obj", ("{top left burner knob}", )),
    ("press_obj", (3, )),
    ("is_obj_on", ("{microwave door}", )),
    ("get_joint_state", ("{light switch}", )),
    ("get_joint_limits", ("{top left burner}", )),
    ("lift_obj", ("{kettle}", 0.1)),
    ("lift_obj", ("{top left burner knob}", 0.1)),
    ("put_first_on_second", ("{microwave door}", [0.5, 0.0])),
    ("put_first_on_second", ("{kettle}", "{light switch}")),
    ("put_first_on_second", ("{kettle}", [0.5])),
]


@pytest.mark.parametrize("method,args", BAD_CALLS)
def test_bad_arguments_raise_and_change_nothing(method, args):
    env, api = _env("kettle", 2)
    resolved = tuple(_name(api, a[1:-1]) if isinstance(a, str) and a.startswith("{") else a for a in args)
    before = env.state_hash()
    with pytest.raises(TabletopError):
        getattr(api, method)(*resolved)
    assert env.state_hash() == before


@pytest.mark.parametrize("height", [0.0, -0.1, 0.5, float("inf"), None])
def test_lift_height_must_be_above_the_table_and_bounded(height):
    env, api = _env("lift_block", 1)
    block = next(n for n in api.get_obj_names() if " block " in n)
    before = env.state_hash()
    with pytest.raises(TabletopError):
        api.lift_obj(block, height)
    assert env.state_hash() == before


def test_nothing_can_be_put_onto_a_held_block():
    env, api = _env("lift_block", 1)
    blocks = [n for n in api.get_obj_names() if " block " in n]
    for _ in range(3):
        api.lift_obj(blocks[0], 0.1)
    assert env.kitchen.held is not None
    before = env.state_hash()
    with pytest.raises(TabletopError):
        api.put_first_on_second(blocks[1], blocks[0])
    assert env.state_hash() == before
