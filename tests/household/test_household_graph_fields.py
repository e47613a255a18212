"""Every field of a node and of an edge, attacked one at a time: each bad value raises GraphError
whose `field` is the exact path, wherever the bad field sits (first node or edge, or inside a run
of edges with the same from_id and relation, where the loader's fast path compares with the
previous edge). An id is an exact int: 1.0 and True equal 1 in Python and must not pass for it.
"""

import copy

import pytest

from worlds.household import GraphError, State
from worlds.household.testing import CHAR, FRIDGE, KITCHEN, TABLE, tiny_scene

# The scene plus a run of three CLOSE edges from the character (node 1, so True == 1 is a real
# hazard), so an edge can be broken at a run start (RUN) or inside the run (RUN + 1, RUN + 2).
RUN_TARGETS = (FRIDGE, TABLE, KITCHEN)


def scene_with_run():
    doc = tiny_scene()
    run = len(doc["edges"])
    doc["edges"].extend({"from_id": CHAR, "relation_type": "CLOSE", "to_id": t} for t in RUN_TARGETS)
    return doc, run


BAD_IDS = [None, "1", "10", 1.0, 10.0, True, False, [1], {"id": 1}, -5, 10**30]
MISSING = object()


def _set(record: dict, key: str, value) -> None:
    if value is MISSING:
        record.pop(key)
    else:
        record[key] = value


def _raises_at(doc, field):
    with pytest.raises(GraphError) as error:
        State.from_dict(doc)
    assert error.value.field == field, (error.value.field, str(error.value))
    assert str(error.value).startswith(field + ": ")


# --- edges --------------------------------------------------------------------------------------

@pytest.mark.parametrize("key", ["from_id", "to_id"])
@pytest.mark.parametrize("offset", [0, 1, 2])  # run start, inside the run, last of the run
@pytest.mark.parametrize("value", BAD_IDS + [MISSING])
def test_a_bad_edge_id_is_named_wherever_it_sits(key, offset, value):
    doc, run = scene_with_run()
    _set(doc["edges"][run + offset], key, value)
    _raises_at(doc, f"edges[{run + offset}].{key}")


@pytest.mark.parametrize("key", ["from_id", "to_id"])
@pytest.mark.parametrize("value", BAD_IDS + [MISSING])
def test_a_bad_edge_id_in_the_first_edge(key, value):
    doc = tiny_scene()
    _set(doc["edges"][0], key, value)
    _raises_at(doc, f"edges[0].{key}")


@pytest.mark.parametrize("offset", [0, 1, 2])
@pytest.mark.parametrize("value", [MISSING, None, "NEAR", "", 4, ["CLOSE"], {"r": "CLOSE"}, "CLOSE "])
def test_a_bad_relation_is_named_wherever_it_sits(offset, value):
    doc, run = scene_with_run()
    _set(doc["edges"][run + offset], "relation_type", value)
    _raises_at(doc, f"edges[{run + offset}].relation_type")


@pytest.mark.parametrize("edge", [None, 3, "edge", [1, "CLOSE", 10]])
def test_an_edge_that_is_not_an_object(edge):
    doc, run = scene_with_run()
    doc["edges"][run + 1] = edge
    _raises_at(doc, f"edges[{run + 1}]")


def test_the_first_bad_edge_is_the_one_named():
    doc, run = scene_with_run()
    doc["edges"][run + 2]["to_id"] = 1.0
    doc["edges"][run + 1]["from_id"] = True
    _raises_at(doc, f"edges[{run + 1}].from_id")


def test_relation_names_in_any_case_load_and_extra_edge_fields_survive():
    doc, run = scene_with_run()
    doc["edges"][run + 1]["relation_type"] = "close"
    doc["edges"][run + 2]["weight"] = {"any": ["json"]}
    state = State.from_dict(copy.deepcopy(doc))
    assert state.targets(CHAR, "CLOSE") == RUN_TARGETS
    assert state.to_dict() == doc


# --- nodes --------------------------------------------------------------------------------------

NODE = 5  # a furniture node in the middle of the list (not the first, not the character)


