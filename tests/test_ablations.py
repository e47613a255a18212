"""TTA* Table II's ablations as evaluations inside the same subtask search."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reference.astar import Candidate, SearchConfig, astar_search
from reference.baselines.freq_sampling import FrequencySampling
from reference.baselines.g_only import PastCostOnly
from reference.baselines.h_only import FutureCostOnly
from reference.baselines.max_vote import MajorityVote
from reference.expert import Relevant
from reference.llm import MeteredLLM

from toy_search import INDEX, START, ToyLLM, ToyWorld

EVALUATIONS = {"max": lambda: MajorityVote(), "freq": lambda: FrequencySampling(3),
               "g_only": lambda: PastCostOnly(INDEX), "h_only": lambda: FutureCostOnly(INDEX)}


def search(evaluation, seed, config=SearchConfig()):
    llm = MeteredLLM(ToyLLM())
    result = astar_search(ToyWorld(), llm, INDEX, "Put the plate on the table.", "Acquire(plate, cabinet)", START,
                          seed, config, evaluation)
    return result, llm


@pytest.mark.parametrize("name", sorted(EVALUATIONS))
@given(seed=st.integers(0, 5000))
def test_every_ablation_stays_within_the_search_budgets(name, seed):
    result, llm = search(EVALUATIONS[name](), seed)
    assert len(result.expansions) <= SearchConfig().max_expansions
    assert len(result.actions) <= SearchConfig().max_depth
    asked_futures = llm.calls_by_purpose.get("future", 0) > 0
    assert asked_futures == EVALUATIONS[name]().needs_futures or not result.expansions


def test_majority_vote_orders_by_votes_then_first_proposed():
    ev = MajorityVote()
    rel = Relevant((), (), ())
    scores = [ev.score(Candidate(rel, "s", (), "o", a, votes, 3, None)).f for a, votes in [("a", 1), ("b", 3), ("c", 2)]]
    assert scores[1] < scores[2] < scores[0]  # 3 votes, then 2, then 1


def test_frequency_sampling_is_deterministic_and_favours_frequent_actions():
    rel = Relevant((), (), ())
    ev = FrequencySampling(0)
    first = ev.score(Candidate(rel, "s", ("h",), "o", "a", 2, 3, None)).f
    assert first == FrequencySampling(0).score(Candidate(rel, "s", ("h",), "o", "a", 2, 3, None)).f
    wins = 0
    for i in range(400):
        frequent = ev.score(Candidate(rel, f"s{i}", (), "o", "a", 3, 4, None)).f
        rare = ev.score(Candidate(rel, f"s{i}", (), "o", "b", 1, 4, None)).f
        wins += frequent < rare
    assert 0.65 < wins / 400 < 0.85  # P(key_a > key_b) = 3/4 for weights 3 and 1


def test_cost_ablations_keep_only_their_half_of_f():
    result, _ = search(PastCostOnly(INDEX), 1)
    for entry in result.expansions:
        for c in entry["candidates"]:
            assert c["f"] == c["g"] and c["h"] is None and c["future_lengths"] is None
    result, _ = search(FutureCostOnly(INDEX), 1)
    for entry in result.expansions:
        for c in entry["candidates"]:
            assert c["f"] == c["h"] and c["g"] is None
