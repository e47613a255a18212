"""Hypothesis strategies for task trees, plan lists and outcome tables, for your own property tests.

Needs the ``test`` extra (hypothesis); nothing else in `reference` imports this module.

    from hypothesis import given
    from reference.golden.strategies import plan_lists, trees_with_outcomes

    @given(plan_lists())
    def test_my_port_merges_like_the_reference(plans): ...

Trees are in the JSON form of the golden vectors (fixtures/golden/README.md):
``{"subtask": None | str, "children": [...]}``. Subtasks come from a small
vocabulary so that merges, duplicates and repeated texts are frequent.
"""

from __future__ import annotations

from hypothesis import strategies as st

from reference.task_tree import construct, failure_prone_types, find_failures
from reference.tree_json import node_ids, preorder, tree_from_json, tree_to_json

VOCABULARY = (
    "Navigate(kitchen)", "Navigate(bedroom)", "Acquire(plate, fridge)", "Acquire(plate, cabinet)",
    "Acquire(cup, sink)", "Open(fridge)", "Close(fridge)", "Place(plate, table)", "SwitchOn(stove)",
)
FAILURE_PRONE = ("Acquire",)


def subtasks() -> st.SearchStrategy[str]:
    """Mostly vocabulary texts (collisions are the interesting case), sometimes arbitrary non-blank text."""
    arbitrary = st.text(min_size=1, max_size=12).filter(lambda s: s.strip())
    return st.one_of(st.sampled_from(VOCABULARY), st.sampled_from(VOCABULARY), arbitrary)


def plans(max_size: int = 6) -> st.SearchStrategy[list[str]]:
    return st.lists(subtasks(), max_size=max_size)


def plan_lists(max_plans: int = 6, max_size: int = 6) -> st.SearchStrategy[list[list[str]]]:
    """Lists of plans, often sharing prefixes the way agreeing planners do."""
    @st.composite
    def build(draw):
        result: list[list[str]] = []
        for _ in range(draw(st.integers(0, max_plans))):
            if result and draw(st.booleans()):
                base = draw(st.sampled_from(result))
                prefix = base[: draw(st.integers(0, len(base)))]
            else:
                prefix = []
            result.append(prefix + draw(plans(max_size)))
        return result
    return build()


def trees(max_leaves: int = 25) -> st.SearchStrategy[dict]:
    """Arbitrary task trees (sibling texts may repeat: execution must not care)."""
    def node(children):
        return st.builds(lambda s, c: {"subtask": s, "children": c}, subtasks(), st.lists(children, max_size=3))
    inner = st.recursive(st.builds(lambda s: {"subtask": s, "children": []}, subtasks()), node, max_leaves=max_leaves)
    return st.builds(lambda c: {"subtask": None, "children": c}, st.lists(inner, max_size=4))


def outcome_tables(tree: dict, p_success: st.SearchStrategy[bool] | None = None) -> st.SearchStrategy[dict[str, bool]]:
    """An outcome (True = the subtask succeeds) for every non-root node id of ``tree``."""
    ids = [node_id for node_id, _ in preorder(tree_from_json(tree)) if node_id]
    return st.fixed_dictionaries({node_id: p_success or st.booleans() for node_id in ids})


@st.composite
def trees_with_outcomes(draw, max_leaves: int = 25) -> tuple[dict, dict[str, bool]]:
    tree = draw(trees(max_leaves))
    return tree, draw(outcome_tables(tree))


@st.composite
def expansion_inputs(draw) -> dict:
    """A golden ``task_tree.expand`` input: a constructed tree and alternatives for some of its targets."""
    root = construct(draw(plan_lists()))
    targets: list = []
    find_failures(root, targets, failure_prone_types(FAILURE_PRONE))
    ids = node_ids(root)
    alternatives = {}
    for target in targets:
        if draw(st.booleans()):
            alternatives[ids[id(target)]] = draw(st.lists(
                st.one_of(plans(4), st.just([target.subtask])), max_size=4))
    return {"tree": tree_to_json(root), "failure_prone_types": list(FAILURE_PRONE), "alternatives": alternatives}
