"""The harness side of the tabletop: reset a task, hand out the API, observe, score.

Only the harness sees `reset(task, seed)`, `scene()` (the reporter's input: what
the camera sees) and `success()` / `score()` (ground truth); a plan sees only the
`TabletopAPI` object (DAHLIA Table I), so none of these are on it.
"""

from __future__ import annotations

import copy

from . import camera
from .api import TabletopAPI
from .episode_env import EpisodeEnv
from .errors import TabletopError
from .tasks import TASK_NAMES, TASKS, Score
from .world import World


class TabletopEnv(EpisodeEnv):
    """One episode at a time; every reset builds a fresh world and physics space."""

    def reset(self, task: str, seed: int) -> TabletopAPI:
        """Generate task `task` (A-J, G1-G10) for `seed` and return the plan-facing API."""
        if not isinstance(task, str) or task not in TASKS:
            raise TabletopError(f"unknown task {task!r}; expected one of {', '.join(TASK_NAMES)}")
        self.check_seed(seed)
        episode = TASKS[task].generate(seed)
        self._episode = episode
        self._world = World([copy.deepcopy(o) for o in episode.objects], seed)
        self._initial = self._world.state()
        self._api = TabletopAPI(self._world)
        return self._api

    @property
    def world(self) -> World:
        """The ground-truth world (for the harness, tests and tools; never for a plan)."""
        return self._ready()[0]

    def scene(self) -> dict:
        """What the camera sees now (plain data)."""
        return camera.observe(self._ready()[0])

    def score(self) -> Score:
        """Every goal of the task scored on the current state."""
        world, _ = self._ready()
        return TASKS[self._episode.task].check(self._initial, world.state(), self._episode.params)

    def run_oracle(self) -> None:
        """Let the task's scripted oracle solve the episode through the API."""
        self._ready()
        TASKS[self._episode.task].oracle(self._api, dict(self._episode.params))

    def render_png(self) -> bytes:
        """A top-down PNG of what the camera sees now."""
        from .render import render_png
        return render_png(self._ready()[0])

