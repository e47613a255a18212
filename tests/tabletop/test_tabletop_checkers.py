"""Checkers on hand-built final states, satisfied and violated, at least one of each per task.

Every goal is scored on the final state with a one-to-one assignment between blocks
and slots, so the result never depends on the order in which blocks were placed.
"""

from __future__ import annotations

import math

import pytest

from worlds.tabletop import TASKS
from worlds.tabletop.tasks.generated_structures import cube_slots, pyramid_slots

from .helpers import rec, ring, stack_at, state


def score(task, initial, final, params):
    return TASKS[task].check(initial, final, params)


def zone(oid, color, x, y, yaw=0.0, size=0.1):
    return rec(oid, "zone", color, x, y, yaw=yaw, size=size)


# -- A-J ------------------------------------------------------------------------

def test_a_one_stack_in_the_zone():
    z = [zone(1, "green", 0.5, 0.2, 0.3), zone(2, "red", 0.4, -0.2)]
    good = state(*z, *stack_at(3, ["red", "blue", "pink"], 0.51, 0.2, yaw=0.3 + math.pi / 2))
    assert score("A", good, good, {"COLOR": "green"}).success
    side_by_side = state(*z, rec(3, "block", "red", 0.48, 0.2, yaw=0.3), rec(4, "block", "blue", 0.52, 0.2, yaw=0.3),
                         rec(5, "block", "pink", 0.3, 0.3))
    s = score("A", side_by_side, side_by_side, {"COLOR": "green"})
    assert not s.success and (s.goals_met, s.goals_total) == (1, 3)  # two on level 0 are not a stack
    wrong_zone = state(*z, *stack_at(3, ["red", "blue", "pink"], 0.4, -0.2))
    assert score("A", wrong_zone, wrong_zone, {"COLOR": "green"}).goals_met == 0


def test_a_rotation_must_match_the_zone_modulo_90_degrees():
    z = [zone(1, "green", 0.5, 0.2, 0.3)]
    twisted = state(*z, *stack_at(2, ["red", "blue"], 0.5, 0.2, yaw=0.3 + math.radians(40)))
    assert score("A", twisted, twisted, {"COLOR": "green"}).goals_met == 0


def test_b_sizes_in_their_zones():
    z = [zone(1, "red", 0.4, -0.3), zone(2, "blue", 0.4, 0.3), zone(3, "cyan", 0.65, 0.0)]
    big = stack_at(4, ["red", "green"], 0.4, -0.3, size_name="big")
    small = stack_at(6, ["red"], 0.4, 0.3)
    good = state(*z, *big, *small)
    params = {"COLOR1": "red", "COLOR2": "blue"}
    assert score("B", good, good, params).success
    swapped = state(*z, *stack_at(4, ["red", "green"], 0.4, 0.3, size_name="big"), *stack_at(6, ["red"], 0.4, -0.3))
    assert score("B", swapped, swapped, params).goals_met == 0


def test_c_each_colour_in_its_zone():
    z = [zone(1, "red", 0.4, -0.3), zone(2, "blue", 0.4, 0.3)]
    good = state(*z, *stack_at(3, ["red", "red"], 0.4, -0.3), *stack_at(5, ["blue"], 0.4, 0.3),
                 rec(6, "block", "yellow", 0.6, 0.0))
    assert score("C", good, good, {}).success
    mixed = state(*z, *stack_at(3, ["red", "blue"], 0.4, -0.3), rec(5, "block", "red", 0.6, 0.3))
    s = score("C", mixed, mixed, {})
    assert not s.success and s.goals_met == 1 and s.goals_total == 3


def _d_initial():
    return state(zone(1, "purple", 0.6, 0.3), rec(2, "block", "red", 0.3, -0.4), rec(3, "block", "orange", 0.4, -0.4),
                 rec(4, "block", "blue", 0.5, -0.4), rec(5, "block", "red", 0.6, -0.4, size_name="big"))


def test_d_only_the_selected_blocks_and_the_others_untouched():
    params = {"SIZE": "smaller", "COLOR_TYPE": "warm", "COLOR": "purple"}
    initial = _d_initial()
    final = state(*(r for r in initial["objects"] if r["id"] not in (2, 3)), *stack_at(2, ["red", "orange"], 0.6, 0.3))
    assert score("D", initial, final, params).success
    moved_big = state(*(r for r in final["objects"] if r["id"] != 5),
                      rec(5, "block", "red", 0.6, 0.3, level=2, size_name="big", supports=(3,)))
    s = score("D", initial, moved_big, params)
    assert not s.success and s.unmet == ("others untouched: 1/2",)


