"""LLM-MCTS's answers are read with the ASCII grammar of docs/porting.md ("LLM-MCTS answers"): LF lines with
one CR dropped, spaces and tabs, ASCII words and digits; look-alikes match nothing."""

from __future__ import annotations

from reference.baselines.belief import Condition, parse_belief, parse_conditions


def test_goal_conditions_are_read_over_ascii():
    text = "INSIDE( plate ,\tdishwasher )\r\nSTATE(tv, ON)\nON(\u00a0mug, table)\nON(mug, t\u0663)\nON(k\u212a, x)"
    assert parse_conditions(text) == [Condition("INSIDE", "plate", "dishwasher"), Condition("STATE", None, "tv", "ON")]


def test_a_line_is_not_split_at_a_unicode_line_end():
    assert parse_conditions("ON(mug, table)\u2028ON(cup, sink)") == []
    assert parse_conditions("ON(mug, table)\x85") == []


def test_belief_lines_are_read_over_ascii():
    belief = parse_belief("plate: inside cabinet 50, on table\u00a015, on sink \u0661\u0665\r\n"
                          "opens:  dishwasher ,\tfridge\u3000\nmug\u00a0: on table 3")
    assert belief.places == {"plate": [("INSIDE", "cabinet", 50.0)]}
    assert belief.opens == frozenset({"dishwasher", "fridge\u3000"})


def test_observations_are_read_over_ascii():
    from reference.baselines.belief import Memory
    from reference.baselines.progprompt import close_to

    memory = Memory()
    memory.update("room: kitchen (1)\r\nsee: cup (8); plate (\u0669)\nholding: nothing")
    assert memory.room == 1 and set(memory.items) == {8}
    assert close_to("kitchen\r\nclose to: cup (8);\tsink (4)\r\n", "<sink> (4)")
    assert not close_to("close to: sink (\u0664)", "<sink> (4)")
    assert not close_to("x\u2028close to: sink (4)", "<sink> (4)")
