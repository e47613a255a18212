"""The evaluation splits of TTA* Table I, the goal-scaling set, and the training split.

TTA* Sec. IV-A: "a Base set with 850 tasks, and three Generalization sets with novel
environments, novel objects, and novel tasks, containing 850, 700, and 250 tasks"; "Simple tasks
contain one goal, while hard tasks contain two or more goals"; "a Novel Composition set with 100
tasks that combine novel objects, environments, and tasks" (hard only); D_expert comes from "550
training trajectories that follow the Base-set distribution" with "strictly non-overlapping
tasks between the training and evaluation sets".
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

from .catalog import BASE_OBJECTS, NOVEL_OBJECTS
from .families import BASE_FAMILIES, NOVEL_FAMILIES
from .generate import make_task, rng_for
from .layouts import BASE_APARTMENTS, UNSEEN_APARTMENTS

SEED = 3  # the generation seed of the stored fixtures (issue 3)
HARD_GOAL_COUNTS = ((2, 50), (3, 35), (4, 15))  # (goals, weight) of a hard task
SCALING_GOALS = (1, 2, 3, 4, 5, 6)
SCALING_PER_COUNT = 50
TRAINING_PER_DIFFICULTY = 550


@dataclass(frozen=True)
class Split:
    name: str
    apartments: tuple
    objects: tuple
    families: tuple
    sizes: tuple  # ((difficulty, n_tasks), ...)


def _names(mapping) -> tuple:
    return tuple(mapping)


_BASE = (_names(BASE_APARTMENTS), _names(BASE_OBJECTS), tuple(f.name for f in BASE_FAMILIES))

EVALUATION_SPLITS = (
    Split("base", *_BASE, (("simple", 850), ("hard", 850))),
    Split("novel_scene", _names(UNSEEN_APARTMENTS), _BASE[1], _BASE[2], (("simple", 850), ("hard", 850))),
    Split("novel_object", _BASE[0], _names(NOVEL_OBJECTS), _BASE[2], (("simple", 700), ("hard", 700))),
    Split("novel_task", _BASE[0], _BASE[1], tuple(f.name for f in NOVEL_FAMILIES), (("simple", 250), ("hard", 250))),
    Split("novel_composition", _names(UNSEEN_APARTMENTS), _names(NOVEL_OBJECTS),
          tuple(f.name for f in NOVEL_FAMILIES), (("hard", 100),)),
    Split("scaling", *_BASE, tuple((f"goals_{n}", SCALING_PER_COUNT) for n in SCALING_GOALS)),
)
TRAINING_SPLIT = Split("training", *_BASE, (("simple", TRAINING_PER_DIFFICULTY), ("hard", TRAINING_PER_DIFFICULTY)))
ALL_SPLITS = EVALUATION_SPLITS + (TRAINING_SPLIT,)
SPLITS_BY_NAME = {s.name: s for s in ALL_SPLITS}


def goal_count(split: Split, difficulty: str, index: int, seed=SEED) -> int:
    if difficulty == "simple":
        return 1
    if difficulty.startswith("goals_"):
        return int(difficulty.split("_")[1])
    rng = rng_for(seed, f"goals:{split.name}/{difficulty}/{index}")
    counts, weights = zip(*HARD_GOAL_COUNTS)
    return rng.choices(counts, weights=weights)[0]


def fingerprint(task: dict) -> str:
    """Identity of a task's content (scene + goal), independent of its id and split."""
    content = {k: task[k] for k in ("apartment", "start_room", "objects", "open", "goal")}
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode("utf-8")).hexdigest()


def generate_split(split: Split, difficulty: str, seed=SEED, exclude=frozenset(), limit: int | None = None) -> list[dict]:
    """The tasks of one split/difficulty. Tasks whose fingerprint is in `exclude` are redrawn
    (the training split excludes every evaluation task)."""
    size = dict(split.sizes)[difficulty]
    tasks = []
    for index in range(size if limit is None else min(size, limit)):
        task_id = f"{split.name}/{difficulty}/{index:04d}"
        attempt = 0
        while True:
            task = make_task(task_id if attempt == 0 else f"{task_id}#{attempt}", seed, split.apartments,
                             split.objects, split.families, goal_count(split, difficulty, index, seed))
            if fingerprint(task) not in exclude:
                break
            attempt += 1
        task["id"] = task_id
        task["split"], task["difficulty"] = split.name, difficulty
        tasks.append(task)
    return tasks


def generate_all(seed=SEED) -> dict:
    """{(split, difficulty): [tasks]} for every split, the training split last and disjoint."""
    out = {}
    for split in EVALUATION_SPLITS:
        for difficulty, _ in split.sizes:
            out[(split.name, difficulty)] = generate_split(split, difficulty, seed)
    evaluation = frozenset(fingerprint(t) for tasks in out.values() for t in tasks)
    for difficulty, _ in TRAINING_SPLIT.sizes:
        out[("training", difficulty)] = generate_split(TRAINING_SPLIT, difficulty, seed, exclude=evaluation)
    return out
