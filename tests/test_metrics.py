"""TTA* Sec. IV-A metrics."""

import math

import pytest

from reference import metrics


def test_success_and_goal_condition_rate():
    assert metrics.success(2, 2) and not metrics.success(1, 2) and not metrics.success(0, 0)
    assert metrics.goal_condition_rate(1, 4) == 0.25
    with pytest.raises(ValueError):
        metrics.goal_condition_rate(0, 0)


def test_execution_rate():
    assert metrics.execution_rate(9, 10) == 0.9 and metrics.execution_rate(0, 0) == 1.0


def test_brittleness_is_eq_10():
    assert metrics.brittleness(0.8, 0.6) == pytest.approx(25.0)
    assert metrics.brittleness(0.5, 0.5) == 0.0
    assert math.isnan(metrics.brittleness(0.0, 0.3))


def test_mean_and_population_std():
    assert metrics.mean([1, 2, 3]) == 2
    assert metrics.std([1, 3]) == 1.0
    assert math.isnan(metrics.mean([])) and math.isnan(metrics.std([]))
