"""TTA* Alg. 3 (execute / find_fallback / next_branch): invariants, both forms, the D2 counterexample, Fig. 2."""

import pytest
from hypothesis import given

from reference import fig2
from reference.golden.strategies import trees_with_outcomes
from reference.task_tree import (
    Status,
    construct,
    execute,
    execute_loop,
    expand,
    failure_prone_types,
    find_fallback,
    leftmost_path,
    next_branch,
)
from reference.tree_json import node_ids, preorder, tree_from_json


def run(tree, outcomes, form=execute):
    root = tree_from_json(tree)
    ids = node_ids(root)
    result = form(root, lambda node: outcomes[ids[id(node)]])
    return root, ids, result


def all_true_leaves(root, ids, outcomes):
    """Leaves whose whole root-to-leaf path succeeds, in left-to-right order."""
    found = []
    for node_id, node in preorder(root):
        if node_id and node.is_leaf:
            path_ok, walk = True, node
            while walk.parent is not None:
                path_ok &= outcomes[ids[id(walk)]]
                walk = walk.parent
            if path_ok:
                found.append(node)
    return found


@given(trees_with_outcomes())
def test_every_node_runs_at_most_once(case):
    _, _, result = run(*case)
    assert len({id(n) for n in result.visits}) == len(result.visits)


@given(trees_with_outcomes())
def test_success_iff_some_path_is_all_true_and_then_the_last_visit_is_its_leaf(case):
    tree, outcomes = case
    root, ids, result = run(tree, outcomes)
    if root.is_leaf:
        assert result.status is Status.FAILURE and result.visits == []  # no path: none succeeds (D1)
        return
    leaves = all_true_leaves(root, ids, outcomes)
    assert (result.status is Status.SUCCESS) == bool(leaves)
    if leaves:
        assert result.visits[-1] is leaves[0]


@given(trees_with_outcomes())
def test_after_a_failure_the_next_visit_is_the_fallback(case):
    tree, outcomes = case
    _, ids, result = run(tree, outcomes)
    for i, (node, ok) in enumerate(zip(result.visits, result.outcomes)):
        following = result.visits[i + 1] if i + 1 < len(result.visits) else None
        if ok:
            if not node.is_leaf:
                assert following is node.first_child
        else:
            assert following is next_branch(node)


@given(trees_with_outcomes())
def test_recursive_and_loop_forms_agree(case):
    tree, outcomes = case
    _, ids, recursive = run(tree, outcomes, execute)
    _, ids2, loop = run(tree, outcomes, execute_loop)
    assert recursive.status == loop.status
    assert [ids[id(n)] for n in recursive.visits] == [ids2[id(n)] for n in loop.visits]
    assert recursive.outcomes == loop.outcomes


@given(trees_with_outcomes())
def test_visits_are_preorder_skipping_failed_subtrees(case):
    """Depth-first, left to right (Sec. III-A): the visit list is pre-order with failed subtrees pruned."""
    tree, outcomes = case
    root, ids, result = run(tree, outcomes)
    expected, pruned = [], set()
    for node_id, node in preorder(root):
        if not node_id or (node.parent is not None and id(node.parent) in pruned):
            if node_id:
                pruned.add(id(node))
            continue
        expected.append(node)
        if not outcomes[node_id]:
            pruned.add(id(node))
        elif node.is_leaf:
            break
    assert result.visits == expected


def test_empty_tree_fails_without_visits():
    """D1: Alg. 3 l.2, Execute(null) with the root's missing first child; the agent's verdict is the same (G5)."""
    never = lambda node: (_ for _ in ()).throw(AssertionError("never called"))  # noqa: E731
    for form in (execute, execute_loop):
        result = form(construct([]), never)
        assert result.status is Status.FAILURE and result.visits == []


def test_fig2_backtracks_past_fridge_and_cabinet_and_keeps_completed_subtasks():
    root = construct(fig2.PLANS)
    expand(root, failure_prone_types(fig2.FAILURE_PRONE_TYPES),
           lambda t: fig2.alternatives_for(t.subtask, leftmost_path(t)))
    calls = []

    def run_subtask(node):
        calls.append(node.subtask)
        return fig2.outcome(node.subtask)

    result = execute(root, run_subtask)
    assert result.status is Status.SUCCESS
    assert calls == ["Navigate(kitchen)", "Acquire(plate, fridge)", "Acquire(plate, cabinet)",
                     "Acquire(plate, table)", "Open(dishwasher)", "Place(plate, dishwasher)", "Close(dishwasher)"]
    assert calls.count("Navigate(kitchen)") == 1  # the completed ancestor is not rerun (D3)


