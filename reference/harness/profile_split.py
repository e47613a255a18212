"""Where a run's time goes, by part of the code: a cProfile run's own time, attributed to the parts
named by the files the time was spent in.

A function in a project file is its file's part. Time in the standard library or a builtin (``sum``,
``json.dumps``, ``re``) belongs to whoever called it: it is shared among its callers in proportion to
the time each call edge recorded, and a caller that is itself outside the project passes its share up
the same way. So ``sum`` called from ``reference/embedding.py`` is cost scoring, and ``json.dumps``
called from ``reference/llm.py`` is metering. Project files named as shared (seeded random numbers,
used by the model and the search alike) pass their time up in the same way.

The profiler slows small functions more than large ones, so the shares are approximate; they say
where a regression came from, not what each part costs to the microsecond (docs/benchmarks.md).
"""

from __future__ import annotations

import cProfile
import os
import pstats
from collections.abc import Callable, Mapping, Sequence

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the project's folder


def project_file(filename: str) -> str | None:
    """``filename`` relative to the project's root, with ``/`` separators, or None outside it."""
    if filename.startswith(("~", "<")):
        return None
    path = os.path.abspath(filename)
    if not path.startswith(ROOT + os.sep) or os.sep + ".venv" + os.sep in path[len(ROOT):]:
        return None
    return os.path.relpath(path, ROOT).replace(os.sep, "/")


def part_of(relative: str, parts: Sequence[tuple[str, Sequence[str]]], default: str) -> str:
    """The first part one of whose prefixes ``relative`` starts with, else ``default``."""
    for name, prefixes in parts:
        if relative.startswith(tuple(prefixes)):
            return name
    return default


def split_seconds(stats: Mapping, parts: Sequence[tuple[str, Sequence[str]]], default: str,
                  shared: Sequence[str] = ()) -> dict[str, float]:
    """Own time of every profiled function, summed by part (``stats`` is ``pstats.Stats.stats``).

    Files under a ``shared`` prefix (helpers every part uses, such as seeded random numbers) pass their
    time to their callers, as the standard library does."""
    owners: dict[tuple, dict[str, float]] = {}  # function -> {part: fraction of its own time}

    def owner(function: tuple, visiting: frozenset) -> dict[str, float]:
        known = owners.get(function)
        if known is not None:
            return known
        relative = project_file(function[0])
        if relative is not None and not relative.startswith(tuple(shared)):
            result = {part_of(relative, parts, default): 1.0}
        else:
            callers = stats[function][4] if function in stats else {}
            edges = [(caller, edge[2]) for caller, edge in sorted(callers.items()) if caller not in visiting]
            total = sum(seconds for _, seconds in edges)
            result = {}
            if total <= 0.0:  # called only from outside the profiled code, or only in a cycle
                result = {default: 1.0}
            else:
                for caller, seconds in edges:
                    for part, fraction in owner(caller, visiting | {function}).items():
                        result[part] = result.get(part, 0.0) + fraction * seconds / total
        if not visiting:  # a result found inside a cycle guard may be partial: keep only top-level ones
            owners[function] = result
        return result

    out: dict[str, float] = {name: 0.0 for name, _ in parts}
    out.setdefault(default, 0.0)
    for function in sorted(stats):
        own = stats[function][2]
        for part, fraction in owner(function, frozenset()).items():
            out[part] = out.get(part, 0.0) + own * fraction
    return out


def profile(run: Callable[[], object]) -> pstats.Stats:
    """The profile of one call of ``run``."""
    profiler = cProfile.Profile()
    profiler.enable()
    try:
        run()
    finally:
        profiler.disable()
    return pstats.Stats(profiler)
