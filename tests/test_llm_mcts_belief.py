"""LLM-MCTS's world model: memory from observation text, the belief's parsing, and sampled worlds that
respect what the agent saw (reference/baselines/belief.py)."""

import random

from reference.baselines.belief import VIRTUAL_ID, Condition, Memory, known_world, parse_belief, parse_conditions, sample_world
from reference.harness.belief_world import BeliefSimulator

OBS = ("room: kitchen (2)\nholding: nothing\nclose to: nothing\n"
       "see: kitchen_cabinet (13) [OPEN]; kitchen_cabinet (14) [CLOSED]; kitchen_table (16); fridge (11) [CLOSED]\n"
       "rooms: kitchen (2); livingroom (3); bedroom (4)")
BELIEF = parse_belief("plate: inside kitchen_cabinet 50, on kitchen_table 15, inside dishwasher 20\n"
                      "dishwasher: in kitchen 2, in livingroom 1\ntv: in livingroom 2, in bedroom 1\nopens: dishwasher")


def _memory():
    memory = Memory()
    memory.update(OBS)
    return memory


def test_memory_reads_the_observation():
    memory = _memory()
    assert memory.room == 2 and memory.visited == {2} and memory.rooms["bedroom"] == 4
    assert memory.items[14].states == ("CLOSED",) and 13 in memory.looked_in


def test_conditions_and_belief_parse():
    assert parse_conditions("INSIDE(plate, dishwasher)\nSTATE(tv, ON)\nnonsense") == [
        Condition("INSIDE", "plate", "dishwasher"), Condition("STATE", None, "tv", "ON")]
    assert BELIEF.get("plate")[0] == ("INSIDE", "kitchen_cabinet", 50.0) and BELIEF.opens == {"dishwasher"}


def test_sampled_worlds_respect_what_was_seen():
    conditions = [Condition("INSIDE", "plate", "dishwasher"), Condition("STATE", None, "tv", "ON")]
    memory = _memory()
    for seed in range(200):
        doc = sample_world(memory, BELIEF, conditions, random.Random(seed))
        nodes = {n["id"]: n for n in doc["nodes"]}
        plate = [n["id"] for n in doc["nodes"] if n["class_name"] == "plate"]
        for e in doc["edges"]:
            if e["from_id"] in plate and e["relation_type"] in ("ON", "INSIDE") and e["to_id"] not in (2, 3, 4):
                where = nodes[e["to_id"]]
                assert e["to_id"] != 13  # seen open without a plate
                assert where["class_name"] != "kitchen_table"  # a surface it saw bare
                assert where["class_name"] != "dishwasher"  # the goal's own target
        for n in doc["nodes"]:
            if n["id"] >= VIRTUAL_ID and n["class_name"] in ("dishwasher", "tv"):
                room = next(e["to_id"] for e in doc["edges"] if e["from_id"] == n["id"] and e["relation_type"] == "INSIDE")
                assert room in (3, 4)  # imagined furniture only in rooms it has not entered
        BeliefSimulator().load(doc)  # a valid scene graph


def test_the_known_world_imagines_nothing():
    doc = known_world(_memory())
    assert all(n["id"] < VIRTUAL_ID for n in doc["nodes"])
    sim = BeliefSimulator()
    state = sim.load(doc)
    assert sim.satisfied(state, [Condition("INSIDE", "plate", "dishwasher")]) == 0
