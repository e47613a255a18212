"""TTA* Eq. 1-9 as the paper states them, and the properties it implies."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reference import costs
from reference.embedding import HashGramEmbedder
from reference.expert import ExpertIndex, ExpertSegment, action_key

unit = st.floats(0.0, 1.0)
lengths = st.floats(0.0, 1e6, allow_nan=False)


@given(lengths, lengths)
def test_norm_is_monotone_starts_at_zero_and_stays_below_one(a, b):
    lo, hi = sorted((a, b))
    assert costs.norm(0.0) == 0.0
    assert 0.0 <= costs.norm(lo) <= costs.norm(hi) <= 1.0


def test_norm_matches_eq8():
    assert costs.norm(8.0) == pytest.approx(1 - math.exp(-1))
    with pytest.raises(ValueError):
        costs.norm(-1.0)


@given(st.lists(unit, min_size=1, max_size=20), st.floats(0.01, 10.0))
def test_softmax_weights_sum_to_one(sims, temperature):
    weights = costs.softmax_weights(sims, temperature)
    assert math.fsum(weights) == pytest.approx(1.0)
    assert all(w >= 0 for w in weights)


@given(st.lists(unit, min_size=1, max_size=20))
def test_low_temperature_selects_the_most_similar(sims):
    weights = costs.softmax_weights(sims, 1e-6)
    top = max(sims)
    near_top = [w for s, w in zip(sims, weights) if top - s <= 1e-3]
    assert math.fsum(near_top) == pytest.approx(1.0)  # all the weight on the most similar
    exact = [w for s, w in zip(sims, weights) if s == top]
    assert all(w == pytest.approx(exact[0]) for w in exact)  # ties share it equally


@given(st.lists(unit, max_size=8), st.data())
def test_every_cost_lies_in_the_unit_interval(similarities, data):
    weights = costs.softmax_weights([data.draw(unit) for _ in similarities]) if similarities else []
    assert 0.0 <= costs.c_path(similarities, weights) <= 1.0 + 1e-12
    assert 0.0 <= costs.c_state(similarities) <= 1.0
    assert 0.0 <= costs.c_action(data.draw(st.lists(st.integers(0, 100), max_size=5))) <= 1.0
    alpha = data.draw(unit)
    a, b = data.draw(unit), data.draw(unit)
    assert 0.0 <= costs.g(a, b, alpha) <= 1.0 + 1e-12
    assert 0.0 <= costs.h(a, b, alpha) <= 1.0 + 1e-12


@given(st.lists(st.lists(st.sampled_from("abcde"), min_size=1, max_size=8), min_size=1, max_size=6))
def test_c_key_is_zero_when_the_action_is_always_last(trajectories):
    d_prog = [t + ["z"] for t in trajectories]
    assert costs.c_key("z", d_prog) == pytest.approx(0.0)


@given(st.sampled_from("abc"), st.lists(st.lists(st.sampled_from("abc"), min_size=1, max_size=8), max_size=6))
def test_c_key_lies_in_the_unit_interval(action, trajectories):
    d_prog = [t for t in trajectories if action in t]
    assert 0.0 <= costs.c_key(action, d_prog) < 1.0 or (not d_prog and costs.c_key(action, d_prog) == 1.0)


def test_c_key_uses_the_last_occurrence_with_a_1_based_index():
    assert costs.c_key("a", [["a", "b", "a", "c"]]) == pytest.approx(1 - 3 / 4)
    assert costs.c_key("a", []) == costs.NO_KEY_EVIDENCE_COST


def test_empty_sets_take_their_documented_costs():
    assert costs.c_state([]) == costs.EMPTY_STATE_SET_COST
    assert costs.c_action([]) == costs.NO_FUTURE_COST
    assert costs.c_path([], []) == 1.0


def test_f_is_g_plus_h():
    assert costs.f(0.25, 0.5) == 0.75


def _segment(subtask, actions):
    return ExpertSegment("goal", subtask, tuple(actions), tuple(f"obs {i} {subtask}" for i in range(len(actions) + 1)))


class CountingEmbedder(HashGramEmbedder):
    def __init__(self):
        super().__init__()
        self.embedded = []

    def embed(self, texts):
        self.embedded += list(texts)
        return super().embed(texts)


def test_expert_set_is_embedded_once_and_scoring_embeds_only_the_candidate():
    segments = [_segment("Acquire(plate, cabinet)", ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Grab] <plate> (9)"]),
                _segment("Navigate(kitchen)", ["[Walk] <kitchen> (1)"])]
    embedder = CountingEmbedder()
    index = ExpertIndex(segments, embedder)
    after_build = len(embedder.embedded)
    rel = index.relevant("Acquire(plate, fridge)", "in the kitchen")
    for action in ["[Walk] <fridge> (5)", "[Grab] <plate> (7)"]:
        index.score(rel, "Acquire(plate, fridge)", [], "in the kitchen", action, [2, 3])
    new = embedder.embedded[after_build:]
    expert_texts = {s.subtask for s in segments} | {o for s in segments for o in s.observations}
    assert not (set(new) & expert_texts - {"Acquire(plate, fridge)", "in the kitchen"})


def test_a_matching_expert_action_scores_better_than_an_unseen_one():
    segments = [_segment("Acquire(plate, cabinet)", ["[Walk] <cabinet> (3)", "[Open] <cabinet> (3)", "[Grab] <plate> (9)"])]
    index = ExpertIndex(segments, HashGramEmbedder())
    rel = index.relevant("Acquire(plate, cabinet)", "obs 0 Acquire(plate, cabinet)")
    good = index.score(rel, "Acquire(plate, cabinet)", [], "obs 0 Acquire(plate, cabinet)", "[Walk] <cabinet> (12)", [2])
    bad = index.score(rel, "Acquire(plate, cabinet)", [], "obs 0 Acquire(plate, cabinet)", "[SwitchOn] <tv> (40)", [6])
    assert good.f < bad.f
    assert good.c_key < bad.c_key == costs.NO_KEY_EVIDENCE_COST


def test_action_key_drops_instance_ids():
    assert action_key("[PutIn] <plate> (12) <dishwasher> (1.7)") == "[PutIn] <plate> <dishwasher>"


@given(st.lists(st.tuples(st.sampled_from(["Acquire(plate, cabinet)", "Acquire(cup, fridge)", "Navigate(kitchen)",
                                           "Place(plate, sink)", "Open(fridge)"]),
                          st.sampled_from(["kitchen: fridge, plate", "bedroom: bed", "kitchen: cabinet", "bathroom"])),
                max_size=30),
       st.integers(1, 10), st.sampled_from(["Acquire(plate, fridge)", "Open(cabinet)", "Navigate(bedroom)"]))
def test_d_rel_is_the_exact_top_k_by_mean_similarity(rows, top_k, subtask):
    from reference.embedding import hashgram, sim
    segments = [ExpertSegment("g", goal, ("[Walk] <x> (1)",), (obs, obs)) for goal, obs in rows]
    index = ExpertIndex(segments, HashGramEmbedder(), top_k=top_k)
    start = "kitchen: fridge, cabinet"
    rel = index.relevant(subtask, start)
    brute = sorted(range(len(segments)), key=lambda i: (-(sim(hashgram(subtask), hashgram(segments[i].subtask))
                                                          + sim(hashgram(start), hashgram(segments[i].observations[0]))) / 2, i))
    assert list(rel.indices) == brute[:top_k]


def test_the_module_defines_the_equations_in_the_papers_order():
    """A reader goes down costs.py beside Sec. III-B: every function cites its equation, Eq. 1 first, Eq. 9 last."""
    import ast
    import inspect
    import re
    cited = [int(re.search(r"Eq\. (\d+)", ast.get_docstring(node)).group(1))
             for node in ast.parse(inspect.getsource(costs)).body if isinstance(node, ast.FunctionDef)]
    assert cited == sorted(cited) and set(cited) == set(range(1, 10)), cited
