"""`lhref tabletop render|oracle` and `lhref bench tabletop`: outputs and one-line errors."""

from __future__ import annotations

import json

import pytest

from reference.cli import main


def test_render_writes_a_png(tmp_path, capsys):
    out = tmp_path / "scene.png"
    assert main(["tabletop", "render", "--task", "A", "--seed", "3", "--out", str(out)]) == 0
    first = out.read_bytes()
    assert first.startswith(b"\x89PNG")
    assert main(["tabletop", "render", "--task", "A", "--seed", "3", "--out", str(out), "--after-oracle"]) == 0
    assert out.read_bytes() != first


def test_scene_prints_the_instruction_and_the_visible_objects(capsys):
    assert main(["tabletop", "scene", "--task", "J", "--seed", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["instruction"].startswith("Stack blocks with alternate colors on the ")
    assert set(report["params"]) == {"COLOR1", "COLOR2"}
    assert [o["kind"] for o in report["scene"]["objects"]].count("block") == 5
    assert main(["tabletop", "scene", "--task", "J", "--seed", "2"]) == 0
    assert "level 0" in capsys.readouterr().out


def test_oracle_json_has_rate_and_one_hash_per_seed(capsys):
    assert main(["tabletop", "oracle", "--tasks", "A,G2", "--seeds", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert list(report) == ["A", "G2"]
    for row in report.values():
        assert row["success_rate"] == 1.0 and len(row["state_hashes"]) == 2


@pytest.mark.parametrize("argv, message", [
    (["tabletop", "oracle", "--tasks", "A,K"], "unknown task K"),
    (["tabletop", "oracle", "--tasks", ","], "unknown task"),
    (["tabletop", "oracle", "--seeds", "0"], "--seeds must be at least 1"),
    (["tabletop", "render", "--task", "Z", "--out", "x.png"], "unknown task Z"),
    (["tabletop", "scene", "--task", "A", "--seed", "-1"], "--seed must be non-negative"),
    (["tabletop", "render", "--task", "A", "--seed", "-2", "--out", "x.png"], "--seed must be non-negative"),
])
def test_bad_input_is_one_line_on_stderr_and_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("lhref: error: ") and message in err
    assert not (tmp_path / "x.png").exists()


def test_render_to_a_missing_directory_fails_cleanly(tmp_path, capsys):
    assert main(["tabletop", "render", "--task", "A", "--out", str(tmp_path / "no" / "x.png")]) == 2
    assert capsys.readouterr().err.startswith("lhref: error: ")


def test_bench_prints_the_median(capsys):
    assert main(["bench", "tabletop", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert list(result) == ["median_ms_per_put"] and result["median_ms_per_put"] > 0
