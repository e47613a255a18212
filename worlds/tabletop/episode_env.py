"""What every tabletop harness shares: one episode at a time, its plan-facing API, its ground truth.

`TabletopEnv` (tasks A-J, G1-G10) and `KitchenEnv` (DAHLIA Table V) differ in how they build an
episode, score it and draw it; the accessors below are the same for both.
"""

from __future__ import annotations

import copy

from .errors import TabletopError


class EpisodeEnv:
    def __init__(self) -> None:
        self._world = None  # the ground-truth world of the current episode
        self._episode = None
        self._initial: dict | None = None
        self._api = None

    @property
    def api(self):
        return self._ready()[1]

    @property
    def episode(self):
        self._ready()
        return self._episode

    @property
    def instruction(self) -> str:
        return self.episode.instruction

    def state(self) -> dict:
        """Ground truth, hidden objects included (plain data)."""
        return self._ready()[0].state()

    def initial_state(self) -> dict:
        self._ready()
        return copy.deepcopy(self._initial)

    def state_hash(self) -> str:
        return self._ready()[0].state_hash()

    def success(self) -> bool:
        return self.score().success

    def score(self):
        raise NotImplementedError

    @staticmethod
    def check_seed(seed) -> None:
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise TabletopError(f"seed must be a non-negative integer, got {seed!r}")

    def _ready(self):
        if self._world is None or self._api is None:
            raise TabletopError("no episode: call reset(task, seed) first")
        return self._world, self._api
