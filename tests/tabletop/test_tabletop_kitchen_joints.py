"""Joint limits of the articulated fixtures hold under any sequence of kitchen API calls (DAHLIA Table V)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from worlds.tabletop.articulated import PRISMATIC, REVOLUTE, SWITCH_ON, Fixture, drive
from worlds.tabletop.errors import TabletopError
from worlds.tabletop.kitchen_env import KitchenEnv
from worlds.tabletop.kitchen_tasks import KITCHEN_TASK_NAMES

METHODS = ("act", "act", "act", "slide_obj", "rotate_obj", "press_obj", "lift_obj", "put_first_on_second", "get_joint_state",
           "get_joint_limits", "is_obj_on", "get_obj_pos")
# mostly amounts a plan would pass (so the joints really move), now and then a bad one
AMOUNTS = st.one_of(st.floats(-0.5, 0.5), st.floats(-2 * math.pi, 2 * math.pi), st.floats(-0.5, 0.5),
                    st.sampled_from([True, None, "0.1", [0.1], float("nan"), float("inf"), 7.0, -1e9, 1e-9]))
CALLS = st.lists(st.tuples(st.sampled_from(METHODS), st.integers(0, 40), AMOUNTS, st.integers(0, 40)), max_size=16)


def _assert_within_limits(env: KitchenEnv) -> None:
    for f in env.kitchen.fixtures.values():
        if f.joint in (PRISMATIC, REVOLUTE):
            assert f.lower <= f.q <= f.upper, (f.name, f.q, f.lower, f.upper)
            assert env.api.get_joint_state(f.name) == pytest.approx(f.q, abs=1e-6)
        if f.kind == "switch":
            assert f.is_on() == (f.q >= SWITCH_ON * f.upper)
    for rec in env.state()["objects"]:
        assert rec["pos"][2] >= rec["size"] / 2 - 1e-9


def _call(env, names, method, index, amount, other):
    api = env.api
    name = names[index % len(names)] if index < 36 else amount  # sometimes a non-name
    if method == "act":  # the verb that fits the object, so most calls really move something
        f = env.kitchen.fixture(name) if isinstance(name, str) else None
        method = {PRISMATIC: "slide_obj", REVOLUTE: "rotate_obj", "toggle": "press_obj"}.get(
            f.joint if f else "", "lift_obj" if isinstance(name, str) and " block " in name else "rotate_obj")
    if method in ("slide_obj", "rotate_obj", "lift_obj"):
        return getattr(api, method)(name, amount)
    if method == "put_first_on_second":
        return api.put_first_on_second(name, names[other % len(names)] if other < 30 else [0.5, 0.1])
    return getattr(api, method)(name)


@given(st.sampled_from(KITCHEN_TASK_NAMES), st.integers(0, 5), CALLS)
def test_joint_limits_hold_under_any_call_sequence(task, seed, calls):
    env = KitchenEnv()
    api = env.reset(task, seed)
    names = api.get_obj_names()
    _assert_within_limits(env)
    for method, index, amount, other in calls:
        before = env.state_hash()
        try:
            _call(env, names, method, index, amount, other)
        except TabletopError:
            assert env.state_hash() == before  # a bad argument changes nothing
        _assert_within_limits(env)


@given(st.floats(-1.0, 1.0), st.floats(0.0, 1.0))
def test_prismatic_drive_stops_at_the_groove_ends(target, start):
    f = Fixture(1, "drawer", "", PRISMATIC, 0.5, 0.0, 0.0, 0.16, q=0.16 * start, axis=0.7)
    reached = drive(f, target)
    assert 0.0 <= reached <= 0.16
    assert reached == pytest.approx(min(0.16, max(0.0, target)), abs=0.01)  # the groove, not the grip, stops it


@given(st.floats(-4.0, 4.0), st.booleans())
def test_revolute_drive_stops_at_the_rotary_limits(target, negative):
    lower, upper = (-1.9, 0.0) if negative else (0.0, 1.9)
    f = Fixture(1, "microwave door", "", REVOLUTE, 0.3, -0.3, lower, upper, arm=0.12)
    reached = drive(f, target)
    assert lower <= reached <= upper
    assert reached == pytest.approx(min(upper, max(lower, target)), abs=0.05)


def test_wrong_direction_leaves_a_closed_fixture_closed():
    env = KitchenEnv()
    api = env.reset("open_drawer", 0)
    drawer = next(n for n in api.get_obj_names() if n.startswith("drawer "))
    start = api.get_joint_state(drawer)
    for _ in range(3):  # a slip is possible on any one call
        api.slide_obj(drawer, -0.1)
    assert api.get_joint_state(drawer) == 0.0 <= start
    for _ in range(3):
        api.slide_obj(drawer, 1.0 * 0.5)
    assert api.get_joint_state(drawer) == pytest.approx(0.16, abs=1e-9)  # the upper limit, exactly
