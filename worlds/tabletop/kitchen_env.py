"""The harness side of the kitchen subtasks (DAHLIA Table V), shaped like `TabletopEnv`.

`KitchenEnv.reset(task, seed)` builds a fresh kitchen and returns the plan-facing
`KitchenAPI`; `scene()` is the camera's view (blocks as on the tabletop, then the
fixtures and the kettle with their joint readings); `score()` / `success()` are
ground truth. The tabletop tasks stay in `TabletopEnv`, untouched.
"""

from __future__ import annotations

import copy

from . import camera
from .episode_env import EpisodeEnv
from .errors import TabletopError
from .kitchen import KitchenWorld
from .kitchen_api import KitchenAPI
from .kitchen_tasks import KITCHEN_TASK_NAMES, check, generate, oracle
from .tasks.base import Score
from .world import World


class KitchenEnv(EpisodeEnv):
    """One kitchen episode at a time; every reset builds a fresh world."""

    def reset(self, task: str, seed: int) -> KitchenAPI:
        """Generate subtask `task` (one of KITCHEN_TASK_NAMES) for `seed` and return the plan-facing API."""
        if not isinstance(task, str) or task not in KITCHEN_TASK_NAMES:
            raise TabletopError(f"unknown kitchen task {task!r}; expected one of {', '.join(KITCHEN_TASK_NAMES)}")
        self.check_seed(seed)
        episode = generate(task, seed)
        world = World([copy.deepcopy(o) for o in episode.objects], seed)
        self._world = KitchenWorld(world, [copy.deepcopy(f) for f in episode.fixtures], copy.deepcopy(episode.kettle),
                                     task)
        self._episode = episode
        self._initial = self._world.state()
        self._api = KitchenAPI(self._world)
        return self._api

    @property
    def kitchen(self) -> KitchenWorld:
        """The ground truth (for the harness, tests and tools; never for a plan)."""
        return self._ready()[0]

    def scene(self) -> dict:
        kitchen, _ = self._ready()
        view = camera.observe(kitchen.world)
        for rec in view["objects"]:  # a lifted block shows its height
            oid = next(o.oid for o in kitchen.world.visible_objects() if o.name == rec["name"])
            rec["position"][2] = round(kitchen.block_z(oid), 6)
            rec["held"] = kitchen.held is not None and kitchen.held[0] == oid
        return {"objects": view["objects"] + kitchen.observe()}

    def score(self) -> Score:
        kitchen, _ = self._ready()
        return check(self._episode.task, self._initial, kitchen.state(), self._episode.params)

    def run_oracle(self) -> None:
        _, api = self._ready()
        oracle(self._episode.task, api, dict(self._episode.params))

    def render_png(self) -> bytes:
        """A top-down PNG of the blocks, the fixtures at their joint positions and the kettle."""
        from .kitchen_render import render_kitchen_png
        return render_kitchen_png(self._ready()[0])
