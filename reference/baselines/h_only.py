"""TTA* Table II "Only Future Cost h(n)": f(n) = h(n) (Eq. 6), no consistency with past expert paths."""

from __future__ import annotations

from reference.astar import Candidate
from reference.costs import Score
from reference.expert import ExpertIndex


class FutureCostOnly:
    needs_futures = True

    def __init__(self, index: ExpertIndex) -> None:
        self.index = index

    def score(self, c: Candidate) -> Score:
        act, key, future = self.index.future_cost(c.subtask, c.action, c.future_lengths)
        return Score(None, None, act, key, None, future, future)
