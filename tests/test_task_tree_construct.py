"""TTA* Alg. 1 (construct / find_match): invariants and the paper's example."""

from hypothesis import given

from reference import fig2
from reference.golden.strategies import plan_lists
from reference.task_tree import construct, find_match
from reference.tree_json import preorder, tree_to_json


def paths(root):
    """Every non-root node's root-to-node subtask path."""
    out = []
    stack = [(root, ())]
    while stack:
        node, path = stack.pop()
        for child in node.children():
            child_path = path + (child.subtask,)
            out.append(child_path)
            stack.append((child, child_path))
    return out


def follow(root, plan):
    node = root
    for subtask in plan:
        node = find_match(node, subtask)
        if node is None:
            return None
    return node


@given(plan_lists())
def test_every_plan_is_a_root_to_node_path(plans):
    root = construct(plans)
    for plan in plans:
        assert follow(root, plan) is not None


@given(plan_lists())
def test_siblings_have_distinct_subtasks(plans):
    root = construct(plans)
    for _, node in preorder(root):
        texts = [child.subtask for child in node.children()]
        assert len(texts) == len(set(texts))


@given(plan_lists())
def test_node_count_is_the_number_of_distinct_prefixes(plans):
    prefixes = {tuple(plan[:k]) for plan in plans for k in range(1, len(plan) + 1)}
    root = construct(plans)
    assert sorted(paths(root)) == sorted(prefixes)


@given(plan_lists())
def test_child_order_is_order_of_first_appearance(plans):
    root = construct(plans)
    for _, node in preorder(root):
        prefix = tuple(p for p in _path_of(node))
        seen = []
        for plan in plans:
            if len(plan) > len(prefix) and tuple(plan[: len(prefix)]) == prefix and plan[len(prefix)] not in seen:
                seen.append(plan[len(prefix)])
        assert [child.subtask for child in node.children()] == seen


def _path_of(node):
    path = []
    while node.parent is not None:
        path.append(node.subtask)
        node = node.parent
    return reversed(path)


@given(plan_lists())
def test_re_adding_any_plan_changes_nothing(plans):
    before = tree_to_json(construct(plans))
    for plan in plans:
        assert tree_to_json(construct(plans + [plan])) == before


@given(plan_lists())
def test_parents_point_back(plans):
    root = construct(plans)
    for _, node in preorder(root):
        for child in node.children():
            assert child.parent is node


def test_empty_plan_list_gives_a_leaf_root():
    root = construct([])
    assert root.subtask is None and root.is_leaf


def test_fig2_trunk_is_where_planners_agree():
    root = construct(fig2.PLANS)
    trunk = root.first_child
    assert trunk.subtask == "Navigate(kitchen)" and trunk.next_sibling is None
    assert [c.subtask for c in trunk.children()] == ["Acquire(plate, fridge)", "Open(dishwasher)"]
