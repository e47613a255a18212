"""E(.) and sim(.) of TTA* Eq. 3-5: text embeddings and their cosine similarity.

The default embedder, ``hashgram-v1``, is portable and exactly specified so that a
port reproduces its vectors bit for bit (docs/embedding.md):

1. Lower-case ASCII letters; every character that is not an ASCII letter or digit
   separates words (so ``[PutIn] <plate> (12)`` gives ``putin plate 12``).
2. Features, in this order: for each word ``w`` the word feature ``"w:" + w``; for
   each pair of adjacent words the bigram ``"b:" + w1 + " " + w2``; for each word,
   padded as ``"#" + w + "#"``, each 3-character window ``"c:" + tri`` (a word of
   one letter gives one window ``#a#``).
3. Each feature adds its weight (word 1.0, bigram 1.0, trigram 0.5) to component
   ``int.from_bytes(sha256(feature as UTF-8)[:4], "big") % 256``.
4. The vector is L2-normalised; a text with no words is the zero vector.

Every component is non-negative, so cosine similarity lies in [0, 1]. Any other
embedder (e.g. a sentence transformer) plugs in through the `Embedder` protocol;
`sim` clips cosine to [0, 1] so that every cost term stays in [0, 1].
"""

from __future__ import annotations

import functools
import hashlib
import math
import operator
import re
from collections.abc import Sequence
from typing import Protocol

Vector = tuple[float, ...]

DIMENSIONS = 256
WORD_WEIGHT, BIGRAM_WEIGHT, TRIGRAM_WEIGHT = 1.0, 1.0, 0.5
_SEPARATOR = re.compile(r"[^a-z0-9]+")


class Embedder(Protocol):
    """E(.): texts in, one vector per text out. ``name`` goes into cache keys and vectors."""

    name: str

    def embed(self, texts: Sequence[str]) -> list[Vector]: ...


_ASCII_LOWER = {c: c + 32 for c in range(ord("A"), ord("Z") + 1)}  # str.lower() would also fold non-ASCII


def words(text: str) -> list[str]:
    """Step 1: ASCII-lower-cased runs of ASCII letters and digits."""
    return [w for w in _SEPARATOR.split(text.translate(_ASCII_LOWER)) if w]


def features(text: str) -> list[tuple[str, float]]:
    """Step 2: the weighted features of a text, in their defined order."""
    ws = words(text)
    out = [("w:" + w, WORD_WEIGHT) for w in ws]
    out += [("b:" + a + " " + b, BIGRAM_WEIGHT) for a, b in zip(ws, ws[1:])]
    for w in ws:
        padded = "#" + w + "#"
        out += [("c:" + padded[i:i + 3], TRIGRAM_WEIGHT) for i in range(len(padded) - 2)]
    return out


def bucket(feature: str) -> int:
    """Step 3: the component a feature lands in."""
    index = _BUCKETS.get(feature)
    if index is None:
        index = _BUCKETS[feature] = int.from_bytes(hashlib.sha256(feature.encode("utf-8")).digest()[:4], "big") \
            % DIMENSIONS
    return index


_BUCKETS: dict[str, int] = {}  # features repeat across texts (words, trigrams): each is hashed once per process


# Step 3 sums each component exactly. The weights are multiples of 0.5, so every partial sum is exact
# in binary floating point and plain addition in any order gives the exact sum: hashgram adds a word's
# features (its word feature and trigrams, bucketed once per word) and then the bigrams, not in step 2's
# order, with the same result (tests/test_embedding.py checks it against summing `features`).
assert all((2 * w).is_integer() for w in (WORD_WEIGHT, BIGRAM_WEIGHT, TRIGRAM_WEIGHT))
_WORD_BUCKETS: dict[str, tuple[tuple[int, float], ...]] = {}


def _word_buckets(word: str) -> tuple[tuple[int, float], ...]:
    """(component, weight) of a word's own features: ``w:`` and its ``c:`` trigrams."""
    out = _WORD_BUCKETS.get(word)
    if out is None:
        padded = "#" + word + "#"
        out = _WORD_BUCKETS[word] = ((bucket("w:" + word), WORD_WEIGHT),) + tuple(
            (bucket("c:" + padded[i:i + 3]), TRIGRAM_WEIGHT) for i in range(len(padded) - 2))
    return out


