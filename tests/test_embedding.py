"""The default embedding hashgram-v1 is exactly as docs/embedding.md specifies it."""

import hashlib
import math
import re

from hypothesis import given
from hypothesis import strategies as st

from reference.embedding import DIMENSIONS, HashGramEmbedder, bucket, cosine, features, hashgram, sim, words


def test_words_lowercase_ascii_and_split_on_everything_else():
    assert words("[PutIn] <plate> (12) <Dish-Washer>") == ["putin", "plate", "12", "dish", "washer"]
    assert words("Küche") == ["k", "che"]  # non-ASCII letters separate words


def test_features_in_their_defined_order():
    assert features("Go home") == [("w:go", 1.0), ("w:home", 1.0), ("b:go home", 1.0), ("c:#go", 0.5),
                                   ("c:go#", 0.5), ("c:#ho", 0.5), ("c:hom", 0.5), ("c:ome", 0.5), ("c:me#", 0.5)]
    assert features("a") == [("w:a", 1.0), ("c:#a#", 0.5)]


def test_bucket_is_sha256_mod_dimensions():
    assert bucket("w:plate") == int.from_bytes(hashlib.sha256(b"w:plate").digest()[:4], "big") % DIMENSIONS


def _hashgram_by_the_steps(text: str) -> tuple[float, ...]:
    """Steps 2-4 as docs/embedding.md writes them: each feature in order, components summed with fsum."""
    sums: dict[int, list[float]] = {}
    for feature, weight in features(text):
        sums.setdefault(bucket(feature), []).append(weight)
    vector = [0.0] * DIMENSIONS
    for index, weights in sums.items():
        vector[index] = math.fsum(weights)
    length = math.sqrt(math.fsum(x * x for x in vector))
    return tuple(vector) if length == 0.0 else tuple(x / length for x in vector)


def _lower_by_the_steps(text: str) -> str:
    return "".join(chr(ord(c) + 32) if "A" <= c <= "Z" else c for c in text)


@given(st.text(alphabet=st.sampled_from("abcXYZ019 _-<>()[]#äÄß\u0130\u212a"), max_size=120) | st.text(max_size=80))
def test_hashgram_equals_the_steps_bit_for_bit(text):
    # hashgram sums per word, in another order than step 2: exact since the weights are multiples of 0.5
    assert hashgram(text) == _hashgram_by_the_steps(text)
    assert words(text) == [w for w in re.split("[^a-z0-9]+", _lower_by_the_steps(text)) if w]


def test_hashgram_equals_the_steps_on_long_observations_with_repeated_words():
    text = " ".join(f"<plate> ({i}) ON <kitchen_table> ({i % 7}) CLOSED" for i in range(300))
    assert hashgram(text) == _hashgram_by_the_steps(text)
    assert hashgram(text) == hashgram(text)  # the per-word cache changes nothing


@given(st.text(max_size=60))
def test_vectors_are_unit_length_or_zero_and_non_negative(text):
    v = hashgram(text)
    length = math.sqrt(sum(x * x for x in v))
    assert len(v) == DIMENSIONS and all(x >= 0 for x in v)
    assert length == 0.0 or abs(length - 1.0) < 1e-12


@given(st.text(max_size=40), st.text(max_size=40))
def test_sim_lies_in_the_unit_interval_and_is_symmetric(a, b):
    u, v = hashgram(a), hashgram(b)
    assert 0.0 <= sim(u, v) <= 1.0
    assert sim(u, v) == sim(v, u)


def test_identical_texts_are_fully_similar_and_the_empty_text_is_zero():
    assert sim(hashgram("Acquire(plate, fridge)"), hashgram("acquire plate fridge")) == 1.0
    assert cosine(hashgram(""), hashgram("x")) == 0.0


def test_embedder_caches_and_matches_the_function():
    e = HashGramEmbedder()
    assert e.embed(["a b", "a b"]) == [hashgram("a b")] * 2


@given(st.text(max_size=40), st.text(max_size=40))
def test_indexed_similarity_equals_plain_similarity(a, b):
    from reference.embedding import Indexed, length
    u, v = hashgram(a), hashgram(b)
    assert abs(Indexed(u).sim(v, length(v)) - sim(u, v)) < 1e-12
