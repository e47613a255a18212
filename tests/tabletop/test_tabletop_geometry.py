"""Geometry and matching helpers behind the stability rule and the one-to-one checkers."""

from __future__ import annotations

import math

from hypothesis import given, strategies as st

from worlds.tabletop.geometry import area, clip, convex_hull, inside_depth, overlap_area, square
from worlds.tabletop.tasks.matching import matched_count, max_matching


def test_square_area_and_overlap():
    a = square(0.0, 0.0, 0.04, 0.3)
    assert math.isclose(area(a), 0.0016)
    assert math.isclose(overlap_area(square(0, 0, 0.04, 0), square(0.02, 0, 0.04, 0)), 0.0008)
    assert overlap_area(square(0, 0, 0.04, 0), square(0.05, 0, 0.04, 0)) == 0.0


@given(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05), st.floats(0, 6.3))
def test_overlap_is_symmetric_and_bounded(dx, dy, yaw):
    a, b = square(0, 0, 0.04, 0), square(dx, dy, 0.04, yaw)
    ab, ba = overlap_area(a, b), overlap_area(b, a)
    assert math.isclose(ab, ba, abs_tol=1e-12) and -1e-12 <= ab <= 0.0016 + 1e-12


def test_hull_and_depth():
    hull = convex_hull([(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)])
    assert len(hull) == 4
    assert math.isclose(inside_depth(hull, (0.5, 0.5)), 0.5)
    assert inside_depth(hull, (2, 0.5)) < 0
    assert clip(square(0, 0, 1, 0), square(5, 5, 1, 0)) == []


def test_matching_beats_greedy_order():
    # Greedy in list order would give slot 0 to object 0 and leave object 1 without a slot.
    fits = {(0, 0), (0, 1), (1, 0)}
    assert matched_count([0, 1], [0, 1], lambda o, s: (o, s) in fits) == 2
    assert max_matching([0, 1], [0, 1], lambda o, s: (o, s) in fits) == [(1, 0), (0, 1)]


@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), max_size=20))
def test_matching_is_a_valid_assignment(edges):
    pairs = max_matching(list(range(6)), list(range(6)), lambda o, s: (o, s) in set(edges))
    assert len({o for o, _ in pairs}) == len(pairs) == len({s for _, s in pairs})
    assert all((o, s) in set(edges) for o, s in pairs)
