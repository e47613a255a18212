"""Any argument, however malformed, either works or raises TabletopError and changes nothing."""

from __future__ import annotations

import json

from hypothesis import given, strategies as st

from worlds.tabletop import TabletopError

from .helpers import small_world

NAMES = small_world()[1].get_obj_names()

scalars = (st.none() | st.booleans() | st.integers(-3, 3) | st.floats(allow_nan=True, allow_infinity=True)
           | st.floats(0.0, 1.0) | st.floats(0.25, 0.75) | st.floats(-0.5, 0.5) | st.text(max_size=6)
           | st.sampled_from(NAMES))
junk = st.recursive(scalars, lambda children: st.lists(children, max_size=4), max_leaves=10)

ARITY = {"get_obj_pos": 1, "get_obj_rot": 1, "get_bbox": 1, "denormalize": 1, "is_target_occupied": 1,
         "get_random_free_pos": 2, "put_first_on_second": 2}


def plain(value) -> bool:
    if isinstance(value, list):
        return all(plain(v) for v in value)
    return value is None or type(value) in (str, float)


@given(method=st.sampled_from(sorted(ARITY)), args=st.lists(junk, min_size=2, max_size=2), seed=st.integers(0, 50))
def test_junk_arguments(method, args, seed):
    world, api = small_world(seed)
    before = (world.state_hash(), world.put_count, world.free_pos_count)
    try:
        result = getattr(api, method)(*args[:ARITY[method]])
    except TabletopError as exc:
        assert str(exc)
        assert (world.state_hash(), world.put_count, world.free_pos_count) == before
        return
    assert plain(result)
    json.dumps(result, allow_nan=False)
    if method != "put_first_on_second" and method != "get_random_free_pos":
        assert world.state_hash() == before[0]  # queries never change the world
