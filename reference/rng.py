"""Seeded randomness: every random choice comes from a `random.Random` named by its purpose.

``seeded_rng("task_tree.execute/random-003")`` is the same stream on every run,
platform and PYTHONHASHSEED: the name is hashed with SHA-256, never `hash()`.
"""

from __future__ import annotations

import hashlib
import random


def stable_hash(*parts: object) -> int:
    """A 64-bit integer from SHA-256 of the parts' text, joined by the unit separator."""
    text = "\x1f".join(str(part) for part in parts)
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "big")


def seeded_rng(*parts: object) -> random.Random:
    """A fresh generator for one component, e.g. ``seeded_rng(seed, "scene")``."""
    return random.Random(stable_hash(*parts))