def test_a_long_failing_sibling_chain_runs_in_loop_form():
    root = construct([[f"Acquire(x{i}, y)"] for i in range(3000)])
    result = execute_loop(root, lambda node: False)
    assert result.status is Status.FAILURE and len(result.visits) == 3000


def test_a_long_failing_sibling_chain_overflows_the_recursive_form_only():
    root = construct([[f"Acquire(x{i}, y)"] for i in range(1500)])
    with pytest.raises(RecursionError):
        execute(root, lambda node: False)
    assert execute_loop(root, lambda node: False).status is Status.FAILURE


def test_a_1500_deep_chain_runs_in_loop_form():
    root = construct([[f"Step({i})" for i in range(1500)]])
    result = execute_loop(root, lambda node: True)
    assert result.status is Status.SUCCESS and len(result.visits) == 1500
    failing_bottom = execute_loop(root, lambda node: node.first_child is not None)
    assert failing_bottom.status is Status.FAILURE and len(failing_bottom.visits) == 1500


def _literal_alg3(root, run_subtask):
    """Alg. 3 exactly as printed: FindFallback = the next unexplored sibling, l.14 on node.first_child."""
    visits = []

    def find_fallback_literal(node):
        return node.next_sibling  # left to right: every right sibling is unexplored

    def execute_node(node):
        if node is None:
            return Status.FAILURE
        visits.append(node.subtask)
        if not run_subtask(node):
            return execute_node(find_fallback_literal(node))
        if node.is_leaf:
            return Status.SUCCESS
        if execute_node(node.first_child) is Status.SUCCESS:
            return Status.SUCCESS
        return execute_node(find_fallback_literal(node.first_child))

    return execute_node(root.first_child), visits


def test_the_d2_counterexample_literal_alg3_stops_before_c_ours_reaches_it():
    """root -> [A(a1), B(b1), C]: A ok, a1 fails, B ok, b1 fails. Sec. III-A: 'The search terminates
    unsuccessfully only when all possible paths in the task tree have been exhausted', so C must run."""
    root = construct([["A", "a1"], ["B", "b1"], ["C"]])
    outcome = {"A": True, "a1": False, "B": True, "b1": False, "C": True}
    literal_status, literal_visits = _literal_alg3(root, lambda n: outcome[n.subtask])
    assert literal_status is Status.FAILURE and literal_visits == ["A", "a1"]
    for form in (execute, execute_loop):
        result = form(root, lambda n: outcome[n.subtask])
        assert result.status is Status.SUCCESS
        assert [n.subtask for n in result.visits] == ["A", "a1", "B", "b1", "C"]


def test_find_fallback_is_the_right_sibling():
    root = construct([["A", "a1"], ["B"]])
    a = root.first_child
    assert find_fallback(a) is a.next_sibling and find_fallback(a.first_child) is None
    assert next_branch(a.first_child) is a.next_sibling and next_branch(a.next_sibling) is None


def test_the_loop_form_carries_every_line_tag_of_the_recursive_form():
    """Both forms of Alg. 3 are read beside the paper: each pseudo-code line the recursion implements is marked
    in the loop too (a tag is ``l.N`` or ``l.N-M`` in a comment)."""
    import inspect
    import re

    from reference import task_tree

    def tags(function) -> set[int]:
        comments = [line.partition("#")[2] for line in inspect.getsource(function).splitlines() if "#" in line]
        return {n for comment in comments for first, last in re.findall(r"\bl\.(\d+)(?:-(\d+))?", comment)
                for n in range(int(first), int(last or first) + 1)}

    recursive, loop = tags(task_tree.execute), tags(task_tree.execute_loop)
    assert {2, 4, 5, 6, 7, 9, 11, 12, 14, 15} <= recursive
    assert recursive <= loop, sorted(recursive - loop)
