"""TTA* Table II "Stochastic Sampling (Freq.)": actions drawn by their empirical frequency.

    "Frequency, which samples actions from their empirical distribution" (Sec. IV-C).

The open list order is a weighted random permutation of the candidates, each weighted by its vote
count (Efraimidis-Spirakis keys u^(1/votes), u uniform from a stream named by the episode seed,
the subtask, the history and the action), so the order is a sample of the empirical distribution
and is identical on every run.
"""

from __future__ import annotations

from reference.astar import Candidate
from reference.costs import Score
from reference.rng import seeded_rng


class FrequencySampling:
    needs_futures = False

    def __init__(self, seed: int) -> None:
        self.seed = seed

    def score(self, c: Candidate) -> Score:
        u = seeded_rng("freq", self.seed, c.subtask, *c.history, c.action).random()
        key = u ** (1.0 / c.votes)  # larger keys are drawn first
        return Score(None, None, None, None, None, None, 1.0 - key)
