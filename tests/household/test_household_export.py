"""`lhref household export`: a task's initial scene as VirtualHome JSON that both executors run."""

import json

import pytest

from reference.cli import main

TASKS = [("base", "hard", 3), ("novel_scene", "simple", 1), ("scaling", "goals_4", 0)]


def export_and_plan(tmp_path, capsys, split, difficulty, index):
    scene = tmp_path / "scene.json"
    assert main(["household", "export", "--split", split, "--difficulty", difficulty, "--task", str(index),
                 "--out", str(scene)]) == 0
    capsys.readouterr()
    assert main(["household", "show", "--split", split, "--difficulty", difficulty, "--task", str(index),
                 "--json"]) == 0
    plan = json.loads(capsys.readouterr().out)["plan"]
    script = tmp_path / "plan.txt"
    script.write_text("\n".join(plan) + "\n", encoding="utf-8")
    return scene, script, plan


@pytest.mark.parametrize("split,difficulty,index", TASKS)
def test_the_exported_scene_runs_the_oracle_plan_in_household_exec(tmp_path, capsys, split, difficulty, index):
    scene, script, plan = export_and_plan(tmp_path, capsys, split, difficulty, index)
    document = json.loads(scene.read_text(encoding="utf-8"))
    assert set(document) == {"nodes", "edges"} and all({"id", "class_name", "states"} <= set(n)
                                                       for n in document["nodes"])
    assert main(["household", "exec", "--graph", str(scene), "--script", str(script)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert len(result["steps"]) == len(plan) and all(s["ok"] for s in result["steps"])


@pytest.mark.parametrize("split,difficulty,index", TASKS)
def test_the_exported_scene_runs_in_virtualhomes_executor_with_the_same_result(tmp_path, capsys, split,
                                                                               difficulty, index):
    pytest.importorskip("virtualhome_eval")
    pytest.importorskip("networkx")
    from worlds.household import interop

    scene, _, plan = export_and_plan(tmp_path, capsys, split, difficulty, index)
    program = interop.Program("export", tuple(plan), json.loads(scene.read_text(encoding="utf-8")))
    (theirs_ok, theirs_fail), their_final = interop.vh_run(program)
    (ours_ok, _), our_final = interop.ours_run(program)
    assert theirs_ok and ours_ok, theirs_fail
    assert interop._same_graph(their_final, our_final)


def test_exec_summary_is_one_line_per_script_line(tmp_path, capsys):
    scene, script, plan = export_and_plan(tmp_path, capsys, "base", "hard", 3)
    script.write_text(plan[0] + "\n[Grab] <plate> (100)\n", encoding="utf-8")
    assert main(["household", "exec", "--graph", str(scene), "--script", str(script), "--summary",
                 "--keep-going"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith("1 of 2 script lines executed")
    assert lines[1].startswith("  ok   ") and lines[2].startswith("  FAIL [Grab] <plate> (100)  (")
