"""The trunk by agreement (D9): after Alg. 1, siblings are ordered by how many plans pass through them."""

import pytest
from hypothesis import given

from reference.golden.strategies import plan_lists
from reference.task_tree import TaskTreeError, construct, find_match, leftmost_path, order_by_agreement
from reference.tree_json import preorder, tree_to_json


def votes(plans):
    """Plans through each node, keyed by the node's path of subtask texts (unique: siblings are distinct)."""
    counts = {}
    for plan in plans:
        for depth in range(1, len(plan) + 1):
            counts[tuple(plan[:depth])] = counts.get(tuple(plan[:depth]), 0) + 1
    return counts


def paths(root):
    out = {}
    for _, node in preorder(root):
        walk, texts = node, []
        while walk.parent is not None:
            texts.append(walk.subtask)
            walk = walk.parent
        out[id(node)] = tuple(reversed(texts))
    return out


def canonical(tree):
    """The tree with every sibling list sorted by text: equal iff the trees differ only in sibling order."""
    return {"subtask": tree["subtask"],
            "children": sorted((canonical(c) for c in tree["children"]), key=lambda c: c["subtask"])}


@given(plan_lists())
def test_ordering_only_permutes_siblings(plans):
    before = tree_to_json(construct(plans))
    after = tree_to_json(order_by_agreement(construct(plans), plans))
    assert canonical(before) == canonical(after)


@given(plan_lists())
def test_siblings_are_in_decreasing_votes_and_ties_keep_first_appearance(plans):
    counts = votes(plans)
    first_seen = {}
    for plan in plans:
        for depth in range(1, len(plan) + 1):
            first_seen.setdefault(tuple(plan[:depth]), len(first_seen))
    root = order_by_agreement(construct(plans), plans)
    where = paths(root)
    for _, node in preorder(root):
        keys = [(-counts[where[id(c)]], first_seen[where[id(c)]]) for c in node.children()]
        assert keys == sorted(keys)


@given(plan_lists())
def test_the_trunk_takes_the_most_voted_child_at_every_step(plans):
    counts = votes(plans)
    root = order_by_agreement(construct(plans), plans)
    node, prefix = root, ()
    for subtask in leftmost_path(root):
        best = max(counts[prefix + (c.subtask,)] for c in node.children())
        node = find_match(node, subtask)
        prefix += (subtask,)
        assert counts[prefix] == best


def test_majority_beats_the_first_planner():
    root = order_by_agreement(construct([["A()"], ["B()"], ["B()"]]), [["A()"], ["B()"], ["B()"]])
    assert leftmost_path(root) == ["B()"]


def test_plans_that_did_not_build_the_tree_are_refused():
    with pytest.raises(TaskTreeError, match="not in the tree"):
        order_by_agreement(construct([["A()"]]), [["B()"]])
