"""`lhref golden gen` (random valid inputs) and `lhref golden compare` (the suite's number rule)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from reference import golden
from reference.golden import tools as golden_tools

ROOT = Path(__file__).resolve().parent.parent
FAST = [name for name in golden.all_suites() if name.split(".")[0] in ("task_tree", "costs", "embedding", "parse")]


def lhref(*args, stdin=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], input=stdin, capture_output=True, text=True,
                          cwd=ROOT, env=os.environ)


@pytest.mark.parametrize("name", FAST)
def test_generated_inputs_are_in_the_domain_and_repeat_for_the_same_seed(name):
    suite = golden.all_suites()[name]
    first = list(golden_tools.generate(suite, 40, 7))
    assert first == list(golden_tools.generate(suite, 40, 7))
    assert first != list(golden_tools.generate(suite, 40, 8))
    for data in first:
        golden.run_input(suite, data)  # raises CaseError if outside the domain
        golden.compact_json(data)


@pytest.mark.parametrize("name", ["astar.search", "baselines.cot", "sandbox.verdict", "dahlia.prompt"])
def test_recorded_suites_generate_replayable_inputs(name):
    suite = golden.all_suites()[name]
    for data in golden_tools.generate(suite, 1, 3):
        assert not golden.is_error(golden.expected_output(suite, json.loads(json.dumps(data))))


def test_every_suite_has_a_generator():
    assert [name for name, suite in golden.all_suites().items() if suite.generate is None] == []


def test_gen_then_run_then_compare_on_the_command_line(tmp_path):
    gen = lhref("golden", "gen", "costs.score", "--n", "5", "--seed", "2")
    assert gen.returncode == 0 and len(gen.stdout.splitlines()) == 5
    assert gen.stdout == lhref("golden", "gen", "costs.score", "--n", "5", "--seed", "2").stdout
    run = lhref("golden", "run", "costs.score", stdin=gen.stdout)
    (tmp_path / "a.jsonl").write_text(run.stdout)
    (tmp_path / "b.jsonl").write_text(run.stdout)
    same = lhref("golden", "compare", "costs.score", str(tmp_path / "a.jsonl"), str(tmp_path / "b.jsonl"))
    assert same.returncode == 0 and "5 agree, 0 differ" in same.stdout


SUITES = golden.all_suites()


@pytest.mark.parametrize("expected, actual, agree", [
    ('{"value": 1.0}', '{"value": 1}', True),          # how a language prints a whole float does not matter
    ('{"value": 1e-07}', '{"value": 1e-7}', True),
    ('{"value": 1e-07}', '{"value": 0.0000001}', True),
    ('{"value": 0.5}', '{"value": 0.5000000001}', True),  # within the suite's 1e-9
    ('{"value": 0.5}', '{"value": 0.500001}', False),
    ('{"value": 0.5}', '{"value": "0.5"}', False),
    ('{"value": 1}', '{"value": true}', False),         # a boolean is not a number
    ('{"error": "x"}', '{"error": "another message"}', True),
    ('{"error": "x"}', '{"value": 0.5}', False),
    ('{"value": 0.5}', '{"value": 0.5, "extra": 1}', False),
    ('{"value": 1' + "0" * 400 + '}', '{"value": 1e300}', False),
])
def test_compare_uses_the_suite_number_rule(tmp_path, expected, actual, agree):
    result = golden_tools.compare(SUITES["costs.norm"], [expected.encode()], [actual.encode()])
    assert (not result.differences) is agree


def test_an_exact_suite_allows_no_tolerance_but_ignores_number_printing():
    suite = SUITES["parse.future"]
    assert not golden_tools.compare(suite, [b'{"length": 2, "rejected": []}'],
                                    [b'{"length": 2.0, "rejected": []}']).differences
    assert golden_tools.compare(suite, [b'{"length": 2, "rejected": []}'],
                                [b'{"length": 2.0000000001, "rejected": []}']).differences


def test_compare_names_missing_lines_and_bad_json(tmp_path):
    (tmp_path / "e.jsonl").write_text('{"value": 1}\n{"value": 2}\n')
    (tmp_path / "a.jsonl").write_bytes(b'{"value": NaN}\n')
    proc = lhref("golden", "compare", "costs.norm", str(tmp_path / "e.jsonl"), str(tmp_path / "a.jsonl"))
    assert proc.returncode == 1
    assert "line 1: actual: not a JSON value" in proc.stdout and "expected has 2 lines, actual has 1" in proc.stdout
    missing = lhref("golden", "compare", "costs.norm", str(tmp_path / "e.jsonl"), str(tmp_path / "none.jsonl"))
    assert missing.returncode == 2 and "cannot read" in missing.stderr and "Traceback" not in missing.stderr


def test_golden_list_counts_the_committed_cases_of_every_suite_without_generating_them():
    from reference.commands.fixtures import _run
    status, out, _ = _run(["golden", "list"])
    rows = dict(line.split("\t") for line in out.splitlines())
    assert status == 0 and set(rows) == set(golden.all_suites())
    for name, count in rows.items():
        assert int(count) == len(list((golden.DEFAULT_DIR / name).glob("*.json"))) > 0, name