def test_e_blocks_left_of_the_reference_farther_than_0_05():
    params = {"REL_POS": "left", "COLOR1": "red", "POS_TYPE": "Y", "COLOR2": "pink"}
    initial = state(zone(1, "pink", 0.65, 0.35), rec(2, "block", "red", 0.5, 0.0), rec(3, "block", "blue", 0.4, -0.2),
                    rec(4, "block", "green", 0.6, -0.1), rec(5, "block", "yellow", 0.3, 0.1),
                    rec(6, "block", "cyan", 0.35, -0.03))  # left but only 0.03: stays
    keep = [r for r in initial["objects"] if r["id"] in (1, 2, 5, 6)]
    final = state(*keep, *stack_at(3, ["blue", "green"], 0.65, 0.35))
    assert score("E", initial, final, params).success
    too_many = state(*[r for r in keep if r["id"] != 6], *stack_at(3, ["blue", "green"], 0.65, 0.35),
                     rec(6, "block", "cyan", 0.65, 0.35, level=2, supports=(4,)))
    assert not score("E", initial, too_many, params).success


def test_f_blocks_from_pos1_end_in_pos2_with_the_originals_1_2_margin():
    params = {"POS1": "top left", "POS2": "bottom right"}
    initial = state(rec(1, "block", "red", 0.3, -0.3), rec(2, "block", "blue", 0.45, -0.1),
                    rec(3, "block", "green", 0.3, 0.3))
    final = state(rec(1, "block", "red", 0.6, 0.2), rec(2, "block", "blue", 0.485, 0.1),  # within the 1.2x margin
                  rec(3, "block", "green", 0.3, 0.3))
    assert score("F", initial, final, params).success
    half = state(rec(1, "block", "red", 0.6, 0.2), rec(2, "block", "blue", 0.45, -0.1), rec(3, "block", "green", 0.3, 0.3))
    s = score("F", initial, half, params)
    assert (s.goals_met, s.goals_total) == (1, 2)


def test_g_only_blocks_of_that_size():
    params = {"SIZE": "big", "POS1": "top right", "POS2": "bottom left"}
    initial = state(rec(1, "block", "red", 0.3, 0.3, size_name="big"), rec(2, "block", "blue", 0.4, 0.2))
    final = state(rec(1, "block", "red", 0.6, -0.3, size_name="big"), rec(2, "block", "blue", 0.4, 0.2))
    assert score("G", initial, final, params).success
    wrong = state(rec(1, "block", "red", 0.3, 0.3, size_name="big"), rec(2, "block", "blue", 0.6, -0.3))
    assert not score("G", initial, wrong, params).success


def _bowls(*colors):
    return [rec(i + 1, "bowl", c, 0.35 + 0.15 * i, 0.3) for i, c in enumerate(colors)]


def test_h_blocks_in_bowls_of_their_colour():
    bowls = _bowls("red", "blue")
    good = state(*bowls, rec(3, "block", "red", 0.36, 0.3, level=1, supports=(1,)),
                 rec(4, "block", "blue", 0.5, 0.31, level=1, supports=(2,)), rec(5, "block", "green", 0.4, -0.3))
    assert score("H", good, good, {}).success
    crossed = state(*bowls, rec(3, "block", "red", 0.5, 0.3, level=1, supports=(2,)),
                    rec(4, "block", "blue", 0.35, 0.3, level=1, supports=(1,)))
    assert score("H", crossed, crossed, {}).goals_met == 0
    beside = state(*bowls, rec(3, "block", "red", 0.35, 0.23), rec(4, "block", "blue", 0.5, 0.3, level=1, supports=(2,)))
    assert score("H", beside, beside, {}).goals_met == 1  # next to the bowl is not in it


def test_i_mismatching_bowls_one_block_each():
    bowls = _bowls("red", "blue", "green")
    good = state(*bowls, rec(4, "block", "red", 0.5, 0.3, level=1, supports=(2,)),
                 rec(5, "block", "blue", 0.65, 0.3, level=1, supports=(3,)))
    assert score("I", good, good, {}).success
    shared = state(*bowls, rec(4, "block", "red", 0.65, 0.3, level=1, supports=(3,)),
                   rec(5, "block", "blue", 0.65, 0.3, level=2, supports=(4,)))
    s = score("I", shared, shared, {})
    assert (s.goals_met, s.goals_total) == (1, 2)
    own = state(*bowls, rec(4, "block", "red", 0.35, 0.3, level=1, supports=(1,)),
                rec(5, "block", "blue", 0.65, 0.3, level=1, supports=(3,)))
    assert score("I", own, own, {}).goals_met == 1


