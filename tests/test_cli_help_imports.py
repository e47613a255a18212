"""`lhref --help` and every subcommand's `--help` build the whole parser, so building it must import only
what the parser needs: no world, no model, no algorithm, no sandbox interpreter, no HTTP client. Each
command imports those when it runs (docs/benchmarks.md, "Everyday commands", times the result)."""

import json
import subprocess
import sys

import pytest

# What a parser never needs. A prefix stands for a package and everything under it.
HEAVY = ("numpy", "pymunk", "worlds", "llm_stub", "reference.dahlia", "reference.task_tree", "reference.tta",
         "reference.astar", "reference.baselines", "reference.pictures", "reference.harness.tabletop",
         "reference.harness.llms", "reference.harness.household", "reference.harness.kitchen",
         "reference.sandbox.run", "reference.sandbox.interpreter", "reference.sandbox.process",
         "reference.golden.conform", "reference.golden.tools", "reference.golden.hostile", "reference.llm",
         "urllib.request", "http.client")
# Light modules whose names share a prefix above.
LIGHT = {"reference.dahlia_variants"}

PROBE = """
import json, sys
before = set(sys.modules)
from reference import cli
cli.build_parser()
print(json.dumps(sorted(set(sys.modules) - before)))
"""


def loaded_by_the_parser() -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def heavy(names) -> list[str]:
    return [n for n in names if n not in LIGHT and any(n == h or n.startswith(h + ".") or
                                                       (h.startswith("reference.dahlia") and n.startswith(h + "_"))
                                                       for h in HEAVY)]


def test_building_the_parser_imports_nothing_a_command_needs_only_when_it_runs():
    loaded = loaded_by_the_parser()
    assert "reference.commands.dahlia" in loaded  # the probe did build every command's parser
    assert heavy(loaded) == []


@pytest.mark.parametrize("name", ["reference.dahlia", "reference.dahlia_prompts", "worlds.household.scene",
                                  "reference.sandbox.run", "urllib.request"])
def test_the_check_names_what_it_forbids(name):
    assert heavy([name]) == [name]
    assert heavy(["reference.dahlia_variants", "reference.cli", "reference.sandbox.budgets"]) == []


def test_the_sandbox_package_still_exports_every_name_it_lists():
    import reference.sandbox as sandbox

    for name in sandbox.__all__:
        assert getattr(sandbox, name) is not None
    assert set(sandbox.__all__) <= set(dir(sandbox))
    with pytest.raises(AttributeError, match="no attribute 'run_plans'"):
        sandbox.run_plans  # noqa: B018
