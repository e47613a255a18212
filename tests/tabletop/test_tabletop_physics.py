"""Physics and stacking: the landing and stability rules, and properties after any sequence of puts."""

from __future__ import annotations

import math

from hypothesis import given, strategies as st

from worlds.tabletop import TASK_NAMES, TabletopEnv, TabletopError, frame
from worlds.tabletop.geometry import overlap_area
from worlds.tabletop.objects import COLLIDERS, SUPPORTS, footprints
from worlds.tabletop.stacking import still_supported

from .helpers import small_world

OVERLAP_TOLERANCE = 1e-5  # m^2, about 3 mm x 3 mm


def _id(name: str) -> int:
    return int(name.rsplit(" ", 1)[1])


def reliable_put(world, obj_name, target_xy_yaw):
    """World.put retried until the grasp succeeds."""
    obj = world.objects[_id(obj_name)]
    for _ in range(10):
        if world.put(obj, *target_xy_yaw):
            return
    raise AssertionError("grasp failed ten times")


def test_stacking_levels_and_heights():
    world, api = small_world(3)
    reliable_put(world, "small red block with obj_id 2", world.target_pose(world.objects[2], world.objects[1]))
    reliable_put(world, "small blue block with obj_id 3", world.target_pose(world.objects[3], world.objects[2]))
    reliable_put(world, "small yellow block with obj_id 4", world.target_pose(world.objects[4], world.objects[3]))
    levels = [world.objects[i].level for i in (2, 3, 4)]
    assert levels == [0, 1, 2]
    assert [world.objects[i].supports for i in (3, 4)] == [(2,), (3,)]
    assert [p[2] for p in api.get_obj_pos(["small red block with obj_id 2", "small blue block with obj_id 3",
                                           "small yellow block with obj_id 4"])] == [0.02, 0.06, 0.1]


def test_putting_onto_a_block_lands_on_top_of_its_stack():
    world, api = small_world(3)
    reliable_put(world, "small blue block with obj_id 3", world.target_pose(world.objects[3], world.objects[2]))
    reliable_put(world, "small yellow block with obj_id 4", world.target_pose(world.objects[4], world.objects[2]))
    assert world.objects[4].level == 2 and world.objects[4].supports == (3,)


def test_off_centre_block_topples_beside_its_support():
    world, _ = small_world(3)
    red = world.objects[2]
    reliable_put(world, "small blue block with obj_id 3", (red.x + 0.005, red.y, red.yaw))
    assert world.objects[3].level == 1  # 5 mm off centre: stable
    reliable_put(world, "small yellow block with obj_id 4", (red.x, red.y + 0.019, 0.0))  # centre near the edge
    yellow = world.objects[4]
    assert yellow.level == 0 and yellow.supports == ()
    assert math.dist((yellow.x, yellow.y), (red.x, red.y)) > 0.035  # beside, not on top
    assert abs(yellow.y - red.y) < 0.08


def test_picking_the_bottom_block_drops_the_stack_and_a_bowl_carries_its_contents():
    world, _ = small_world(5)
    reliable_put(world, "small blue block with obj_id 3", world.target_pose(world.objects[3], world.objects[2]))
    reliable_put(world, "small red block with obj_id 2", (0.5, -0.1, 0.0))
    assert world.objects[3].level == 0 and world.objects[3].supports == ()
    reliable_put(world, "small yellow block with obj_id 4", world.target_pose(world.objects[4], world.objects[5]))
    assert world.objects[4].supports == (5,)
    reliable_put(world, "blue bowl with obj_id 5", (0.45, 0.2, 0.0))
    bowl, yellow = world.objects[5], world.objects[4]
    assert yellow.supports == (5,) and math.dist((yellow.x, yellow.y), (bowl.x, bowl.y)) < 0.03


def test_nothing_rests_on_a_ball():
    world, _ = small_world(2)
    ball = world.objects[6]
    reliable_put(world, "small red block with obj_id 2", (ball.x, ball.y, 0.0))
    red = world.objects[2]
    assert red.level == 0
    assert overlap_area(footprints(red)[0], footprints(ball)[0]) < OVERLAP_TOLERANCE


def check_invariants(world) -> None:
    objects = world.objects
    colliders = [o for o in objects.values() if o.kind in COLLIDERS]
    for obj in objects.values():
        assert frame.finite(obj.x, obj.y, obj.yaw)
        for piece in footprints(obj):  # the whole footprint stays on the table
            for x, y in piece:
                assert frame.X_MIN - 0.002 <= x <= frame.X_MAX + 0.002 and frame.Y_MIN - 0.002 <= y <= frame.Y_MAX + 0.002
        if obj.level == 0:
            assert obj.supports == ()
        else:  # levels are consistent with supports
            assert obj.supports, obj.name
            for s in obj.supports:
                assert objects[s].level == obj.level - 1 and objects[s].kind in SUPPORTS
            if obj.kind in COLLIDERS:
                assert still_supported(obj, objects) is not None, obj.name
    for i, a in enumerate(colliders):
        for b in colliders[i + 1:]:
            if a.level != b.level or a.oid in b.supports or b.oid in a.supports:
                continue
            assert overlap_area(footprints(a)[0], footprints(b)[0]) <= OVERLAP_TOLERANCE, (a.name, b.name)


put_step = st.tuples(st.integers(0, 10 ** 6), st.booleans(), st.floats(0.25, 0.75), st.floats(-0.5, 0.5))


@given(task=st.sampled_from(TASK_NAMES), seed=st.integers(0, 10 ** 6), steps=st.lists(put_step, min_size=1, max_size=12))
def test_after_any_puts_the_world_stays_consistent(task, seed, steps):
    env = TabletopEnv()
    api = env.reset(task, seed)
    world = env.world
    check_invariants(world)
    for pick, onto_object, x, y in steps:
        names = api.get_obj_names()
        obj1 = names[pick % len(names)]
        obj2 = names[(pick // len(names)) % len(names)] if onto_object else [x, y]
        try:
            api.put_first_on_second(obj1, obj2)
        except TabletopError:
            continue
        check_invariants(world)


def test_a_bowl_holds_several_blocks_inside_its_rim():
    world, _ = small_world(8)
    bowl = world.objects[5]
    for oid in (2, 3, 4):
        obj = world.objects[oid]
        for _ in range(10):
            if world.put(obj, *world.target_pose(obj, bowl)):
                break
    inside = [world.objects[i] for i in (2, 3, 4)]
    assert all(math.dist((o.x, o.y), (bowl.x, bowl.y)) <= bowl.size / 2 for o in inside)
    assert all(o.supports and (o.supports == (5,) or world.objects[o.supports[0]].kind == "block") for o in inside)
    check_invariants(world)


def test_a_block_clipping_its_neighbour_lands_beside_it_and_barely_moves_it():
    world, _ = small_world(6)
    red = world.objects[2]
    start = (red.x, red.y)
    reliable_put(world, "small blue block with obj_id 3", (red.x, red.y + 0.037, red.yaw))
    blue = world.objects[3]
    assert blue.level == 0
    assert 0.039 <= math.dist((blue.x, blue.y), (red.x, red.y)) <= 0.05  # right next to it, not 2 cm away
    assert math.dist((red.x, red.y), start) < 0.003  # bounded friction: a nudge, not a shove
    check_invariants(world)