@pytest.mark.parametrize("index", [0, NODE])
@pytest.mark.parametrize("value", [MISSING, None, "12", 12.0, 2.0, True, False, [12], {"id": 12}])
def test_a_bad_node_id(index, value):
    doc = tiny_scene()
    _set(doc["nodes"][index], "id", value)
    _raises_at(doc, f"nodes[{index}].id")


def test_a_duplicate_node_id():
    doc = tiny_scene()
    doc["nodes"][NODE]["id"] = doc["nodes"][NODE - 1]["id"]
    _raises_at(doc, f"nodes[{NODE}].id")


@pytest.mark.parametrize("value", [MISSING, None, "", 7, ["fridge"], {"name": "fridge"}])
def test_a_bad_class_name(value):
    doc = tiny_scene()
    _set(doc["nodes"][NODE], "class_name", value)
    _raises_at(doc, f"nodes[{NODE}].class_name")


@pytest.mark.parametrize("key", ["properties", "states"])
@pytest.mark.parametrize("value", [MISSING, None, "CLOSED", {"CLOSED": True}, 3, ("CLOSED",)])
def test_properties_and_states_must_be_lists(key, value):
    doc = tiny_scene()
    _set(doc["nodes"][NODE], key, value)
    _raises_at(doc, f"nodes[{NODE}].{key}")


@pytest.mark.parametrize("key, known", [("properties", "CAN_OPEN"), ("states", "CLOSED")])
@pytest.mark.parametrize("bad", ["FLYING", None, 3, ["CLOSED"], "", "CAN OPEN"])
def test_a_bad_name_in_a_list_is_named_by_its_position(key, known, bad):
    doc = tiny_scene()
    doc["nodes"][NODE][key] = [known, bad]
    _raises_at(doc, f"nodes[{NODE}].{key}[1]")


@pytest.mark.parametrize("value", [3, ["Rooms"], {"name": "Rooms"}, True])
def test_a_category_is_a_string_or_null(value):
    doc = tiny_scene()
    doc["nodes"][NODE]["category"] = value
    _raises_at(doc, f"nodes[{NODE}].category")


@pytest.mark.parametrize("node", [None, 3, "node", [1, "character"]])
def test_a_node_that_is_not_an_object(node):
    doc = tiny_scene()
    doc["nodes"][NODE] = node
    _raises_at(doc, f"nodes[{NODE}]")


def test_optional_node_fields_may_be_missing_or_anything_and_survive_saving():
    doc = tiny_scene()
    doc["nodes"][NODE].pop("category")
    doc["nodes"][NODE].pop("prefab_name")
    doc["nodes"][NODE].pop("bounding_box")
    doc["nodes"][NODE + 1]["prefab_name"] = {"odd": [1, 2.5, None]}
    doc["nodes"][NODE + 1]["bounding_box"] = "not a box"
    doc["nodes"][NODE + 1]["extra"] = [True]
    state = State.from_dict(copy.deepcopy(doc))
    assert state.to_dict() == doc
    assert not state.node(doc["nodes"][NODE]["id"]).is_room


def test_names_in_any_case_load_upper_cased():
    doc = tiny_scene()
    doc["nodes"][NODE]["properties"] = ["surfaces", "Grabbable"]
    doc["nodes"][NODE]["states"] = ["clean", "Dirty", "clean"]
    state = State.from_dict(copy.deepcopy(doc))
    node_id = doc["nodes"][NODE]["id"]
    assert state.node(node_id).properties == frozenset({"SURFACES", "GRABBABLE"})
    assert state.states_of(node_id) == ("CLEAN", "DIRTY")
    assert state.to_dict() == doc


def test_the_node_table_is_a_complete_mapping():
    doc = tiny_scene()
    nodes = State.from_dict(doc).graph.nodes
    ids = [n["id"] for n in doc["nodes"]]
    assert list(nodes) == ids and len(nodes) == len(ids) and all(i in nodes for i in ids)
    assert 999 not in nodes and nodes.get(999) is None
    assert [n.id for n in nodes.values()] == ids and [i for i, _ in nodes.items()] == ids
    with pytest.raises(KeyError):
        nodes[999]
