"""DAHLIA Table I API contracts: plain data in and out, units, and one typed error for bad input."""

from __future__ import annotations

import inspect
import json
import math

import pytest

from worlds.tabletop import TabletopAPI, TabletopError
from worlds.tabletop.api import FREE_CLEARANCE

from .helpers import covered_world, small_world

ZONE = "green zone with obj_id 1"
RED, BLUE, YELLOW = ("small red block with obj_id 2", "small blue block with obj_id 3",
                     "small yellow block with obj_id 4")
BOWL, BALL, BIG = "blue bowl with obj_id 5", "white ball with obj_id 6", "big purple block with obj_id 7"


def test_public_methods_are_exactly_table_one():
    public = sorted(n for n, v in inspect.getmembers(TabletopAPI) if not n.startswith("_") and callable(v))
    assert public == sorted(["get_obj_names", "get_obj_pos", "get_obj_rot", "get_bbox", "denormalize",
                             "is_target_occupied", "get_random_free_pos", "put_first_on_second"])
    for n in public:
        doc = getattr(TabletopAPI, n).__doc__
        assert doc and doc.strip().startswith(n + "("), n


def test_names_sorted_by_id_and_plain():
    _, api = small_world()
    names = api.get_obj_names()
    assert names == [ZONE, RED, BLUE, YELLOW, BOWL, BALL, BIG]
    assert all(type(n) is str for n in names)


def test_positions_and_rotations_are_lists_one_per_object():
    _, api = small_world()
    one = api.get_obj_pos(RED)
    assert one == [[0.3, -0.3, 0.02]]
    both = api.get_obj_pos([RED, BIG])
    assert len(both) == 2 and both[1] == [0.65, 0.35, 0.03]
    rots = api.get_obj_rot([RED, BLUE])
    assert rots[1] == [0.0, 0.0, 0.0, 1.0]
    assert math.isclose(math.fsum(q * q for q in rots[0]), 1.0)
    assert math.isclose(2 * math.atan2(rots[0][2], rots[0][3]), 0.1, abs_tol=1e-6)
    json.dumps([one, both, rots])  # plain data
    for value in both[0] + rots[0]:
        assert type(value) is float


def test_bbox_is_axis_aligned_in_metres():
    _, api = small_world()
    x0, y0, z0, x1, y1, z1 = api.get_bbox(BLUE)
    assert (round(x1 - x0, 6), round(y1 - y0, 6), round(z1 - z0, 6)) == (0.04, 0.04, 0.04)
    x0, y0, _, x1, _, _ = api.get_bbox(RED)  # rotated by 0.1 rad: the box grows
    assert x1 - x0 > 0.04
    assert api.get_bbox(BOWL)[3] - api.get_bbox(BOWL)[0] == pytest.approx(0.12)


def test_denormalize_corners_follow_the_area_names():
    _, api = small_world()
    assert api.denormalize([0, 1]) == [0.25, -0.5]  # top left
    assert api.denormalize([1, 0]) == [0.75, 0.5]  # bottom right
    assert api.denormalize([0.5, 0.5, 0.1]) == [0.5, 0.0, 0.1]


def test_is_target_occupied_by_name_and_position():
    _, api = small_world()
    assert api.is_target_occupied(ZONE) == []
    api.put_first_on_second(RED, ZONE)
    assert api.is_target_occupied(ZONE) == [RED]
    assert api.is_target_occupied([0.4, -0.3]) == [BLUE]
    assert api.is_target_occupied([0.45, -0.45, 0.0]) == []
    api.put_first_on_second(BLUE, BOWL)
    assert api.is_target_occupied(BOWL) == [BLUE]


def test_random_free_pos_is_a_pose_inside_the_area_and_clear():
    world, api = small_world()
    area = [0.25, 0.0, 0.5, 0.5]
    for _ in range(20):
        pose = api.get_random_free_pos(None, area)
        (x, y, z), quat = pose
        assert quat == [0.0, 0.0, 0.0, 1.0] and z == 0.0
        assert area[0] <= x <= area[2] and area[1] <= y <= area[3]
        assert not api.is_target_occupied([x, y])
        assert math.dist((x, y), (0.35, 0.35)) > FREE_CLEARANCE  # the ball
    far = api.get_random_free_pos(targ=[0.5, 0.0], search_area=None)
    assert math.dist(far[0][:2], (0.5, 0.0)) > FREE_CLEARANCE


def test_random_free_pos_is_seeded_and_reproducible():
    _, api = small_world(4)
    first = [api.get_random_free_pos(), api.get_random_free_pos()]
    assert first[0] != first[1]  # each answered call draws from its own stream
    _, again = small_world(4)
    assert [again.get_random_free_pos(), again.get_random_free_pos()] == first
    assert small_world(5)[1].get_random_free_pos() != first[0]