def test_j_alternating_colours_starting_with_color2():
    params = {"COLOR1": "yellow", "COLOR2": "red"}
    good = state(zone(1, "yellow", 0.5, 0.0), *stack_at(2, ["red", "blue", "red", "blue"], 0.5, 0.0))
    assert score("J", good, good, params).success
    flipped = state(zone(1, "yellow", 0.5, 0.0), *stack_at(2, ["blue", "red", "blue", "red"], 0.5, 0.0))
    assert score("J", flipped, flipped, params).goals_met == 0


# -- G1-G10 ------------------------------------------------------------------------

def _structure(slots, zx, zy, yaw, color="blue", order=None):
    c, s = math.cos(yaw), math.sin(yaw)
    order = order or list(range(len(slots)))
    out = []
    for oid, k in zip(range(2, 2 + len(slots)), order):
        lx, ly, level = slots[k]
        out.append(rec(oid, "block", color, zx + c * lx - s * ly, zy + s * lx + c * ly, level=level, yaw=yaw))
    return out


@pytest.mark.parametrize("task, slots", [("G1", pyramid_slots()), ("G2", cube_slots())])
def test_structures_any_placement_order(task, slots):
    z = zone(1, "gray", 0.5, 0.0, 0.3)
    shuffled = list(reversed(range(len(slots))))
    for order in (None, shuffled):
        good = state(z, *_structure(slots, 0.5, 0.0, 0.3, order=order), rec(40, "block", "red", 0.3, 0.4))
        assert score(task, good, good, {}).success
    blocks = _structure(slots, 0.5, 0.0, 0.3)
    blocks[-1] = dict(blocks[-1], level=0, pos=[0.3, -0.4, 0.02])  # the top block never placed
    bad = state(z, *blocks)
    s = score(task, bad, bad, {})
    assert (s.goals_met, s.goals_total) == (len(slots) - 1, len(slots))


def test_g3_alternating_circle_in_the_zone_any_phase():
    z = zone(1, "gray", 0.5, 0.0, size=0.26)
    good = state(z, *ring(2, ["red", "blue"] * 5, 0.5, 0.0, 0.1, phase=0.4))
    assert score("G3", good, good, {"COLOR1": "red", "COLOR2": "blue"}).success
    wider = state(z, *ring(2, ["red", "blue"] * 5, 0.5, 0.0, 0.08, phase=1.0))  # another suitable radius
    assert score("G3", wider, wider, {"COLOR1": "red", "COLOR2": "blue"}).success
    colours = ["red", "blue"] * 5
    colours[0], colours[1] = colours[1], colours[0]
    swapped = state(z, *ring(2, colours, 0.5, 0.0, 0.1))
    assert not score("G3", swapped, swapped, {"COLOR1": "red", "COLOR2": "blue"}).success
    cramped = state(z, *ring(2, ["red", "blue"] * 5, 0.5, 0.0, 0.03))  # blocks would overlap: no suitable radius
    s = score("G3", cramped, cramped, {"COLOR1": "red", "COLOR2": "blue"})
    assert not s.success and s.unmet == ("alternating circle: 0/10",)


def test_g4_circle_around_the_ball():
    ball = rec(1, "ball", "white", 0.5, 0.0)
    good = state(ball, *ring(2, ["green", "pink"] * 4, 0.5, 0.0, 0.15, phase=0.2))
    params = {"COLOR1": "green", "COLOR2": "pink"}
    assert score("G4", good, good, params).success
    blocks = ring(2, ["green", "pink"] * 4, 0.5, 0.0, 0.15, phase=0.2)
    blocks[3] = dict(blocks[3], pos=[0.5 + 0.1 * math.cos(0.2 + 3 * math.pi / 4), 0.1 * math.sin(0.2 + 3 * math.pi / 4), 0.02])
    dented = state(ball, *blocks)
    s = score("G4", dented, dented, params)
    assert (s.goals_met, s.goals_total) == (7, 8)


def test_g5_concentric_rings():
    z = zone(1, "gray", 0.5, 0.0, size=0.34)
    params = {"NUM": 3, "COLOR1": "red", "NUM_PLUS_4": 7, "COLOR2": "blue"}
    good = state(z, *ring(2, ["red"] * 3, 0.5, 0.0, 0.07), *ring(5, ["blue"] * 7, 0.5, 0.0, 0.15, phase=0.3))
    assert score("G5", good, good, params).success
    same_radius = state(z, *ring(2, ["red"] * 3, 0.5, 0.0, 0.15, phase=0.1), *ring(5, ["blue"] * 7, 0.5, 0.0, 0.15, 0.3))
    s = score("G5", same_radius, same_radius, params)
    assert not s.success and "outer ring outside the inner: 0/1" in s.unmet


