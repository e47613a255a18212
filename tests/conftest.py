"""Hypothesis profiles: `ci` (default) is derandomized so every run checks the same
examples; `dev` searches longer. Choose with HYPOTHESIS_PROFILE=dev.

The jobs of tests/beside.py start once the suite is collected, if a collected test asks for one; the
modules that use them run last. On two or more cores, tests/shards.py runs some of the modules in a
second pytest process at the same time."""

import os

import pytest
from hypothesis import HealthCheck, settings

import beside
from real_llm import require_real_llm

pytest_plugins = ("shards",)

settings.register_profile("ci", derandomize=True, max_examples=200, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=5000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def pytest_collection_modifyitems(session, config, items):
    items[:] = beside.jobs_last(items)


def pytest_collection_finish(session):
    beside.start_for(session.items)


def pytest_sessionfinish(session, exitstatus):
    beside.remove_all()


@pytest.fixture(scope="session")
def real_model_episodes():
    """The result of tests/real_llm_episodes_job.py: per episode its recorded run, its replay, its recording."""
    require_real_llm()
    return beside.JOBS["real_model_episodes"].result()


@pytest.fixture(scope="session")
def interop_rows():
    """The result of tests/interop_rows_job.py: `worlds.household.interop.compare` on every gold program."""
    result = beside.JOBS["interop_rows"].result()
    if "missing" in result:
        pytest.skip(f"{', '.join(result['missing'])} not installed")
    return result


@pytest.fixture(scope="session")
def hash_seed_regens():
    """The result of tests/hash_seed_regens_job.py: per PYTHONHASHSEED, the regen's status, stderr, folder."""
    return beside.JOBS["hash_seed_regens"].result()
