"""Generators and splits: Table I sizes, determinism, disjoint training, commonsense placement."""

import collections
import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

from worlds.household.fixtures import check_all, dumps, load_tasks, split_names
from worlds.household.generate import build_scene
from worlds.household.splits import SPLITS_BY_NAME, fingerprint, generate_split
from worlds.household.tasks import task_goal, task_world

TABLE_I = {"base/simple": 850, "base/hard": 850, "novel_scene/simple": 850, "novel_scene/hard": 850,
           "novel_object/simple": 700, "novel_object/hard": 700, "novel_task/simple": 250, "novel_task/hard": 250,
           "novel_composition/hard": 100}


def test_stored_splits_have_table_one_sizes():
    sizes = {f"{s}/{d}": len(load_tasks(s, d)) for s, d in split_names()}
    assert {k: sizes[k] for k in TABLE_I} == TABLE_I
    assert [sizes[f"scaling/goals_{n}"] for n in range(1, 7)] == [50] * 6
    assert sizes["training/simple"] + sizes["training/hard"] >= 550


def test_difficulty_is_the_number_of_goals():
    for split, difficulty in split_names():
        for task in load_tasks(split, difficulty):
            n = len(task["goal"])
            if difficulty == "simple":
                assert n == 1
            elif difficulty == "hard":
                assert n >= 2
            else:
                assert n == int(difficulty.split("_")[1])


def test_training_is_disjoint_from_every_evaluation_split():
    evaluation = {fingerprint(t) for s, d in split_names() if s != "training" for t in load_tasks(s, d)}
    training = [fingerprint(t) for d in ("simple", "hard") for t in load_tasks("training", d)]
    assert not evaluation & set(training)


def test_splits_use_their_vocabularies():
    for split, difficulty in split_names():
        spec = SPLITS_BY_NAME[split]
        for task in load_tasks(split, difficulty):
            assert task["apartment"] in spec.apartments
            assert set(task["families"]) <= set(spec.families)
            assert {o[0] for o in task["objects"]} <= set(spec.objects)


def test_no_goal_holds_initially():
    for split, difficulty in split_names():
        for task in load_tasks(split, difficulty):
            world = task_world(task)
            assert not any(p.satisfied(world.initial) for p in task_goal(task)), task["id"]


def test_placement_is_usually_but_not_always_commonsense():
    where = collections.Counter()
    for task in load_tasks("base", "simple") + load_tasks("base", "hard"):
        scene = {n["id"]: n["class_name"] for n in build_scene(task)["nodes"]}
        for obj, _, dest in task["objects"]:
            if obj == "plate":
                where[scene[dest]] += 1
    ranked = [loc for loc, _ in where.most_common()]
    assert ranked[0] == "kitchen_cabinet"
    assert where["kitchen_cabinet"] < sum(where.values())  # sometimes elsewhere
    assert where["dishwasher"] > where["fridge"]           # rarely in the fridge


def test_regenerating_a_sample_equals_the_stored_files():
    for split, difficulty in split_names():
        fresh = generate_split(SPLITS_BY_NAME[split], difficulty, limit=5)
        stored = load_tasks(split, difficulty)[:5]
        if split == "training":
            continue  # redraws depend on the evaluation set: checked in full below
        assert [dumps(t) for t in fresh] == [dumps(t) for t in stored]


def test_full_regeneration_is_byte_identical():
    assert check_all() == []


def _digest_in_subprocess(hash_seed: str) -> str:
    code = ("import hashlib; from worlds.household.splits import SPLITS_BY_NAME, generate_split; "
            "from worlds.household.fixtures import dumps; "
            "t = generate_split(SPLITS_BY_NAME['novel_composition'], 'hard', limit=20); "
            "print(hashlib.sha256(''.join(dumps(x) for x in t).encode()).hexdigest())")
    env = dict(os.environ, PYTHONHASHSEED=hash_seed)
    root = Path(__file__).resolve().parents[2]
    return subprocess.run([sys.executable, "-c", code], env=env, cwd=root, capture_output=True, text=True,
                          check=True).stdout.strip()


def test_generation_is_identical_under_any_hash_seed():
    digests = {_digest_in_subprocess(seed) for seed in ("0", "1", "4242")}
    assert len(digests) == 1
    here = generate_split(SPLITS_BY_NAME["novel_composition"], "hard", limit=20)
    assert digests == {hashlib.sha256("".join(dumps(x) for x in here).encode()).hexdigest()}


def test_task_records_are_compact_json():
    line = Path(__file__).resolve().parents[2].joinpath("fixtures/tasks/base-simple.jsonl").read_text().splitlines()[0]
    assert json.loads(line)["id"] == "base/simple/0000" and ": " not in line
