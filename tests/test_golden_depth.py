"""Inputs of any nesting depth (fixtures/golden/README.md, "Layout and case format"; docs/spec-notes.md V9): the
golden tools read, answer and compare JSON nested 100,000 deep, and the task-tree suites, whose trees may be that
deep, answer them with results."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings, strategies as st

from reference import golden
from reference.golden import json_text
from reference.golden.tools import value_difference
from test_golden_run_contract import SUITES, strict_answer

DEPTH = 100_000


def chain_text(depth: int) -> str:
    """A task tree whose nodes form one chain ``depth`` deep, as JSON text (A(0) above A(1) above ...)."""
    return ('{"subtask":null,"children":[' + "".join('{"subtask":"A(%d)","children":[' % i for i in range(depth))
            + "]}" * depth + "]}")


def chain_subtasks(tree: dict) -> list[str]:
    """The subtasks along a tree that must be one chain (each node at most one child), read iteratively."""
    out, node = [], tree
    while node["children"]:
        assert len(node["children"]) == 1
        node = node["children"][0]
        out.append(node["subtask"])
    return out


def test_json_text_reads_and_writes_any_depth():
    text = "[" * DEPTH + "]" * DEPTH
    value = json_text.loads(text)
    assert json_text.dumps(value) == text
    with pytest.raises(RecursionError):
        json.loads(text)  # why json_text exists


JSON_VALUES = st.recursive(st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False, allow_infinity=False)
                           | st.text(),
                           lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(), inner, max_size=4))


@settings(max_examples=300, deadline=None)
@given(JSON_VALUES)
def test_the_iterative_reader_and_writer_agree_with_python_json(value):
    compact = json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    assert json_text._dumps_iteratively(value) == compact
    indented = json.dumps(value, indent=2)
    assert json_text.dumps(json_text._loads_iteratively(indented)) == compact


@pytest.mark.parametrize("text", ["", "[", "[1,]", '{"a"}', '{"a":1,}', "01", "1.", "[1] x", "NaN", "[-Infinity]",
                                  '"\\x"', "{1:2}", "\ufeff1", "[1 2]", "\u0661", "[1e]", "-"])
def test_the_iterative_reader_refuses_what_python_json_refuses(text):
    with pytest.raises(ValueError):
        json.loads(text, parse_constant=json_text._refuse_constant)
    with pytest.raises(ValueError):
        json_text._loads_iteratively(text)


def test_execute_answers_a_chain_100000_deep():
    answer = strict_answer("task_tree.execute", ('{"tree":%s,"outcomes":{"0":false}}' % chain_text(DEPTH)).encode())
    assert answer == {"status": "FAILURE", "visits": ["0"]}  # the first node fails and has no fallback


def test_expand_gives_back_a_chain_100000_deep_with_no_target():
    line = '{"tree":%s,"failure_prone_types":["B"],"alternatives":{}}' % chain_text(DEPTH)
    answer = strict_answer("task_tree.expand", line.encode())
    assert answer["targets"] == [] and chain_subtasks(answer["tree"]) == [f"A({i})" for i in range(DEPTH)]


@pytest.mark.parametrize("name", ["task_tree.construct", "task_tree.trunk"])
def test_a_plan_of_100000_subtasks_builds_a_chain_that_deep(name):
    plan = [f"S({i})" for i in range(DEPTH)]
    answer = strict_answer(name, json.dumps({"plans": [plan, plan[:3]]}).encode())
    assert chain_subtasks(answer["tree"]) == plan


@pytest.mark.parametrize("name", sorted(n for n in SUITES if not n.startswith("task_tree.")))
def test_every_other_suite_refuses_a_value_nested_100000_deep_in_a_field(name):
    from test_golden_run_contract import golden_input
    data = golden_input(name)
    field = sorted(data)[0]
    line = json.dumps({**data, field: "@DEEP@"}).replace('"@DEEP@"', "[" * DEPTH + "]" * DEPTH)
    assert golden.is_error(strict_answer(name, line.encode()))


def test_compare_tells_two_deep_answers_apart():
    deep = json_text.loads("[" * DEPTH + "1" + "]" * DEPTH)
    other = json_text.loads("[" * DEPTH + "2" + "]" * DEPTH)
    assert value_difference(deep, deep, None) is None
    assert value_difference(deep, other, None).endswith("[0]: expected 1, got 2")


def test_expanding_a_deep_chain_takes_memory_linear_in_its_depth():
    """Only the targets' ids are written out (here none): every node's id of a chain n deep is n squared characters
    together (for 10,000 deep, 100 MB; for 100,000 deep, the 10 GB this once took)."""
    import tracemalloc

    from reference.golden.suites.task_tree import run_expand

    depth = 10_000
    data = json_text.loads('{"tree":%s,"failure_prone_types":["B"],"alternatives":{}}' % chain_text(depth))
    tracemalloc.start()
    try:
        answer = run_expand(data)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert answer["targets"] == [] and chain_subtasks(answer["tree"]) == [f"A({i})" for i in range(depth)]
    assert peak < 40 * 1024 * 1024, f"{peak / 2**20:.0f} MiB"
