"""The golden vectors: committed files equal a fresh regen, check names failures, run streams JSON Lines."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from reference import golden
from reference.cli import main

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "fixtures" / "golden"


def lhref(*args, stdin=None, env=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], input=stdin, capture_output=True,
                          text=True, cwd=ROOT, env={**os.environ, **(env or {})})


def tree_files(directory):
    return {p.relative_to(directory).as_posix(): p.read_bytes() for p in sorted(directory.glob("*/*.json"))}


def test_committed_vectors_pass_check():
    results = golden.check(GOLDEN)
    assert results and [r for r in results if r.problem] == []


@pytest.mark.parametrize("suite", ["task_tree.construct", "task_tree.expand", "task_tree.execute"])
def test_each_task_tree_suite_has_at_least_25_cases(suite):
    assert len(list((GOLDEN / suite).glob("*.json"))) >= 25


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    """One fresh regen, shared by the tests that only read it."""
    out = tmp_path_factory.mktemp("regen") / "golden"
    golden.regen(out)
    return out


def test_regen_reproduces_the_committed_files_byte_for_byte(regenerated):
    assert tree_files(regenerated) == tree_files(GOLDEN)


def test_regen_is_identical_under_any_hash_seed(hash_seed_regens):
    """Two other hash seeds, each in a process of its own, run beside the suite (tests/hash_seed_regens_job.py;
    the in-process regen above has a third, random one)."""
    assert sorted(hash_seed_regens) == ["0", "4242"]
    for seed, run in hash_seed_regens.items():
        assert run["status"] == 0, run["err"]
        assert tree_files(Path(run["folder"])) == tree_files(GOLDEN), f"PYTHONHASHSEED={seed}"


@pytest.fixture(scope="module")
def regenerated_twice(regenerated, tmp_path_factory):
    """A copy of the regen (times kept) with a stale case planted, regenerated again: (before, after)."""
    out = tmp_path_factory.mktemp("again") / "golden"
    shutil.copytree(regenerated, out)
    stale = out / "task_tree.construct" / "no-longer-generated.json"
    stale.write_text("{}", encoding="utf-8")
    before = {p.relative_to(out): (p.read_bytes(), p.stat().st_mtime_ns) for p in out.rglob("*.json") if p != stale}
    golden.regen(out)
    return out, before


def test_second_regen_changes_no_byte(regenerated_twice):
    out, before = regenerated_twice
    assert {p.relative_to(out): (p.read_bytes(), p.stat().st_mtime_ns) for p in out.rglob("*.json")} == before


def test_regen_removes_stale_cases(regenerated_twice):
    out, _ = regenerated_twice
    assert not (out / "task_tree.construct" / "no-longer-generated.json").exists()


def _copy_suite(tmp_path, suite="task_tree.execute"):
    golden.regen(tmp_path, only=suite)
    return tmp_path / suite


@pytest.mark.parametrize("mutate, problem", [
    (lambda d: d["expected"].update(status="FAILURE"), "expected.status: expected \"FAILURE\", got \"SUCCESS\""),
    (lambda d: d.pop("spec"), "field 'spec': missing"),
    (lambda d: d.update(format=2), "field 'format': expected 1"),
    (lambda d: d.update(suite="task_tree.expand"), "field 'suite'"),
    (lambda d: d.update(case="other"), "field 'case'"),
    (lambda d: d["input"].pop("outcomes"), "expected a result, got the error \"input: missing field 'outcomes'\""),
    (lambda d: d["input"]["tree"].update(subtask="A()"), "got the error \"input: tree.subtask: the root must be null"),
    (lambda d: d.update(surprise=1), "field 'surprise': not part of the case format"),
])
def test_check_names_the_failing_file_and_field(tmp_path, capsys, mutate, problem):
    suite_dir = _copy_suite(tmp_path)
    path = suite_dir / "single-success.json"
    doc = json.loads(path.read_text(encoding="utf-8"))
    mutate(doc)
    path.write_text(golden.canonical_json(doc), encoding="utf-8")
    status = main(["golden", "check", "--quiet", str(suite_dir)])
    out = capsys.readouterr().out
    assert status == 1
    assert f"FAIL {path}: " in out and problem in out
    assert sum(line.startswith("FAIL ") for line in out.splitlines()) == 1 and "passed, 1 failed" in out


def test_check_reports_invalid_json_and_non_canonical_form(tmp_path, capsys):
    suite_dir = _copy_suite(tmp_path)
    (suite_dir / "root-only.json").write_text("{not json", encoding="utf-8")
    doc = json.loads((suite_dir / "single-failure.json").read_text(encoding="utf-8"))
    (suite_dir / "single-failure.json").write_text(json.dumps(doc), encoding="utf-8")
    assert main(["golden", "check", "--quiet", str(suite_dir)]) == 1
    out = capsys.readouterr().out
    assert "root-only.json: not valid JSON" in out
    assert "single-failure.json: not in canonical JSON form" in out


def test_check_refuses_duplicate_descriptions_and_unknown_suites(tmp_path, capsys):
    suite_dir = _copy_suite(tmp_path)
    doc = json.loads((suite_dir / "single-failure.json").read_text(encoding="utf-8"))
    doc["description"] = json.loads((suite_dir / "root-only.json").read_text(encoding="utf-8"))["description"]
    (suite_dir / "single-failure.json").write_text(golden.canonical_json(doc), encoding="utf-8")
    (tmp_path / "no.such.suite").mkdir()
    (tmp_path / "no.such.suite" / "x.json").write_text("{}\n", encoding="utf-8")
    assert main(["golden", "check", "--quiet", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "field 'description': same as in" in out
    assert "folder 'no.such.suite' is not a known suite" in out


def test_check_of_a_missing_directory_is_one_line_and_exit_2():
    proc = lhref("golden", "check", "does/not/exist")
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "no such directory" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_run_streams_expected_objects_for_each_input_line():
    cases = sorted((GOLDEN / "task_tree.execute").glob("*.json"))[:5]
    docs = [json.loads(p.read_text(encoding="utf-8")) for p in cases]
    stdin = "".join(json.dumps(d["input"]) + "\n" for d in docs)
    proc = lhref("golden", "run", "task_tree.execute", stdin=stdin)
    assert proc.returncode == 0, proc.stderr
    assert [json.loads(line) for line in proc.stdout.splitlines()] == [d["expected"] for d in docs]


def test_run_answers_every_out_of_domain_line_with_an_error_object_and_goes_on():
    stdin = ('{"plans": [["A()"]]}\n{oops\n[1, 2]\n{"plans": [[1]]}\n{"plans": NaN}\n' + "[" * 100000 + "\n"
             '{"plans": []}\n')
    proc = subprocess.run([sys.executable, "-m", "reference", "golden", "run", "task_tree.construct"],
                          input=stdin.encode() + b"\xff\xfe\n", capture_output=True, cwd=ROOT)
    assert proc.returncode == 0 and b"Traceback" not in proc.stderr
    lines = [json.loads(line) for line in proc.stdout.decode().splitlines()]
    assert len(lines) == 8
    assert "tree" in lines[0] and lines[6] == {"tree": {"subtask": None, "children": []}}
    errors = [lines[i]["error"] for i in (1, 2, 3, 4, 5, 7)]
    assert errors[0].startswith("stdin line 2: not valid JSON")
    assert errors[1] == "stdin line 3: input: expected an object, got list"
    assert "plans[0][0]: a subtask must be a non-empty string" in errors[2]
    assert "NaN is not JSON" in errors[3]
    assert errors[4].startswith("stdin line 6: ")
    assert errors[5].startswith("stdin line 8: not UTF-8")


def test_run_answers_huge_numbers_with_an_error():
    proc = lhref("golden", "run", "costs.norm", stdin='{"x": 1' + "0" * 400 + '}\n{"x": 1e300}\n')
    assert proc.returncode == 0, proc.stderr
    first, second = [json.loads(line) for line in proc.stdout.splitlines()]
    assert "too large" in first["error"] and second == {"value": 1.0}


def test_run_unknown_suite():
    proc = lhref("golden", "run", "no.such.suite", stdin="")
    assert proc.returncode == 2 and "unknown suite 'no.such.suite'" in proc.stderr


def test_canonical_json_refuses_nan():
    with pytest.raises(ValueError):
        golden.canonical_json({"x": float("nan")})


def test_first_difference_respects_tolerance():
    assert golden.first_difference({"x": 1.0}, {"x": 1.0 + 1e-12}, "expected", {"abs": 1e-9}) is None
    assert golden.first_difference({"x": 1.0}, {"x": 1.1}, "expected", {"abs": 1e-9}) == "expected.x: expected 1.0, got 1.1"
    assert golden.first_difference([1, 2], [1, 2, 3], "e") == "e: expected 2 items, got 3"
