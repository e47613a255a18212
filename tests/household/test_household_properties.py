"""Invariants under random action sequences (hypothesis, derandomized in CI).

Held objects have no ON/INSIDE edge to a non-room node (except a poured source, which
VirtualHome puts INSIDE the recipient while still held: Pour is left out of the sequences);
at most two held objects, one per hand; held objects are in the character's room; a failed
action changes nothing; old snapshots replay to equal states.
"""

import functools

from hypothesis import given
from hypothesis import strategies as st

from worlds.household import State, attempt
from worlds.household.fixtures import load_tasks
from worlds.household.generate import build_scene
from worlds.household.testing import tiny_scene
from worlds.household.vocabulary import ACTION_ARITY

ACTIONS = sorted(a for a in ACTION_ARITY if a != "Pour")


@functools.lru_cache(maxsize=None)
def _scenes():
    docs = [tiny_scene()] + [build_scene(t) for t in load_tasks("base", "hard")[:3]]
    return tuple(State.from_dict(d) for d in docs)


def _line(state, action, picks):
    nodes = sorted(state.graph.nodes)
    args = "".join(f" <{state.node(nodes[p % len(nodes)]).class_name}> ({nodes[p % len(nodes)]})"
                   for p in picks[:ACTION_ARITY[action]])
    return f"[{action}]{args}"


# Bias towards the actions that move things around.
_step = st.tuples(st.one_of(st.sampled_from(["Walk", "Grab", "Open", "PutIn", "PutBack", "Drop", "Find"]),
                            st.sampled_from(ACTIONS)),
                  st.lists(st.integers(0, 10_000), min_size=2, max_size=2))


def _check_invariants(state):
    nodes = state.graph.nodes
    right, left = state.targets(state.char, "HOLDS_RH"), state.targets(state.char, "HOLDS_LH")
    assert len(right) <= 1 and len(left) <= 1
    assert not set(right) & set(left)
    room = state.room_of(state.char)
    for obj in right + left:
        for relation in ("ON", "INSIDE"):
            assert all(nodes[t].is_room for t in state.targets(obj, relation)), (obj, relation)
        assert state.room_of(obj) == room


@given(st.integers(0, 3), st.lists(_step, max_size=25))
def test_random_sequences_keep_invariants_and_failures_change_nothing(scene, steps):
    state = _scenes()[scene]
    _check_invariants(state)
    for action, picks in steps:
        line = _line(state, action, picks)
        before = state.to_dict()
        ok, after, reason = attempt(state, line)
        if not ok:
            assert after is state and state.to_dict() == before and reason
        state = after
        _check_invariants(state)


@given(st.integers(0, 3), st.lists(_step, max_size=15), st.integers(0, 15))
def test_snapshot_restore_round_trips(scene, steps, cut):
    state = _scenes()[scene]
    history = [state]
    lines = []
    for action, picks in steps:
        line = _line(state, action, picks)
        ok, state, _ = attempt(state, line)
        if ok:
            lines.append(line)
            history.append(state)
    cut = min(cut, len(lines))
    snapshot = history[cut]
    frozen = snapshot.to_dict()
    replayed = snapshot
    for line in lines[cut:]:
        ok, replayed, _ = attempt(replayed, line)
        assert ok
    assert replayed == history[-1] and replayed.to_dict() == history[-1].to_dict()
    assert snapshot.to_dict() == frozen
    assert State.from_dict(history[-1].to_dict()).edge_set() == history[-1].edge_set()


def _expected_sources(state):
    """(node, relation) -> its sources, from first principles: the current edge set, ordered as
    documented (`State.sources`): base sources in the order of their first edge of that relation
    in the document, then the added ones sorted."""
    first_edge = {}
    for edge in state.graph.document["edges"]:
        first_edge.setdefault((edge["relation_type"].upper(), edge["from_id"]), len(first_edge))
    loaded = {(edge["to_id"], edge["relation_type"].upper(), edge["from_id"]) for edge in state.graph.document["edges"]}
    current = {}
    for f, r, t in state.edge_set():
        current.setdefault((t, r), set()).add(f)
    keys = set(current) | {(t, r) for t, r, _ in loaded}
    expected = {}
    for t, r in keys:
        now = current.get((t, r), set())
        in_base = sorted((f for f in now if (t, r, f) in loaded), key=lambda f: first_edge[(r, f)])
        expected[(t, r)] = tuple(in_base + sorted(now - set(in_base)))
    return expected


@given(st.integers(0, 3), st.lists(_step, max_size=25))
def test_reverse_lookups_match_the_edges_after_any_sequence(scene, steps):
    # State.sources is kept by bookkeeping on every edit (Edit.delete_all clears a node's reverse
    # side in one step): it must answer exactly what the edge set says, in the documented order.
    state = _scenes()[scene]
    for action, picks in steps:
        _, state, _ = attempt(state, _line(state, action, picks))
    for (node, relation), sources in _expected_sources(state).items():
        assert state.sources(node, relation) == sources, (node, relation)
