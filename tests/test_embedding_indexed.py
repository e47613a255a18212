"""The search's fast similarities are the defined ones, bit for bit: `Indexed.sim` sums its products left
to right from 0.0 on every Python version, and the harness's `NumpyBlock` gives each of its vectors'
`sim` exactly, as the spec's `IndexedBlock` does, so D_rel's ranking (whose ties the last bits decide)
cannot depend on which of them computed it."""

import math
import pickle
import struct

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from reference.embedding import Indexed, IndexedBlock, hashgram, length
from reference.expert import ExpertIndex
from reference.harness import household
from reference.harness.numpy_block import NumpyBlock


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


def _left_to_right(vector, query, query_length) -> float:
    """The definition, written out: products in increasing index order, added one at a time from 0.0."""
    own = Indexed(vector)
    if own.length == 0.0 or query_length == 0.0:
        return 0.0
    dot = 0.0
    for i, x in enumerate(vector):
        if x != 0.0:
            dot = dot + x * query[i]
    return min(1.0, max(0.0, dot / (own.length * query_length)))


# Entries that make summation order visible: magnitudes 1e-12 .. 1e12, both signs, exact zeros.
ENTRY = st.one_of(st.just(0.0), st.floats(-1e12, 1e12, allow_nan=False, allow_infinity=False),
                  st.floats(-1e-6, 1e-6, allow_nan=False).filter(lambda x: x != 0.0))


@settings(max_examples=300)
# A negative dot product that underflows to -0.0: the clip gives +0.0 (numpy.maximum alone gave -0.0).
@example(([[0.0] * 12] * 7 + [[0.0] * 7 + [-1.0] + [0.0] * 4], [0.0] * 7 + [2.2250738585e-313] + [0.0] * 3 + [90071992548.0]))
@given(st.integers(1, 40).flatmap(lambda n: st.tuples(st.lists(st.lists(ENTRY, min_size=n, max_size=n), min_size=1,
                                                                max_size=8), st.lists(ENTRY, min_size=n, max_size=n))))
def test_block_and_scalar_similarities_are_the_definition_bit_for_bit(case):
    vectors, query = case
    query_length = length(query)
    indexed = [Indexed(v) for v in vectors]
    plain = IndexedBlock(indexed).sims(IndexedBlock.as_query(query), query_length)
    arrays = NumpyBlock(indexed).sims(NumpyBlock.as_query(query), query_length)
    for vector, one, by_spec, by_arrays in zip(vectors, indexed, plain, arrays):
        expected = _left_to_right(vector, query, query_length)
        assert _bits(one.sim(query, query_length)) == _bits(expected)
        assert _bits(by_spec) == _bits(by_arrays) == _bits(expected)


def test_block_similarities_match_on_the_expert_data_the_search_ranks():
    index = household.expert_index()
    assert index.block is NumpyBlock
    queries = [hashgram(household.task("base", "hard", i)["goal_text"]) for i in range(3)]
    queries += [hashgram(index.segments[i].observations[0]) for i in (0, 500, 1500)]
    compared = 0
    for (_, _, members), block in zip(index.goal_groups, index.start_blocks):
        for query in queries:
            q_len = length(query)
            fast = block.sims(NumpyBlock.as_query(query), q_len)
            slow = [index.state_vectors[i][0].sim(query, q_len) for i in members]
            assert list(map(_bits, fast)) == list(map(_bits, slow))
            compared += len(members)
    assert compared == 6 * len(index.segments)


@pytest.mark.parametrize("block", [IndexedBlock, NumpyBlock])
def test_zero_vectors_one_entry_vectors_and_a_zero_query(block):
    vectors = [Indexed([0.0, 0.0, 0.0]), Indexed([0.0, 2.0, 0.0]), Indexed([1.0, 1.0, 1.0])]
    made = block(vectors)
    assert made.sims(block.as_query([0.0, 0.0, 0.0]), 0.0) == [0.0, 0.0, 0.0]
    got = made.sims(block.as_query([0.0, 3.0, 4.0]), 5.0)
    assert got == [0.0, 0.6, min(1.0, 7.0 / (math.sqrt(3.0) * 5.0))]
    assert [v.sim([0.0, 3.0, 4.0], 5.0) for v in vectors] == got
    assert block([]).sims(block.as_query([1.0]), 1.0) == []


@pytest.mark.parametrize("block", [IndexedBlock, NumpyBlock])
def test_a_sum_starting_with_negative_zero_reads_zero_in_both(block):
    """-1 x 0.0 is -0.0; a sum of only such products is 0.0 from the scalar sum, so must be from the block."""
    vector, query = [1.0, 1.0], [-0.0, 0.0]
    assert _bits(Indexed(vector).sim(query, 1.0)) == _bits(0.0)
    assert _bits(block([Indexed(vector)]).sims(block.as_query(query), 1.0)[0]) == _bits(0.0)


def test_the_spec_s_index_and_the_harness_s_rank_d_rel_alike():
    harness = household.expert_index()
    spec = ExpertIndex(harness.segments, harness.embedder)
    assert spec.block is IndexedBlock
    for i in range(0, 850, 85):
        record = household.task("base", "hard", i)
        world, state = household.agent_world(record)
        observation = world.observation_text(state)
        for subtask in ("Navigate(kitchen)", "Acquire(plate)", "Place(plate, dining_table)", "Open(fridge)"):
            assert spec.relevant(subtask, observation) == harness.relevant(subtask, observation)


def test_indexed_vectors_survive_pickling_for_worker_processes():
    vector = Indexed(hashgram("a plate on the kitchen table"))
    query = hashgram("plate table")
    assert pickle.loads(pickle.dumps(vector)).sim(query, length(query)) == vector.sim(query, length(query))
