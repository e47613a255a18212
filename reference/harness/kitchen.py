"""The kitchen subtasks (DAHLIA Table V) behind `reference.dahlia`'s Protocols.

The tabletop's `TabletopWorld` adapter with the kitchen's own camera (the names perception gives, RGB and
depth images), a `KitchenEnv`, and a plan
interface whose actions are the kitchen API's verbs. Only this ring imports `worlds/`.
"""

from __future__ import annotations

from pathlib import Path

from reference import dahlia
from reference.commands import CommandError
from reference.harness import tabletop

ACTIONS = frozenset({"put_first_on_second", "slide_obj", "rotate_obj", "press_obj", "lift_obj"})


class KitchenWorld(tabletop.TabletopWorld):
    """The kitchen as its reporter perceives it: the names perception gives and each snapshot as the kitchen
    camera's RGB and depth images (`worlds.tabletop.kitchen_camera`), as on the tabletop."""

    def camera_doc(self) -> dict:
        from worlds.tabletop.depth import camera_doc
        from worlds.tabletop.kitchen_camera import KITCHEN_PX_PER_M
        return camera_doc(KITCHEN_PX_PER_M)

    def camera_pngs(self) -> tuple[bytes, bytes]:
        from worlds.tabletop.kitchen_camera import kitchen_camera_pngs
        return kitchen_camera_pngs(self.env.kitchen)


def plan_interface(api) -> dahlia.PlanInterface:
    return tabletop.plan_interface(api, ACTIONS)


def kitchen_env(task: str, seed: int):
    from worlds.tabletop.kitchen_env import KitchenEnv
    from worlds.tabletop.kitchen_tasks import KITCHEN_TASK_NAMES
    if task not in KITCHEN_TASK_NAMES:
        raise CommandError(f"unknown kitchen task {task!r}; expected one of {', '.join(KITCHEN_TASK_NAMES)}")
    if seed < 0:
        raise CommandError(f"--seed must be non-negative, got {seed}")
    env = KitchenEnv()
    env.reset(task, seed)
    return env


def run_episode(task: str, seed: int, variant: str, llm, config: dahlia.Config | None = None,
                render_dir: Path | None = None):
    """One DAHLIA run on a fresh kitchen scene; returns the loop's result, ground-truth success, the env."""
    env = kitchen_env(task, seed)
    result = dahlia.run_dahlia(KitchenWorld(env, render_dir), plan_interface(env.api), llm,
                               dahlia.VARIANTS[variant],
                               config or dahlia.Config(seed=seed))
    return result, env.success(), env
