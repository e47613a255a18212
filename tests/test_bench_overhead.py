"""`lhref bench overhead` splits the harness's time by part; the split follows the profile's call edges."""

import json
import os
import subprocess
import sys

import pytest

from reference.harness import profile_split
from reference.harness.profile_split import split_seconds

ROOT = profile_split.ROOT
PARTS = (("model", ("llm_stub/",)), ("scoring", ("reference/costs.py",)), ("parsing", ("reference/parsing.py",)))


def _fn(relative: str, name: str) -> tuple:
    return (os.path.join(ROOT, relative), 1, name)


def test_builtin_and_library_time_goes_to_their_callers_in_proportion():
    score, parse = _fn("reference/costs.py", "score"), _fn("reference/parsing.py", "parse")
    total = ("~", 0, "<built-in method builtins.sum>")
    regex = ("/usr/lib/python3.11/re/__init__.py", 10, "match")
    stats = {
        score: (1, 1, 2.0, 5.0, {}),
        parse: (1, 1, 1.0, 3.0, {}),
        total: (4, 4, 3.0, 3.0, {score: (3, 3, 1.5, 1.5), parse: (1, 1, 1.5, 1.5)}),  # half from each
        regex: (2, 2, 0.5, 1.0, {parse: (2, 2, 0.5, 1.0)}),
    }
    split = split_seconds(stats, PARTS, "other")
    assert split == pytest.approx({"model": 0.0, "scoring": 2.0 + 1.5, "parsing": 1.0 + 1.5 + 0.5, "other": 0.0})


def test_shared_project_files_pass_their_time_up_and_cycles_end():
    model, rng = _fn("llm_stub/household/model.py", "complete"), _fn("reference/rng.py", "seeded_rng")
    a, b = ("/usr/lib/python3.11/a.py", 1, "a"), ("/usr/lib/python3.11/b.py", 1, "b")
    stats = {
        model: (1, 1, 1.0, 2.0, {}),
        rng: (1, 1, 0.25, 0.25, {model: (1, 1, 0.25, 0.25)}),
        a: (1, 1, 0.1, 0.2, {b: (1, 1, 0.1, 0.2)}),  # a and b only call each other: no project caller
        b: (1, 1, 0.1, 0.2, {a: (1, 1, 0.1, 0.2)}),
    }
    split = split_seconds(stats, PARTS, "other", shared=("reference/rng.py",))
    assert split["model"] == pytest.approx(1.25) and split["other"] == pytest.approx(0.2)
    assert split_seconds(stats, PARTS, "other")["other"] == pytest.approx(0.45)  # rng.py alone: no named part


def test_files_outside_the_project_or_in_its_virtual_environment_are_not_project_files():
    assert profile_split.project_file(os.path.join(ROOT, "reference", "costs.py")) == "reference/costs.py"
    assert profile_split.project_file(os.path.join(ROOT, ".venv", "lib", "x.py")) is None
    assert profile_split.project_file("~") is None and profile_split.project_file("<string>") is None
    assert profile_split.project_file(os.path.dirname(ROOT) + os.sep + "elsewhere.py") is None


def test_the_command_reports_a_split_that_adds_up_to_the_median_and_its_targets():
    proc = subprocess.run([sys.executable, "-m", "reference", "bench", "overhead", "--tasks", "2", "--json"],
                          capture_output=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    split = result["split_ms_per_llm_call"]
    assert {"metering", "cost scoring", "prompt building", "parsing", "tree bookkeeping", "A* loop",
            "world"} <= set(split) and "scripted LLM" not in split
    assert all(ms >= 0.0 for ms in split.values())
    assert abs(sum(split.values()) - result["median_ms_per_llm_call"]) <= 1e-3 * len(split)
    assert split["cost scoring"] > 0.0 and split["world"] > 0.0
    assert result["targets_ms"] == {"harness": 0.5, "scripted_llm": 0.25}
