"""Malformed plans, trees and outcome tables raise TaskTreeError naming the offending item."""

import pytest

from reference.golden.suites.task_tree import run_execute, run_expand
from reference.task_tree import Node, TaskTreeError, add_child, construct, construct_branch, execute, expand
from reference.tree_json import tree_from_json


@pytest.mark.parametrize("plans, where", [
    ("Navigate(kitchen)", "plans"),
    ([["A()"], "B()"], "plans[1]"),
    ([["A()", 3]], "plans[0][1]"),
    ([["A()", ""]], "plans[0][1]"),
    ([["   "]], "plans[0][0]"),
    ([[None]], "plans[0][0]"),
    (None, "plans"),
])
def test_malformed_plans(plans, where):
    with pytest.raises(TaskTreeError) as err:
        construct(plans)
    assert str(err.value).startswith(where + ":")


@pytest.mark.parametrize("tree, where", [
    ([], "tree"),
    ({"subtask": "A()", "children": []}, "tree.subtask"),
    ({"subtask": None}, "tree"),
    ({"subtask": None, "children": {}}, "tree.children"),
    ({"subtask": None, "children": [{"subtask": "", "children": []}]}, "tree.children[0].subtask"),
    ({"subtask": None, "children": [{"subtask": "A()", "children": [{"subtask": 7, "children": []}]}]},
     "tree.children[0].children[0].subtask"),
    ({"subtask": None, "children": [{"subtask": "A()", "children": [], "id": 3}]}, "tree.children[0]"),
    ({"subtask": None, "children": [None]}, "tree.children[0]"),
])
def test_malformed_json_trees(tree, where):
    with pytest.raises(TaskTreeError) as err:
        tree_from_json(tree)
    assert str(err.value).startswith(where + ":")


def test_a_cycle_is_not_a_tree():
    root = Node(None)
    a = Node("A()")
    add_child(root, a)
    a.first_child = a  # a node that is its own child
    with pytest.raises(TaskTreeError, match="reached twice"):
        execute(root, lambda node: True)


def test_a_wrong_parent_pointer_is_not_a_tree():
    root, other = Node(None), Node("X()")
    a = Node("A()")
    add_child(root, a)
    a.parent = other
    with pytest.raises(TaskTreeError, match="wrong parent"):
        execute(root, lambda node: True)


def test_a_root_with_a_subtask_is_refused():
    with pytest.raises(TaskTreeError, match="root must carry no subtask"):
        expand(Node("A()"), lambda s: True, lambda n: [])


def test_run_subtask_must_return_a_bool():
    with pytest.raises(TaskTreeError, match="returned 'yes'"):
        execute(construct([["A()"]]), lambda node: "yes")


def test_malformed_alternatives_name_the_target():
    with pytest.raises(TaskTreeError, match=r"alternatives for 'Acquire\(a, x\)'\[0\]\[0\]"):
        expand(construct([["Acquire(a, x)"]]), lambda s: True, lambda n: [[""]])


def test_construct_branch_refuses_an_empty_plan():
    with pytest.raises(TaskTreeError, match="empty"):
        construct_branch([])


def test_outcome_missing_for_a_visited_node():
    tree = {"subtask": None, "children": [{"subtask": "A()", "children": [{"subtask": "B()", "children": []}]}]}
    with pytest.raises(TaskTreeError, match=r"no outcome for visited node '0\.0' \(B\(\)\)"):
        run_execute({"tree": tree, "outcomes": {"0": True}})


@pytest.mark.parametrize("outcomes, message", [
    ({"0": "true"}, r"outcomes\['0'\]: expected true or false"),
    ({"0": True, "9": True}, r"outcomes\['9'\]: no such node"),
    ({"": True}, r"outcomes\[''\]: no such node"),
    ([True], "outcomes: expected an object"),
])
def test_malformed_outcome_tables(outcomes, message):
    tree = {"subtask": None, "children": [{"subtask": "A()", "children": []}]}
    with pytest.raises(TaskTreeError, match=message):
        run_execute({"tree": tree, "outcomes": outcomes})


def test_alternatives_for_a_node_that_is_not_a_target():
    tree = {"subtask": None, "children": [{"subtask": "Navigate(kitchen)", "children": []}]}
    with pytest.raises(TaskTreeError, match=r"alternatives\['0'\]: node '0' is not a failure-prone node"):
        run_expand({"tree": tree, "failure_prone_types": ["Acquire"], "alternatives": {"0": [["Acquire(a, b)"]]}})


def test_missing_and_unexpected_input_fields():
    with pytest.raises(TaskTreeError, match="missing field 'outcomes'"):
        run_execute({"tree": {"subtask": None, "children": []}})
    with pytest.raises(TaskTreeError, match="unexpected field 'extra'"):
        run_execute({"tree": {"subtask": None, "children": []}, "outcomes": {}, "extra": 1})
