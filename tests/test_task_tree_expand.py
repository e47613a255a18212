"""TTA* Alg. 2 (expand / find_failures / construct_branch / insert_sibling): invariants."""

from hypothesis import given

from reference.golden.strategies import FAILURE_PRONE, expansion_inputs
from reference.golden.suites.task_tree import run_expand
from reference.task_tree import Node, construct, expand, failure_prone_types, find_failures, subtask_type
from reference.tree_json import node_ids, preorder, tree_from_json


def _expanded(data):
    root = tree_from_json(data["tree"])
    original = [node for _, node in preorder(root)]
    ids = node_ids(root)
    asked = []

    def propose(target):
        asked.append(target)
        return data["alternatives"].get(ids[id(target)], [])

    is_failure_prone = failure_prone_types(data["failure_prone_types"])
    expand(root, is_failure_prone, propose)
    return root, original, asked, ids


@given(expansion_inputs())
def test_original_nodes_keep_their_relative_order(data):
    root, original, _, _ = _expanded(data)
    kept = {id(n) for n in original}
    after = [node for _, node in preorder(root) if id(node) in kept]
    assert after == original


@given(expansion_inputs())
def test_targets_are_the_failure_prone_nodes_in_preorder(data):
    root, original, asked, _ = _expanded(data)
    expected = [n for n in original if n.subtask is not None and subtask_type(n.subtask) in FAILURE_PRONE]
    assert asked == expected
    assert run_expand(data)["targets"] == [i for i, n in preorder(tree_from_json(data["tree"]))
                                           if n.subtask is not None and subtask_type(n.subtask) in FAILURE_PRONE]


@given(expansion_inputs())
def test_each_inserted_branch_is_a_chain_from_an_offered_plan(data):
    root, original, _, ids = _expanded(data)
    kept = {id(n) for n in original}
    offered = {tuple(plan) for plans in data["alternatives"].values() for plan in plans}
    for _, node in preorder(root):
        if id(node) in kept or id(node.parent) not in kept:
            continue  # not the head of an inserted branch
        chain = [node.subtask]
        child = node.first_child
        while child is not None:
            assert child.next_sibling is None and id(child) not in kept
            chain.append(child.subtask)
            child = child.first_child
        assert tuple(chain) in offered


@given(expansion_inputs())
def test_inserted_branches_sit_right_of_their_target_in_the_offered_order(data):
    root = tree_from_json(data["tree"])
    ids = node_ids(root)
    is_failure_prone = failure_prone_types(data["failure_prone_types"])
    targets = []
    find_failures(root, targets, is_failure_prone)
    # Model of D4: per parent, the sibling texts so far; an offered plan is accepted when
    # it is non-empty and its first subtask is not yet among them.
    texts = {id(t.parent): {c.subtask for c in t.parent.children()} for t in targets}
    accepted = {}
    for target in targets:
        accepted[id(target)] = []
        for plan in data["alternatives"].get(ids[id(target)], []):
            if plan and plan[0] not in texts[id(target.parent)]:
                texts[id(target.parent)].add(plan[0])
                accepted[id(target)].append(plan[0])
    expand(root, is_failure_prone, lambda t: data["alternatives"].get(ids[id(t)], []))
    for target in targets:
        heads = []
        node = target.next_sibling
        while node is not None and id(node) not in ids:  # inserted nodes have no input id
            heads.append(node.subtask)
            node = node.next_sibling
        assert heads == accepted[id(target)]


@given(expansion_inputs())
def test_siblings_stay_distinct_so_skipped_duplicates_never_appear(data):
    root, _, _, _ = _expanded(data)
    for _, node in preorder(root):
        texts = [c.subtask for c in node.children()]
        assert len(texts) == len(set(texts))


@given(expansion_inputs())
def test_inserted_branches_are_never_expanded(data):
    root, original, asked, _ = _expanded(data)
    kept = {id(n) for n in original}
    assert all(id(t) in kept for t in asked)


def test_find_failures_skips_the_root_and_is_preorder():
    root = construct([["Acquire(a, x)", "Acquire(b, y)"], ["Acquire(c, z)"]])
    found = []
    find_failures(root, found, failure_prone_types(["Acquire"]))
    assert [n.subtask for n in found] == ["Acquire(a, x)", "Acquire(b, y)", "Acquire(c, z)"]


def test_subtask_type():
    assert subtask_type("Acquire(plate, fridge)") == "Acquire"
    assert subtask_type(" Navigate (kitchen)") == "Navigate"
    assert subtask_type("Wait") == "Wait"


def test_find_failures_handles_a_long_sibling_chain():
    root = Node(None)
    plans = [[f"Acquire(x{i}, y)"] for i in range(5000)]
    root = construct(plans)
    found = []
    find_failures(root, found, failure_prone_types(["Acquire"]))
    assert len(found) == 5000