BAD_CALLS = [
    ("get_obj_pos", ("no such block",), "no visible object"),
    ("get_obj_pos", (3,), "object name"),
    ("get_obj_pos", ([],), "non-empty"),
    ("get_obj_rot", ([RED, 7],), "object name"),
    ("get_bbox", ([RED, BLUE],), "one object"),
    ("denormalize", ([0.5],), "2 or 3 numbers"),
    ("denormalize", ([0.5, float("nan")],), "finite"),
    ("denormalize", ([1.5, 0.5],), "normalized"),
    ("is_target_occupied", ([0.1, 0.0],), "off the table"),
    ("is_target_occupied", ({"x": 1},), "2 or 3 numbers"),
    ("get_random_free_pos", (None, [0.5, 0.1, 0.4, 0.2]), "empty"),
    ("get_random_free_pos", (None, [1.0, 1.0, 2.0, 2.0]), "does not overlap the table"),
    ("get_random_free_pos", (None, [0.3, float("inf"), 0.4, 0.2]), "finite"),
    ("get_random_free_pos", (None, [0.59, -0.31, 0.61, -0.29]), "no free position"),
    ("get_random_free_pos", ("ghost",), "no visible object"),
    ("put_first_on_second", (RED, RED), "onto itself"),
    ("put_first_on_second", (ZONE, RED), "cannot be picked"),
    ("put_first_on_second", (RED, "ghost"), "no visible object"),
    ("put_first_on_second", (RED, [float("nan"), 0.0]), "finite"),
    ("put_first_on_second", (RED, [0.5, float("-inf"), 0.0]), "finite"),
    ("put_first_on_second", (RED, [0.9, 0.0]), "off the table"),
    ("put_first_on_second", (RED, [0.5, -0.6, 0.0]), "off the table"),
    ("put_first_on_second", (RED, [[0.5, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]), "zero quaternion"),
    ("put_first_on_second", (RED, [[0.5, 0.0, 0.0], [0.0, 0.0, 1.0]]), "2 or 3 numbers"),
    ("put_first_on_second", (RED, [True, 0.0]), "2 or 3 numbers"),
    ("put_first_on_second", ([RED], ZONE), "object name"),
    ("put_first_on_second", (None, ZONE), "object name"),
]


@pytest.mark.parametrize("method, args, message", BAD_CALLS, ids=[f"{m}-{i}" for i, (m, _, _) in enumerate(BAD_CALLS)])
def test_bad_arguments_raise_one_typed_error_and_change_nothing(method, args, message):
    world, api = small_world()
    api.put_first_on_second(BLUE, RED)  # something stacked, so "changes nothing" covers levels too
    before = world.state_hash(), world.put_count, world.free_pos_count
    with pytest.raises(TabletopError, match=message):
        getattr(api, method)(*args)
    assert (world.state_hash(), world.put_count, world.free_pos_count) == before


def test_cannot_put_onto_what_rests_on_the_object():
    world, api = small_world()
    api.put_first_on_second(BLUE, RED)
    before = world.state_hash()
    with pytest.raises(TabletopError, match="rests on it"):
        api.put_first_on_second(RED, BLUE)
    assert world.state_hash() == before


def test_covered_objects_are_unknown_until_uncovered():
    world, api = covered_world()
    names = api.get_obj_names()
    assert names == ["gray cloth with obj_id 2", "brown basket with obj_id 3", "small yellow block with obj_id 6"]
    with pytest.raises(TabletopError, match="no visible object"):
        api.get_obj_pos("small red block with obj_id 1")
    api.put_first_on_second("gray cloth with obj_id 2", [0.3, -0.4])
    if "small red block with obj_id 1" not in api.get_obj_names():  # a failed grasp: try again
        api.put_first_on_second("gray cloth with obj_id 2", [0.3, -0.4])
    assert "small red block with obj_id 1" in api.get_obj_names()
    assert api.get_obj_pos("small red block with obj_id 1")[0][:2] == [0.4, -0.2]  # left in place
    api.put_first_on_second("brown basket with obj_id 3", [0.3, 0.0])
    if "small blue block with obj_id 4" not in api.get_obj_names():
        api.put_first_on_second("brown basket with obj_id 3", [0.3, 0.0])
    assert {"small blue block with obj_id 4", "small green block with obj_id 5"} <= set(api.get_obj_names())


def test_grasp_failures_are_rare_seeded_and_move_nothing():
    failures = 0
    for seed in range(200):
        world, api = small_world(seed)
        api.put_first_on_second(RED, ZONE)
        if api.get_obj_pos(RED)[0][:2] == [0.3, -0.3]:
            failures += 1
            assert world.state()["objects"][1]["level"] == 0
    assert 0 < failures < 15  # rate 0.02


def test_placement_noise_is_small_and_seeded():
    landed = {}
    for seed in range(30):
        for _ in range(2):  # the same seed twice gives the same landing
            world, _ = small_world(seed)
            ok = world.put(world.objects[2], 0.5, -0.1, 0.0)
            pos = (world.objects[2].x, world.objects[2].y)
            assert landed.setdefault(seed, (ok, pos)) == (ok, pos)
    moved = [pos for ok, pos in landed.values() if ok]
    assert len(moved) >= 25 and len(set(moved)) == len(moved)  # noisy: all different
    assert all(math.dist(pos, (0.5, -0.1)) <= 3 * 0.001 * math.sqrt(2) + 1e-9 for pos in moved)
