"""Recorded transcripts replay byte for byte, and `lhref fixtures verify` names any drift."""

import json
import shutil

import pytest

pytest.importorskip("worlds.household")

from reference.cli import main  # noqa: E402
from reference.commands import fixtures  # noqa: E402


def test_every_recording_replays_and_matches_the_scripted_llm(capsys):
    assert main(["fixtures", "verify"]) == 0
    assert "fixtures verify: 0 problem(s)" in capsys.readouterr().out


def test_the_manifest_lists_every_recording():
    manifest = json.loads((fixtures.RECORDED / "MANIFEST.json").read_text(encoding="utf-8"))
    assert sorted(manifest) == sorted({**fixtures.RECORDINGS, **fixtures.REAL_RECORDINGS})
    for name, entry in manifest.items():
        assert (fixtures.RECORDED / entry["file"]).exists(), name
    for name in fixtures.REAL_RECORDINGS:  # no code here wrote these answers: nothing scripted to compare with
        assert manifest[name]["stub"] is None and manifest[name]["model"] == fixtures.REAL_MODEL


def _copy(tmp_path, monkeypatch, name):
    entry = json.loads((fixtures.RECORDED / "MANIFEST.json").read_text(encoding="utf-8"))[name]
    shutil.copy(fixtures.RECORDED / entry["file"], tmp_path / entry["file"])
    monkeypatch.setattr(fixtures, "RECORDED", tmp_path)
    return entry, tmp_path / entry["file"]


def test_a_changed_answer_is_reported_as_drift(tmp_path, monkeypatch):
    entry, path = _copy(tmp_path, monkeypatch, "dahlia-A-seed1-full")
    lines = path.read_text(encoding="utf-8").splitlines()
    record = json.loads(lines[-1])
    record["response"]["texts"] = ["the task is done"] * len(record["response"]["texts"])
    path.write_text("\n".join(lines[:-1] + [json.dumps(record)]) + "\n", encoding="utf-8")
    problems = fixtures.verify_recording("dahlia-A-seed1-full", entry)
    assert any(f"call {len(lines)}: the scripted LLM now answers the {record['request']['purpose']!r}" in p
               for p in problems)


def test_a_changed_prompt_is_a_replay_miss_naming_the_request(tmp_path, monkeypatch):
    entry, path = _copy(tmp_path, monkeypatch, "demo")
    lines = path.read_text(encoding="utf-8").splitlines()
    first = json.loads(lines[0])
    first["request"]["messages"][1]["content"] += " (an older template)"
    from reference.llm import LLMRequest
    first["key"] = LLMRequest.from_json(first["request"]).key()
    path.write_text("\n".join([json.dumps(first)] + lines[1:]) + "\n", encoding="utf-8")
    problems = fixtures.verify_recording("demo", entry)
    assert any("the replay failed: replay miss" in p and "'plan' request" in p for p in problems)


def test_a_vector_whose_transcript_drifted_is_named(tmp_path, monkeypatch):
    from reference.golden import all_suites

    name = "tta.episode"
    case = all_suites()[name].cases()[0]
    source = fixtures.GOLDEN / name / f"{case.case}.json"
    (tmp_path / name).mkdir()
    doc = json.loads(source.read_text(encoding="utf-8"))
    doc["input"]["llm"][2]["response"]["texts"] = ["Navigate(moon)"]
    (tmp_path / name / source.name).write_text(json.dumps(doc), encoding="utf-8")
    monkeypatch.setattr(fixtures, "GOLDEN", tmp_path)
    problems = fixtures.verify_vector_transcripts((name,))
    assert any(f"{name}/{source.name} call 3" in p and "the response differs" in p for p in problems)


def test_recording_a_parallel_benchmark_is_refused(tmp_path):
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, "-m", "reference", "bench", "table1", "--limit", "1", "--seeds", "1",
                           "--workers", "2", "--record", str(tmp_path / "r.jsonl")], capture_output=True, text=True)
    assert proc.returncode == 2 and "--record needs --workers 1" in proc.stderr
