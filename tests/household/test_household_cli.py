"""`lhref household exec|stats|show|fixtures`: output contract and bad input (one line, exit 2)."""

import json

import pytest

from reference.cli import main
from worlds.household.testing import tiny_scene


@pytest.fixture
def files(tmp_path):
    graph = tmp_path / "graph.json"
    graph.write_text(json.dumps(tiny_scene()))

    def script(text, name="script.txt"):
        path = tmp_path / name
        path.write_text(text)
        return str(path)
    return str(graph), script, tmp_path


def _run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_exec_prints_steps_and_final_graph(files, capsys):
    graph, script, _ = files
    path = script("[Walk] <fridge> (10)\n[Open] <fridge> (10)\n[Grab] <plate> (100)\n")
    status, out, err = _run(capsys, "household", "exec", "--graph", graph, "--script", path)
    result = json.loads(out)
    assert status == 0 and err == ""
    assert [s["ok"] for s in result["steps"]] == [True, True, True]
    assert result["steps"][0] == {"line": "[Walk] <fridge> (10)", "ok": True, "reason": None}
    assert {"from_id": 1, "relation_type": "HOLDS_RH", "to_id": 100} in result["graph"]["edges"]


def test_exec_stops_at_the_first_failure_unless_keep_going(files, capsys):
    graph, script, _ = files
    path = script("[Grab] <plate> (100)\n[Walk] <fridge> (10)\n")
    _, out, _ = _run(capsys, "household", "exec", "--graph", graph, "--script", path)
    steps = json.loads(out)["steps"]
    assert len(steps) == 1 and not steps[0]["ok"] and steps[0]["reason"].startswith("not-close")
    _, out, _ = _run(capsys, "household", "exec", "--graph", graph, "--script", path, "--keep-going")
    assert [s["ok"] for s in json.loads(out)["steps"]] == [False, True]


def test_exec_char_id_and_jobs(files, capsys, tmp_path):
    graph, script, _ = files
    path = script("[Walk] <kitchen> (2)\n")
    _, out, _ = _run(capsys, "household", "exec", "--graph", graph, "--script", path, "--char-id", "1")
    assert json.loads(out)["steps"][0]["ok"]
    jobs = tmp_path / "jobs.jsonl"
    other = script("[StandUp]\n", "other.txt")
    jobs.write_text(json.dumps({"graph": graph, "script": path}) + "\n" + json.dumps({"graph": graph, "script": other}) + "\n")
    _, out, _ = _run(capsys, "household", "exec", "--jobs", str(jobs))
    results = [json.loads(line) for line in out.splitlines()]
    assert [r["steps"][0]["ok"] for r in results] == [True, False]


@pytest.mark.parametrize("script_text, graph_patch, message", [
    ("[Walk] <fridge> (10)\n[Grab plate\n", None, "line 2"),
    ("[Fly] <fridge> (10)\n", None, "unknown action"),
    ("[Walk] <ghost> (999)\n", None, "line 1: no node <ghost> (999)"),
    ("[Walk] <fridge> (10)\n", {"edges": [{"from_id": 1, "relation_type": "INSIDE", "to_id": 77}]}, "edges[0].to_id"),
    ("[Walk] <fridge> (10)\n", {"nodes": [{"id": 1, "class_name": "character"}]}, "nodes[0].properties"),
])
def test_bad_input_is_one_line_on_stderr_and_exit_2(files, capsys, script_text, graph_patch, message):
    graph, script, tmp_path = files
    if graph_patch is not None:
        doc = dict(tiny_scene(), **graph_patch)
        (tmp_path / "graph.json").write_text(json.dumps(doc))
    status, out, err = _run(capsys, "household", "exec", "--graph", graph, "--script", script(script_text))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("lhref: error: ") and message in err


def test_exec_rejects_non_json_graph_and_missing_files(files, capsys, tmp_path):
    graph, script, _ = files
    bad = tmp_path / "bad.json"
    bad.write_text("{nodes")
    status, _, err = _run(capsys, "household", "exec", "--graph", str(bad), "--script", script("[StandUp]\n"))
    assert status == 2 and "not valid JSON" in err and str(bad) in err
    status, _, err = _run(capsys, "household", "exec", "--graph", str(tmp_path / "none.json"), "--script", script("x"))
    assert status == 2 and err.count("\n") == 1


def test_show_prints_goal_predicates_scene_and_plan(capsys):
    status, out, _ = _run(capsys, "household", "show", "--split", "base", "--difficulty", "hard", "--task", "3")
    assert status == 0
    assert out.startswith("task base/hard/0003: ")
    for part in ("goal: ", "scene:", "oracle plan:", "[Grab]"):
        assert part in out
    status, out, _ = _run(capsys, "household", "show", "--split", "base", "--difficulty", "simple", "--task", "0", "--json")
    shown = json.loads(out)
    assert shown["task"]["id"] == "base/simple/0000" and shown["plan"]


@pytest.mark.parametrize("argv, message", [
    (["--split", "nope", "--difficulty", "simple", "--task", "0"], "unknown split"),
    (["--split", "novel_composition", "--difficulty", "simple", "--task", "0"], "unknown split"),
    (["--split", "base", "--difficulty", "simple", "--task", "850"], "--task must be in 0..849"),
])
def test_show_bad_input(capsys, argv, message):
    status, _, err = _run(capsys, "household", "show", *argv)
    assert status == 2 and message in err


def test_stats_json_contract(capsys):
    status, out, _ = _run(capsys, "household", "stats", "--json")
    stats = json.loads(out)
    assert status == 0
    assert stats["splits"]["base/simple"] == 850 and stats["splits"]["novel_composition/hard"] == 100
    assert stats["expert_trajectories"] == 550
    assert set(stats["oracle_success"]) == set(stats["splits"])
    assert all(rate == 1.0 for rate in stats["oracle_success"].values())


def test_fixtures_check_passes(capsys):
    status, _, _ = _run(capsys, "household", "fixtures", "--check")
    assert status == 0