def test_g6_groups_any_zone_gets_the_remainder():
    z = [zone(1, "red", 0.35, -0.3), zone(2, "blue", 0.35, 0.3), zone(3, "green", 0.65, 0.0)]
    good = state(*z, *stack_at(4, ["red"], 0.35, -0.3), *stack_at(5, ["blue", "cyan"], 0.35, 0.3),
                 *stack_at(7, ["pink", "pink"], 0.65, 0.0))
    assert score("G6", good, good, {"NUM": 2}).success
    lopsided = state(*z, *stack_at(4, ["red", "red", "red"], 0.35, -0.3), *stack_at(7, ["pink"], 0.35, 0.3),
                     *stack_at(8, ["pink"], 0.65, 0.0))
    s = score("G6", lopsided, lopsided, {"NUM": 2})
    assert not s.success and s.goals_met == 4


def test_g7_maximal_odd_counts_and_no_more():
    z = [zone(1, "red", 0.35, -0.3), zone(2, "blue", 0.35, 0.3)]
    good = state(*z, *stack_at(3, ["red"] * 3, 0.35, -0.3), rec(6, "block", "red", 0.65, -0.3),
                 rec(7, "block", "blue", 0.33, 0.28), rec(8, "block", "blue", 0.37, 0.32), rec(9, "block", "blue", 0.33, 0.32))
    assert score("G7", good, good, {}).success
    all_red = state(*z, *stack_at(3, ["red"] * 4, 0.35, -0.3), *[r for r in good["objects"] if r["id"] >= 7])
    s = score("G7", all_red, all_red, {})
    assert not s.success and s.unmet == ("no more than 3 red blocks in zone: 0/1",)


def test_g8_majority_colour_stacked_others_untouched():
    initial = state(zone(1, "gray", 0.6, 0.3), rec(2, "block", "red", 0.3, -0.4), rec(3, "block", "red", 0.4, -0.4),
                    rec(4, "block", "red", 0.5, -0.4), rec(5, "block", "blue", 0.3, 0.0), rec(6, "block", "blue", 0.4, 0.0))
    final = state(*[r for r in initial["objects"] if r["id"] in (1, 5, 6)], *stack_at(2, ["red"] * 3, 0.6, 0.3))
    assert score("G8", initial, final, {}).success
    minority = state(*[r for r in initial["objects"] if r["id"] <= 4], *stack_at(5, ["blue"] * 2, 0.6, 0.3))
    assert score("G8", initial, minority, {}).goals_met == 0


def test_g9_row_on_the_bisector():
    z = [zone(1, "red", 0.5, -0.15), zone(2, "blue", 0.5, 0.15)]
    good = state(*z, rec(3, "block", "green", 0.58, 0.0), rec(4, "block", "green", 0.42, 0.0), rec(5, "block", "green", 0.5, 0.0))
    assert score("G9", good, good, {}).success
    tight = state(*z, rec(3, "block", "green", 0.45, 0.0), rec(4, "block", "green", 0.5, 0.0), rec(5, "block", "green", 0.55, 0.0))
    s = score("G9", tight, tight, {})
    assert (s.goals_met, s.goals_total) == (1, 3)
    off_centre = state(*z, *[dict(r, pos=[r["pos"][0] + 0.06, 0.0, 0.02]) for r in good["objects"][2:]])
    assert not score("G9", off_centre, off_centre, {}).success


def test_g10_fixtures_filled_with_three_colours():
    yaw, fx, fy, a = 0.5, 0.4, -0.2, 0.04
    slots = [(fx + math.cos(yaw) * lx - math.sin(yaw) * ly, fy + math.sin(yaw) * lx + math.cos(yaw) * ly)
             for lx, ly in ((0, 0), (a, 0), (0, a))]
    fixture = rec(1, "fixture", "brown", fx, fy, yaw=yaw)
    good = state(fixture, *[rec(2 + k, "block", c, x, y, yaw=yaw) for k, (c, (x, y)) in enumerate(zip(["red", "blue", "green"], slots))])
    assert score("G10", good, good, {}).success
    repeated = state(fixture, *[rec(2 + k, "block", c, x, y) for k, (c, (x, y)) in enumerate(zip(["red", "red", "green"], slots))])
    s = score("G10", repeated, repeated, {})
    assert (s.goals_met, s.goals_total) == (3, 4)
    missing = state(fixture, *[rec(2 + k, "block", c, x, y) for k, (c, (x, y)) in enumerate(zip(["red", "blue"], slots))])
    assert score("G10", missing, missing, {}).goals_met == 2
