"""Seeded random streams: one `random.Random` per (seed, component name).

The seed of a stream is a SHA-256 of the UTF-8 text "seed/component", so the
streams are independent of each other, of PYTHONHASHSEED and of call order in
other components.
"""

from __future__ import annotations

import hashlib
import random


def stream(seed: int, component: str) -> random.Random:
    """Return a fresh `random.Random` for `component` under the episode `seed`."""
    digest = hashlib.sha256(f"{int(seed)}/{component}".encode("utf-8")).digest()
    return random.Random(int.from_bytes(digest[:8], "big"))
