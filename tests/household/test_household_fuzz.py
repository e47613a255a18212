"""Bad input never escapes as anything but the world's typed errors (hypothesis)."""

import copy
import json

from hypothesis import given
from hypothesis import strategies as st

from worlds.household import GraphError, ScriptError, State, attempt, parse_line
from worlds.household.testing import tiny_scene

_pieces = st.sampled_from(["[", "]", "<", ">", "(", ")", ".", " ", "Walk", "PutIn", "plate", "12", "1.2", "x", "\t"])


@given(st.one_of(st.text(max_size=40), st.lists(_pieces, max_size=12).map("".join)))
def test_any_text_parses_or_raises_script_error(text):
    try:
        line = parse_line(text)
    except ScriptError as exc:
        assert exc.code in ("bad-syntax", "unknown-action", "wrong-arity")
        return
    assert str(parse_line(str(line))) == str(line)


@given(st.lists(_pieces, max_size=12).map("".join))
def test_attempt_never_raises_and_failures_keep_the_state(text):
    state = State.from_dict(tiny_scene())
    ok, after, reason = attempt(state, text)
    assert ok or (after is state and reason.code)


_values = st.one_of(st.none(), st.integers(-2, 200), st.text(max_size=6), st.booleans(),
                    st.lists(st.sampled_from(["ON", "CLOSED", "GRABBABLE", "nope"]), max_size=3))


@given(st.sampled_from(["nodes", "edges"]), st.integers(0, 40), st.sampled_from(
    ["id", "class_name", "properties", "states", "from_id", "relation_type", "to_id", "category"]), _values,
    st.booleans())
def test_corrupted_graphs_load_or_raise_graph_error(part, index, key, value, delete):
    doc = copy.deepcopy(tiny_scene())
    items = doc[part]
    item = items[index % len(items)]
    if delete:
        item.pop(key, None)
    else:
        item[key] = value
    try:
        state = State.from_dict(json.loads(json.dumps(doc)))
    except GraphError as exc:
        assert exc.field.startswith((part, "nodes", "edges", "char_id"))
        return
    assert state.to_dict() == json.loads(json.dumps(doc))
