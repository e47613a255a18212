"""Determinism: state hashes per seed are stable across runs, processes and PYTHONHASHSEED."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from worlds.tabletop import TabletopEnv
from worlds.tabletop.world import state_hash

ROOT = Path(__file__).resolve().parents[2]
TASKS_CHECKED = ("A", "C", "H", "G1", "G4", "G10")
SCRIPT = """
import json
from worlds.tabletop import TabletopEnv
out = {}
for task in %r:
    hashes = []
    for seed in (0, 1):
        env = TabletopEnv(); env.reset(task, seed); env.run_oracle(); hashes.append(env.state_hash())
    out[task] = hashes
print(json.dumps(out, sort_keys=True))
"""


def oracle_hashes() -> dict:
    out = {}
    for task in TASKS_CHECKED:
        hashes = []
        for seed in (0, 1):
            env = TabletopEnv()
            env.reset(task, seed)
            env.run_oracle()
            hashes.append(env.state_hash())
        out[task] = hashes
    return out


def test_same_seed_same_hash_in_one_process():
    first, second = oracle_hashes(), oracle_hashes()
    assert first == second
    assert all(len(set(h)) == 2 for h in first.values())  # different seeds, different outcomes


def test_hashes_do_not_depend_on_pythonhashseed():
    expected = oracle_hashes()
    for hash_seed in ("0", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        result = subprocess.run([sys.executable, "-c", SCRIPT % (TASKS_CHECKED,)], cwd=ROOT, env=env,
                                capture_output=True, text=True, check=True)
        assert json.loads(result.stdout) == expected


def test_state_hash_is_sha256_of_canonical_json():
    env = TabletopEnv()
    env.reset("B", 3)
    state = env.state()
    assert env.state_hash() == state_hash(state) and len(state_hash(state)) == 64
    text = json.dumps(state, sort_keys=True, separators=(",", ":"), allow_nan=False)
    import hashlib
    assert state_hash(state) == hashlib.sha256(text.encode("utf-8")).hexdigest()


def test_every_reset_starts_from_a_fresh_world():
    env = TabletopEnv()
    env.reset("A", 5)
    start = env.state_hash()
    env.run_oracle()
    assert env.state_hash() != start
    env.reset("A", 5)
    assert env.state_hash() == start
