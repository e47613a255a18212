"""Maximum one-to-one assignment between objects and goal slots.

The originals popped goals one by one with block-specific matches, so the score
depended on placement order (docs/spec-notes.md, "Tabletop world"). Here every goal is
scored on the final state: the number of goals met is the size of a maximum
bipartite matching between objects and the slots they satisfy (Kuhn's
augmenting paths, visiting objects and slots in list order, so it is deterministic).
"""

from __future__ import annotations

from typing import Callable, Sequence


def max_matching(objects: Sequence, slots: Sequence, fits: Callable[[object, object], bool]) -> list[tuple[int, int]]:
    """Return (object index, slot index) pairs of a maximum matching, sorted by slot."""
    edges = [[j for j, slot in enumerate(slots) if fits(obj, slot)] for obj in objects]
    owner: list[int | None] = [None] * len(slots)

    def augment(i: int, seen: set[int]) -> bool:
        for j in edges[i]:
            if j in seen:
                continue
            seen.add(j)
            if owner[j] is None or augment(owner[j], seen):
                owner[j] = i
                return True
        return False

    for i in range(len(objects)):
        augment(i, set())
    return sorted(((i, j) for j, i in enumerate(owner) if i is not None), key=lambda p: p[1])


def matched_count(objects: Sequence, slots: Sequence, fits: Callable[[object, object], bool]) -> int:
    return len(max_matching(objects, slots, fits))