def hashgram(text: str) -> Vector:
    """The ``hashgram-v1`` vector of one text (steps 1-4)."""
    ws = words(text)
    sums: dict[int, float] = {}
    get = sums.get
    for w in ws:
        for index, weight in _word_buckets(w):
            sums[index] = get(index, 0.0) + weight
    for a, b in zip(ws, ws[1:]):
        index = bucket("b:" + a + " " + b)
        sums[index] = get(index, 0.0) + BIGRAM_WEIGHT
    # Step 4. fsum is exactly rounded, so summing the non-zero squares alone gives the same length as
    # summing all DIMENSIONS of them, and a zero component divided by it stays 0.0.
    length = math.sqrt(math.fsum([total * total for total in sums.values()]))
    vector = [0.0] * DIMENSIONS
    if length == 0.0:
        return tuple(vector)
    for index, total in sums.items():
        vector[index] = total / length
    return tuple(vector)


class HashGramEmbedder:
    """The default E(.): ``hashgram-v1``, with a per-instance cache (texts repeat a lot in search)."""

    name = "hashgram-v1"

    def __init__(self) -> None:
        self._cache: dict[str, Vector] = {}

    def embed(self, texts: Sequence[str]) -> list[Vector]:
        out = []
        for text in texts:
            vector = self._cache.get(text)
            if vector is None:
                vector = self._cache[text] = hashgram(text)
            out.append(vector)
        return out


def cosine(u: Sequence[float], v: Sequence[float]) -> float:
    """Cosine similarity; 0.0 when either vector is zero."""
    uu = math.fsum(x * x for x in u)
    vv = math.fsum(y * y for y in v)
    if uu == 0.0 or vv == 0.0:
        return 0.0
    return math.fsum(x * y for x, y in zip(u, v)) / math.sqrt(uu * vv)


class Indexed:
    """A vector kept for repeated comparison: its non-zero entries and its length, computed once.

    ``Indexed(v).sim(q)`` equals ``sim(v, q)`` (up to float rounding) at a fraction of the cost for
    sparse vectors such as hashgram's, which is what makes scanning all of D_expert cheap.
    """

    __slots__ = ("indices", "values", "length", "_pick")

    def __init__(self, vector: Sequence[float]) -> None:
        self.indices = tuple(i for i, x in enumerate(vector) if x != 0.0)
        self.values = tuple(vector[i] for i in self.indices)
        self.length = math.sqrt(math.fsum(x * x for x in self.values))
        # picks the query's entries at our indices as a tuple in one C call (itemgetter of one index
        # returns the entry itself, so a vector of one entry goes the slow way)
        self._pick = operator.itemgetter(*self.indices) if len(self.indices) > 1 else None

    def sim(self, query: Sequence[float], query_length: float) -> float:
        if self.length == 0.0 or query_length == 0.0:
            return 0.0
        entries = self._pick(query) if self._pick is not None else [query[i] for i in self.indices]
        # Summed left to right from 0.0, in increasing index order. (Not `sum`: from Python 3.12 it
        # compensates float rounding, so its last bits, and the rankings that ties decide, would
        # depend on the Python version.)
        dot = functools.reduce(operator.add, map(operator.mul, self.values, entries), 0.0)
        return min(1.0, max(0.0, dot / (self.length * query_length)))


class IndexedBlock:
    """Several `Indexed` vectors compared with one query: ``block.sims(block.as_query(q), |q|)[r]`` is
    ``vectors[r].sim(q, |q|)``. This one compares them one by one, as the definition reads;
    `reference.harness.numpy_block.NumpyBlock` gives the same bits with array operations, and the
    harness passes it to `ExpertIndex` (tests/test_embedding_indexed.py checks the two agree).
    """

    __slots__ = ("vectors",)

    def __init__(self, vectors: Sequence[Indexed]) -> None:
        self.vectors = tuple(vectors)

    @staticmethod
    def as_query(vector: Sequence[float]) -> Sequence[float]:
        """``vector`` in the form `sims` takes (converted once for many blocks)."""
        return vector

    def sims(self, query: Sequence[float], query_length: float) -> list[float]:
        return [vector.sim(query, query_length) for vector in self.vectors]


def length(vector: Sequence[float]) -> float:
    return math.sqrt(math.fsum(map(operator.mul, vector, vector)))


def sim(u: Sequence[float], v: Sequence[float]) -> float:
    """sim(.) of TTA* Eq. 3-5: cosine similarity clipped to [0, 1] (a no-op for ``hashgram-v1``)."""
    return min(1.0, max(0.0, cosine(u, v)))
