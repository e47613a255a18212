"""The kitchen subtasks (DAHLIA Table V) behind `reference.dahlia`'s Protocols.

The tabletop's `TabletopWorld` adapter with the kitchen's own view (it needs only an instruction,
the API's names, the camera view and a PNG), a `KitchenEnv`, and a plan
interface whose actions are the kitchen API's verbs. Only this ring imports `worlds/`.
"""

from __future__ import annotations

from pathlib import Path

from reference import dahlia
from reference.commands import CommandError
from reference.harness import tabletop

ACTIONS = frozenset({"put_first_on_second", "slide_obj", "rotate_obj", "press_obj", "lift_obj"})


class KitchenWorld(tabletop.TabletopWorld):
    """The kitchen's reporter reads the structured records of the camera view (joint readings, flags), and the
    picture only with ``images`` (for a VLM): the perceiving reporter covers the tabletop tasks only."""

    def __init__(self, env, images: bool = False, render_dir: Path | None = None) -> None:
        super().__init__(env, images, render_dir)
        self.attach = images

    def observe(self) -> dict:
        return self.env.scene()

    def images(self) -> tuple[str, ...]:
        self.save_render()
        if not self.attach:
            return ()
        from llm_stub.openai_compat import png_data_url
        return (png_data_url(self.env.render_png()),)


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
                images: bool = False, render_dir: Path | None = None):
    """One DAHLIA run on a fresh kitchen scene; returns the loop's result, ground-truth success, the env."""
    env = kitchen_env(task, seed)
    result = dahlia.run_dahlia(KitchenWorld(env, images, render_dir), plan_interface(env.api), llm,
                               dahlia.VARIANTS[variant],
                               config or dahlia.Config(seed=seed))
    return result, env.success(), env
