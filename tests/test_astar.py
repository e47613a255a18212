"""The subtask A* (TTA* Sec. III-B) on a small world: budgets hold, reported paths are valid, ties are stable."""

from hypothesis import given
from hypothesis import strategies as st
from toy_search import INDEX, START, ToyLLM, ToyWorld

from reference.astar import SearchConfig, astar_search
from reference.llm import MeteredLLM

def search(seed, config=SearchConfig(), start=START):
    llm = MeteredLLM(ToyLLM())
    result = astar_search(ToyWorld(), llm, INDEX, "Put the plate on the table.", "Acquire(plate, cabinet)", start,
                          seed=seed, config=config)
    return result, llm


configs = st.builds(SearchConfig, candidates=st.integers(1, 4), max_depth=st.integers(1, 6),
                    max_expansions=st.integers(1, 10), future_samples=st.integers(1, 3))


@given(st.integers(0, 10_000), configs)
def test_search_never_exceeds_its_budget_or_depth(seed, config):
    result, llm = search(seed, config)
    assert len(result.expansions) <= config.max_expansions
    assert all(len(e["history"]) < config.max_depth for e in result.expansions)
    assert llm.calls_by_purpose.get("propose_actions", 0) == len(result.expansions)
    assert result.valid <= result.tried
    assert len(result.actions) <= config.max_depth


@given(st.integers(0, 10_000), configs)
def test_a_reported_path_is_valid_step_by_step_and_reaches_the_subtask(seed, config):
    result, _ = search(seed, config)
    if not result.success:
        return
    state, world = START, ToyWorld()
    for action in result.actions:
        ok, state, reason = world.attempt(state, action)
        assert ok, reason
    assert world.subtask_done(state, "Acquire(plate, cabinet)") and state == result.state


@given(st.integers(0, 10_000))
def test_the_open_list_pops_in_f_order_within_one_expansion(seed):
    result, _ = search(seed)
    if result.expansions:
        first = result.expansions[0]["candidates"]
        tried_first = [t for t in result.tries if t["history"] == []]
        expected = [c["action"] for c in sorted(first, key=lambda c: c["f"])]  # sorted() is stable: ties keep order
        assert [t["action"] for t in tried_first] == expected[: len(tried_first)]


def test_an_already_satisfied_subtask_costs_nothing():
    result, llm = search(0, start=("cabinet", frozenset({"cabinet"}), "plate"))
    assert result.success and result.actions == [] and llm.calls == 0 and result.reason == "already done"


def test_search_is_deterministic():
    a, _ = search(7)
    b, _ = search(7)
    assert (a.success, a.actions, a.expansions, a.tries) == (b.success, b.actions, b.expansions, b.tries)
