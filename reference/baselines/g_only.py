"""TTA* Table II "Only Past Cost g(n)": f(n) = g(n) (Eq. 2), no future term and no future samples."""

from __future__ import annotations

from reference.astar import Candidate
from reference.costs import Score
from reference.expert import ExpertIndex


class PastCostOnly:
    needs_futures = False

    def __init__(self, index: ExpertIndex) -> None:
        self.index = index

    def score(self, c: Candidate) -> Score:
        path, state, past = self.index.past_cost(c.relevant, c.history, c.observation, c.action)
        return Score(path, state, None, None, past, None, past)
