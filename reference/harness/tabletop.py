"""The tabletop world behind `reference.dahlia`'s Protocols, and the tabletop's LLM choices.

Shared by `lhref dahlia`, `lhref sandbox run`, `lhref bench table3/table4`, the
golden suites and the tests. Only this ring imports `worlds/` and `llm_stub/`.
"""

from __future__ import annotations

from pathlib import Path

from reference import dahlia
from reference.commands import CommandError
from reference.llm import LLMError, MeteredLLM

ACTIONS = frozenset({"put_first_on_second"})
FRAME_DOC = ("workspace x in [0.25, 0.75], y in [-0.5, 0.5] metres; areas as [x_min, y_min, x_max, y_max]: "
             "top left [0.25, -0.5, 0.5, 0.0], top right [0.25, 0.0, 0.5, 0.5], bottom left [0.5, -0.5, 0.75, 0.0], "
             "bottom right [0.5, 0.0, 0.75, 0.5]")


class TabletopWorld:
    """`dahlia.DahliaWorld` over a reset `TabletopEnv`, as DAHLIA's reporter perceives it (Sec. III-D): the
    names perception gives, and each snapshot as the camera's RGB and depth images (always attached: they
    are the reporter's only view of where things are). `--render DIR` also writes a labelled picture;
    ``views``, when given, collects the scene's objects at each snapshot (the episode viewer draws them)."""

    def __init__(self, env, render_dir: Path | None = None, views: list | None = None) -> None:
        self.env, self.render_dir, self.shots, self.views = env, render_dir, 0, views

    @property
    def instruction(self) -> str:
        return self.env.instruction

    def object_names(self) -> list[str]:
        return self.env.api.get_obj_names()

    def observe(self) -> dict:
        return {"camera": self.camera_doc(), "objects": [{"name": n} for n in self.object_names()]}

    def images(self) -> tuple[str, ...]:
        from llm_stub.openai_compat import png_data_url
        self.save_render()
        if self.views is not None:
            self.views.append(self.env.scene()["objects"])
        return tuple(png_data_url(png) for png in self.camera_pngs())

    def camera_doc(self) -> dict:
        """What the reporter is told about its camera (resolution, frame)."""
        from worlds.tabletop.depth import camera_doc
        return camera_doc()

    def camera_pngs(self) -> tuple[bytes, bytes]:
        """The camera's RGB and depth images of the scene now."""
        from worlds.tabletop.depth import CAMERA_PX_PER_M, depth_png
        from worlds.tabletop.render import render_png
        world = self.env.world
        return render_png(world, CAMERA_PX_PER_M, labels=False), depth_png(world)

    def save_render(self) -> None:
        if self.render_dir is not None:  # before/after of each episode: shot 1, 2 = episode 1; 3, 4 = episode 2 ...
            self.shots += 1
            episode, moment = (self.shots + 1) // 2, ("before" if self.shots % 2 else "after")
            (self.render_dir / f"episode-{episode}-{moment}.png").write_bytes(self.env.render_png())
            from reference.pictures.scene import render_scene_svg  # the same view labelled, for people
            (self.render_dir / f"episode-{episode}-{moment}.svg").write_text(render_scene_svg(
                self.env.scene()["objects"], self.env.instruction, f"episode {episode}, {moment}"), encoding="utf-8")


class TruthWorld(TabletopWorld):
    """The reporter's world, plus ground truth at every after-snapshot (for scoring the reporter only)."""

    def __init__(self, env) -> None:
        super().__init__(env)
        self.truth: list[bool] = []
        self.calls = 0

    def images(self) -> tuple[str, ...]:
        self.calls += 1
        if self.calls % 2 == 0:
            self.truth.append(self.env.success())
        return super().images()


def api_callables(api) -> dict:
    """The plan-facing API: exactly the public methods of TabletopAPI (DAHLIA Table I)."""
    return {name: getattr(api, name) for name in sorted(dir(api)) if not name.startswith("_")
            and callable(getattr(api, name))}


def plan_interface(api, actions: frozenset[str] = ACTIONS) -> dahlia.PlanInterface:
    from worlds.tabletop.errors import TabletopError
    return dahlia.PlanInterface(api_callables(api), actions, (TabletopError,), FRAME_DOC)


def tabletop_env(task: str, seed: int):
    from worlds.tabletop import TASK_NAMES, TabletopEnv, TabletopError
    if task not in TASK_NAMES:
        raise CommandError(f"unknown task {task!r}; expected one of {', '.join(TASK_NAMES)}")
    if seed < 0:
        raise CommandError(f"--seed must be non-negative, got {seed}")
    env = TabletopEnv()
    try:
        env.reset(task, seed)
    except TabletopError as exc:
        raise CommandError(str(exc)) from None
    return env


def make_llm(spec: str, model: str | None = None, record: str | None = None,
             api_key_env: str | None = None, timeout: float = 120.0, *, text_only: bool = False) -> MeteredLLM:
    """--llm scripted | replay:FILE | openai:URL (with --model NAME); --record FILE wraps any of them."""
    from llm_stub.tabletop import ScriptedTabletopLLM
    from reference.harness import llms

    try:
        return llms.make_llm(spec, model, record, ScriptedTabletopLLM, api_key_env, timeout, text_only=text_only)
    except LLMError as exc:
        raise CommandError(str(exc)) from None


def run_episode(task: str, seed: int, variant: str, llm, config: dahlia.Config | None = None,
                render_dir: Path | None = None, views: list | None = None) -> tuple[dahlia.DahliaResult, bool, object]:
    """One DAHLIA run on a fresh scene; returns the loop's result, ground-truth success, the env.
    ``views`` collects the scene's objects before and after each episode (`TabletopWorld`)."""
    env = tabletop_env(task, seed)
    world = TabletopWorld(env, render_dir, views)
    result = dahlia.run_dahlia(world, plan_interface(env.api), llm, dahlia.VARIANTS[variant],
                               config or dahlia.Config(seed=seed))
    return result, env.success(), env
