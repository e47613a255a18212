"""Scene graph: VirtualHome JSON round trip, validation errors naming the field, snapshots."""

import copy
import json

import pytest

from worlds.household import GraphError, State, attempt
from worlds.household.generate import build_scene
from worlds.household.fixtures import load_tasks
from worlds.household.testing import APPLE, CHAR, FRIDGE, KITCHEN, LIVINGROOM, PLATE, tiny_scene


def test_unchanged_state_saves_the_input_document():
    doc = tiny_scene()
    assert State.from_dict(copy.deepcopy(doc)).to_dict() == doc


def test_generated_scenes_round_trip():
    for task in load_tasks("base", "hard")[:20]:
        doc = build_scene(task)
        assert State.from_dict(json.loads(json.dumps(doc))).to_dict() == doc


def test_character_defaults_to_class_character_and_can_be_chosen():
    assert State.from_dict(tiny_scene()).char == CHAR
    assert State.from_dict(tiny_scene(), char_id=KITCHEN).char == KITCHEN
    with pytest.raises(GraphError, match="char_id"):
        State.from_dict(tiny_scene(), char_id=999)


def test_saving_after_actions_keeps_order_and_appends_new_edges():
    state = State.from_dict(tiny_scene())
    ok, after, _ = attempt(state, "[Walk] <kitchen_table> (11)")
    assert ok
    saved = after.to_dict()
    old = [(e["from_id"], e["relation_type"], e["to_id"]) for e in tiny_scene()["edges"]]
    new = [(e["from_id"], e["relation_type"], e["to_id"]) for e in saved["edges"]]
    kept = [e for e in old if e in set(new)]
    assert new[:len(kept)] == kept
    assert (CHAR, "INSIDE", KITCHEN) in new and (CHAR, "INSIDE", LIVINGROOM) not in new
    assert State.from_dict(saved).edge_set() == after.edge_set()


def test_snapshots_are_independent_and_compare_by_content():
    s0 = State.from_dict(tiny_scene())
    before = s0.to_dict()
    _, s1, _ = attempt(s0, "[Walk] <fridge> (10)")
    _, s2, _ = attempt(s1, "[Open] <fridge> (10)")
    _, s2b, _ = attempt(s1, "[Open] <fridge> (10)")
    assert s0.to_dict() == before  # an old snapshot is never changed by later actions
    assert s2 == s2b and hash(s2) == hash(s2b)
    assert s2 != s1
    assert s1.has_state(FRIDGE, "CLOSED") and s2.has_state(FRIDGE, "OPEN")


def _broken(mutate):
    doc = tiny_scene()
    mutate(doc)
    return doc


@pytest.mark.parametrize("mutate, field", [
    (lambda d: d.pop("nodes"), "nodes"),
    (lambda d: d.update(edges={}), "edges"),
    (lambda d: d["nodes"][3].pop("id"), "nodes[3].id"),
    (lambda d: d["nodes"][3].pop("class_name"), "nodes[3].class_name"),
    (lambda d: d["nodes"][4].pop("properties"), "nodes[4].properties"),
    (lambda d: d["nodes"][4].pop("states"), "nodes[4].states"),
    (lambda d: d["nodes"][3]["states"].append("MELTED"), "nodes[3].states[3]"),
    (lambda d: d["nodes"][3]["properties"].append("FLYING"), "nodes[3].properties[4]"),
    (lambda d: d["nodes"][5].update(id=10), "nodes[5].id"),
    (lambda d: d["nodes"][5].update(id="11"), "nodes[5].id"),
    (lambda d: d["edges"][2].update(to_id=999), "edges[2].to_id"),
    (lambda d: d["edges"][2].update(from_id=998), "edges[2].from_id"),
    (lambda d: d["edges"][2].pop("relation_type"), "edges[2].relation_type"),
    (lambda d: d["edges"][2].update(relation_type="NEAR"), "edges[2].relation_type"),
    (lambda d: d["edges"][5].pop("to_id"), "edges[5].to_id"),
])
def test_malformed_graphs_raise_naming_the_field(mutate, field):
    with pytest.raises(GraphError) as error:
        State.from_dict(_broken(mutate))
    assert error.value.field == field
    assert field in str(error.value)


def test_not_an_object_graph():
    with pytest.raises(GraphError):
        State.from_dict([])


def test_lower_case_names_load_as_virtualhome_does():
    doc = tiny_scene()
    doc["nodes"][3]["states"] = ["closed", "off"]
    doc["edges"][0]["relation_type"] = "inside"
    doc["edges"][1]["relation_type"] = "Inside"
    state = State.from_dict(doc)
    assert state.to_dict() == doc
    assert state.has_state(FRIDGE, "CLOSED")
    assert state.room_of(CHAR) == LIVINGROOM


def test_room_of_follows_containment_and_is_none_without_room():
    state = State.from_dict(tiny_scene())
    assert state.room_of(PLATE) == KITCHEN and state.room_of(APPLE) == KITCHEN
    doc = tiny_scene()
    doc["edges"] = [e for e in doc["edges"] if not (e["from_id"] == PLATE and e["relation_type"] == "INSIDE")]
    assert State.from_dict(doc).room_of(PLATE) is None
