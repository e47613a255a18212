"""D_rel's state similarities in array operations, bit for bit those of `reference.embedding.Indexed`.

The spec's modules use only the standard library, so `ExpertIndex` compares a subtask's start
observation with each expert segment's one vector at a time (`reference.embedding.IndexedBlock`). The
harness gives it this block instead: the same products, in the same order, summed the same way, in a
few numpy calls per goal group. That is most of the D_rel ranking's time (docs/benchmarks.md, "TTA*
harness overhead per LLM call"); tests/test_embedding_indexed.py checks the bits.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy

from reference.embedding import Indexed


class NumpyBlock:
    """`reference.embedding.IndexedBlock` in array operations: ``block.sims(block.as_query(q), |q|)[r]`` is
    ``vectors[r].sim(q, |q|)`` bit for bit, without one Python call per vector.

    The same arithmetic in the same order: each product ``value * q[i]`` in increasing index ``i``,
    summed left to right from 0.0 (`numpy.cumsum` adds strictly in sequence), divided by the product of
    the two lengths, clipped to [0, 1]. The block holds one column per vector and one row per index
    that any of them uses (in increasing order), so all the running sums advance together, a
    contiguous row at a time. A vector's column also holds zeros where the vector has none; their
    products are zeros, and adding a zero leaves a running sum unchanged. Row 0 is an extra zero, the
    sums' start: a sum that begins with -0.0 (zero times a negative query entry) then reads 0.0, as
    the scalar sum does.
    """

    __slots__ = ("columns", "values", "lengths", "size")

    def __init__(self, vectors: Sequence[Indexed]) -> None:
        columns = sorted(set().union(*(v.indices for v in vectors)))
        position = {column: j + 1 for j, column in enumerate(columns)}
        self.columns = numpy.array(columns, dtype=numpy.intp)
        self.values = numpy.zeros((len(columns) + 1, len(vectors)))
        for row, vector in enumerate(vectors):
            for index, value in zip(vector.indices, vector.values):
                self.values[position[index], row] = value
        self.lengths = numpy.array([v.length for v in vectors])
        self.size = len(vectors)

    @staticmethod
    def as_query(vector: Sequence[float]):
        """``vector`` in the form `sims` takes (convert it once for many blocks)."""
        return numpy.asarray(vector, dtype=float)

    def sims(self, query, query_length: float) -> list[float]:
        """The similarity of each vector to ``query`` (from `as_query`), of length ``query_length``."""
        if query_length == 0.0 or self.size == 0:
            return [0.0] * self.size
        picked = numpy.zeros((len(self.columns) + 1, 1))
        picked[1:, 0] = query[self.columns]
        dots = numpy.cumsum(self.values * picked, axis=0)[-1]
        with numpy.errstate(divide="ignore", invalid="ignore"):
            # `+ 0.0` because the clip is Python's max(0.0, x), which gives +0.0 for x = -0.0 (a negative dot
            # product that underflows), where numpy.maximum gives its second operand, -0.0.
            out = numpy.minimum(1.0, numpy.maximum(0.0, dots / (self.lengths * query_length)) + 0.0)
        return numpy.where(self.lengths == 0.0, 0.0, out).tolist()
