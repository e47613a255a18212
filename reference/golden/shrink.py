"""A delta debugger over JSON values: the smallest input that still fails, found greedily and deterministically.

`shrink(value, fails)` repeatedly replaces the value by the first of its one-step simplifications (`simpler`,
biggest cuts first: a key dropped, a run of list items removed in halves, quarters, ... down to one item as
ddmin does, then each part simplified in place) that still fails, until none does or the budget of tried
candidates is spent (resuming where the last success was, ddmin's usual saving). ``fails`` takes a batch of
candidates and says which still fail, so the caller can ask a port a whole batch at once. A candidate is tried
only if it is smaller by `measure` (the length of its compact JSON, then the text itself), which no cycle of
simplifications can undo: shrinking ends.

The run needs no hypothesis (a test-only dependency) and repeats exactly: the same value and the same
answers give the same result.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Callable, Iterator

BATCH = 200  # candidates per call of ``fails``: for a port, per start of its program


def measure(value: object) -> tuple[int, str]:
    text = json.dumps(value, sort_keys=True, ensure_ascii=False, separators=(",", ":"))
    return len(text), text


def shrink(value: object, fails: Callable[[list[object]], list[bool]], budget: int) -> tuple[object, int]:
    """The smallest failing value found and how many candidates were tried (at most ``budget``).

    After a success the next round resumes at the same place in the new value's candidates (the ones before
    it were tried on a value much like it); only a round that finds nothing from there starts again at the
    beginning, so the result is a local minimum unless the budget ran out."""
    tried, start = 0, 0
    while tried < budget:
        found, position = None, start
        for batch in _batches(itertools.islice(_smaller(value), start, None), BATCH):
            batch = batch[:budget - tried]
            if not batch:
                break
            hit = next((i for i, failed in enumerate(fails(batch)) if failed), None)
            if hit is not None:  # the ones after it were asked ahead, in the same start of the port: not tried
                found, position, tried = batch[hit], position + hit, tried + hit + 1
                break
            tried += len(batch)
            position += len(batch)
            if tried >= budget:
                break
        if found is not None:
            value, start = found, position
        elif start > 0:
            start = 0
        else:
            break
    return value, tried


def _smaller(value: object) -> Iterator[object]:
    size, seen = measure(value), set()
    for candidate in simpler(value):
        key = measure(candidate)
        if key < size and key[1] not in seen:
            seen.add(key[1])
            yield candidate


def _batches(items: Iterator[object], size: int) -> Iterator[list[object]]:
    batch = []
    for item in items:
        batch.append(item)
        if len(batch) == size:
            yield batch
            batch = []
    if batch:
        yield batch


def simpler(value: object) -> Iterator[object]:
    """One-step simplifications of a JSON value, the biggest first (lazily: large inputs have many)."""
    if isinstance(value, dict):
        keys = sorted(value)
        for key in keys:
            yield {k: v for k, v in value.items() if k != key}
        for key in keys:
            for part in simpler(value[key]):
                yield {**value, key: part}
    elif isinstance(value, list):
        size = len(value)
        while size >= 1:
            for start in range(0, len(value), size):
                yield value[:start] + value[start + size:]
            size //= 2
        for i, item in enumerate(value):
            for part in simpler(item):
                yield [*value[:i], part, *value[i + 1:]]
    elif isinstance(value, bool):
        if value:
            yield False
    elif isinstance(value, str):
        yield ""
        yield value[:len(value) // 2]
        yield value[len(value) // 2:]
        if len(value) <= 64:
            for i in range(len(value)):
                yield value[:i] + value[i + 1:]
    elif isinstance(value, int):
        yield from (0, value // 2 if value > 0 else -(-value // 2), value - 1 if value > 0 else value + 1)
    elif isinstance(value, float):
        yield from (0.0, float(round(value)), value / 2)
        if value.is_integer():
            yield int(value)
