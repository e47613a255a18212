"""TTA* Table II "Majority Vote (Max)": the evaluation function replaced by the LLM's own vote.

    "Max, which chooses the most frequent action in the LLM-generated sequences" (Sec. IV-C).

Inside the same subtask search, the open list is ordered by how many of the k samples proposed
an action (most first; ties: first proposed first). No cost term and no future samples are used.
"""

from __future__ import annotations

from reference.astar import Candidate
from reference.costs import Score


class MajorityVote:
    needs_futures = False

    def score(self, c: Candidate) -> Score:
        f = 1.0 - c.votes / c.samples  # the most frequent action has the lowest f
        return Score(None, None, None, None, None, None, f)
