"""The stored task sets and D_expert: writing, reading and checking `fixtures/tasks/` and
`fixtures/expert/` (compact JSON Lines, sorted keys, byte-identical on every regeneration).

- fixtures/tasks/<split>-<difficulty>.jsonl : one task record per line (generate.make_task)
- fixtures/expert/d_expert.jsonl             : 550 oracle trajectories from the training split
  (TTA* Sec. IV-A: "We construct D_expert by randomly sampling 550 training trajectories"), each
  with the goal, every action, the observation text after it, and the segmentation into
  high-level subtasks ([start, end) action ranges) that C_state and C_key slice by.
"""

from __future__ import annotations

import json
from pathlib import Path

from .generate import FIXTURE_VERSION, rng_for
from .observation import observe_partial, render_text
from .oracle import solve
from .splits import ALL_SPLITS, SEED, SPLITS_BY_NAME, TRAINING_SPLIT, generate_all
from .tasks import task_world

EXPERT_SIZE = 550
EXPERT_FILE = "d_expert.jsonl"


def default_root() -> Path:
    """The repository's fixtures/ directory (next to the worlds/ package)."""
    return Path(__file__).resolve().parents[2] / "fixtures"


def dumps(record: dict) -> str:
    return json.dumps(record, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def task_file(root: Path, split: str, difficulty: str) -> Path:
    return Path(root) / "tasks" / f"{split}-{difficulty}.jsonl"


def expert_record(task: dict) -> dict:
    """One D_expert trajectory: the oracle's actions on the task with observations and segments."""
    world = task_world(task)
    trajectory = solve(world.initial, list(world.goal))
    return {
        "task": task["id"],
        "goal_text": task["goal_text"],
        "goal": task["goal"],
        "initial_observation": render_text(observe_partial(world.initial)),
        "steps": [{"action": a, "observation": render_text(observe_partial(s))}
                  for a, s in zip(trajectory.actions, trajectory.states)],
        "segments": [{"subtask": sub, "start": start, "end": end} for sub, start, end in trajectory.segments],
    }


def expert_tasks(training: list[dict], seed=SEED) -> list[dict]:
    """The seeded sample of training tasks whose oracle trajectories form D_expert (in task order)."""
    chosen = sorted(rng_for(seed, "d_expert").sample(range(len(training)), EXPERT_SIZE))
    return [training[i] for i in chosen]


def render_all(seed=SEED) -> dict[str, str]:
    """Every fixture file's text, keyed by its path relative to fixtures/."""
    generated = generate_all(seed)
    files = {"tasks/VERSION": f"{FIXTURE_VERSION}\n"}
    for (split, difficulty), tasks in generated.items():
        files[f"tasks/{split}-{difficulty}.jsonl"] = "".join(dumps(t) + "\n" for t in tasks)
    training = [t for d, _ in TRAINING_SPLIT.sizes for t in generated[("training", d)]]
    files[f"expert/{EXPERT_FILE}"] = "".join(dumps(expert_record(t)) + "\n" for t in expert_tasks(training, seed))
    return files


def write_all(root: Path | None = None, seed=SEED) -> list[Path]:
    root = Path(root or default_root())
    written = []
    for rel, text in sorted(render_all(seed).items()):
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)
        written.append(path)
    return written


def check_all(root: Path | None = None, seed=SEED) -> list[str]:
    """Relative paths of fixture files that differ from a fresh regeneration (empty: all equal)."""
    root = Path(root or default_root())
    differing = []
    for rel, text in sorted(render_all(seed).items()):
        path = root / rel
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            differing.append(rel)
    return differing


def load_tasks(split: str, difficulty: str, root: Path | None = None) -> list[dict]:
    path = task_file(Path(root or default_root()), split, difficulty)
    with open(path, encoding="utf-8") as handle:
        return [json.loads(line) for line in handle if line.strip()]


def load_expert(root: Path | None = None) -> list[dict]:
    path = Path(root or default_root()) / "expert" / EXPERT_FILE
    with open(path, encoding="utf-8") as handle:
        return [json.loads(line) for line in handle if line.strip()]


def split_names() -> list[tuple[str, str]]:
    """Every (split, difficulty) in declaration order, training last."""
    return [(s.name, d) for s in ALL_SPLITS for d, _ in s.sizes]


def known_split(split: str, difficulty: str) -> bool:
    return split in SPLITS_BY_NAME and difficulty in dict(SPLITS_BY_NAME[split].sizes)


__all__ = ["default_root", "write_all", "check_all", "load_tasks", "load_expert", "render_all",
           "expert_record", "split_names", "known_split", "task_file"]
