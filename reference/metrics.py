"""TTA* Sec. IV-A metrics: SR, GCR, Exec, Brittleness (Eq. 10), and mean / std over seeds."""

from __future__ import annotations

import math
from collections.abc import Sequence


def success(satisfied: int, total: int) -> bool:
    """SR for one task: 'the agent completes the full task and reaches a final state that satisfies the task goal'."""
    return total > 0 and satisfied == total


def goal_condition_rate(satisfied: int, total: int) -> float:
    """GCR for one task: 'the proportion of goal conditions satisfied in the final state'."""
    if total <= 0:
        raise ValueError("goal_condition_rate: a task needs at least one goal condition")
    return satisfied / total


def execution_rate(valid: int, tried: int) -> float:
    """Exec: 'the proportion of generated actions that satisfy environment constraints'; 1.0 when nothing was tried."""
    return valid / tried if tried else 1.0


def brittleness(sr_base: float, sr_level: float) -> float:
    """TTA* Eq. 10: Brittleness_i = (SR_1 - SR_i) / SR_1 * 100%. Undefined (NaN) when SR_1 = 0."""
    if sr_base == 0:
        return math.nan
    return (sr_base - sr_level) / sr_base * 100.0


def mean(values: Sequence[float]) -> float:
    return math.fsum(values) / len(values) if values else math.nan


def std(values: Sequence[float]) -> float:
    """Population standard deviation over seeds (the paper does not say which; see docs/spec-notes.md)."""
    if not values:
        return math.nan
    mu = mean(values)
    return math.sqrt(math.fsum((v - mu) ** 2 for v in values) / len(values))
