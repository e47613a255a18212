"""`lhref dahlia`, `lhref sandbox run`, `lhref bench table3|table4`: contracts, bad input, determinism."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from reference.cli import main

ROOT = Path(__file__).resolve().parent.parent


def lhref(*args, env=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})})


def run_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def test_dahlia_json_has_the_contracted_fields(capsys):
    data = run_json(capsys, "dahlia", "--task", "A", "--seed", "3", "--json")
    assert {"success", "episodes", "llm_calls"} <= set(data)
    assert all({"code", "status", "actions", "feedback"} <= set(e) for e in data["episodes"])
    assert isinstance(data["success"], bool) and data["llm_calls"] >= 2 * len(data["episodes"])


def test_open_loop_variants_run_one_episode(capsys):
    for variant in ("planner-only", "cap"):
        assert len(run_json(capsys, "dahlia", "--task", "J", "--seed", "1", "--variant", variant, "--json")["episodes"]) == 1


def test_record_then_replay_reproduces_the_run(tmp_path, capsys):
    record = tmp_path / "calls.jsonl"
    first = run_json(capsys, "dahlia", "--task", "E", "--seed", "2", "--record", str(record), "--json")
    again = run_json(capsys, "dahlia", "--task", "E", "--seed", "2", "--llm", f"replay:{record}", "--json")
    assert first == again and record.read_text(encoding="utf-8").count("\n") == first["llm_calls"]


def test_render_writes_before_and_after_pngs(tmp_path, capsys):
    data = run_json(capsys, "dahlia", "--task", "A", "--seed", "2", "--render", str(tmp_path), "--json")
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names[:2] == ["episode-1-after.png", "episode-1-before.png"]
    assert len(names) == 2 * len(data["episodes"])
    assert (tmp_path / "episode-1-before.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_text_output_shows_plan_log_and_feedback(capsys):
    assert main(["dahlia", "--task", "A", "--seed", "2"]) == 0
    out = capsys.readouterr().out
    assert "=== episode 1: code ran; reporter: task" in out and "ground truth: task" in out
    action_lines = [line for line in out.splitlines() if line.startswith("    put_first_on_second(")]
    assert action_lines and all(line.count("put_first_on_second(") == 1 for line in action_lines)  # one per line


def test_same_output_under_any_hash_seed():
    outs = {lhref("dahlia", "--task", "C", "--seed", "4", "--json", env={"PYTHONHASHSEED": s}).stdout for s in ("0", "7")}
    assert len(outs) == 1 and json.loads(outs.pop())["episodes"]


@pytest.mark.parametrize("args, message", [
    (["dahlia", "--task", "Z"], "unknown task 'Z'"),
    (["dahlia", "--task", "A", "--seed", "-2"], "--seed must be non-negative"),
    (["dahlia", "--task", "A", "--llm", "gpt"], "unknown --llm"),
    (["dahlia", "--task", "A", "--llm", "openai:http://127.0.0.1:9"], "needs --model"),
    (["dahlia", "--task", "A", "--llm", "replay:does/not/exist.jsonl"], "cannot read recording"),
    (["dahlia", "--task", "A", "--max-episodes", "0"], "--max-episodes must be at least 1"),
    (["sandbox", "run", "does/not/exist.py", "--task", "A"], "No such file"),
    (["bench", "table3", "--seeds", "0"], "--seeds must be in 1..1000000"),
        (["bench", "table3", "--seeds", "1000001"], "the in-context examples' scenes use the seeds above"),
    (["bench", "table4", "--variants", "full,best"], "unknown variant best"),
])
def test_bad_arguments_are_one_line_errors_with_exit_2(args, message):
    proc = lhref(*args)
    assert proc.returncode == 2 and message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


@pytest.mark.parametrize("plan, status, kind", [
    ("put_first_on_second('small red block with obj_id 3', 'orange zone with obj_id 1')\nx = 1 / 0\n", "error",
     "ZeroDivisionError"),
    ("import os\n", "rejected", "PlanRejected"),
    ("while True:\n    pass\n", "budget_exceeded", "StepBudgetExceeded"),
    ("get_obj_pos('ghost')\n", "error", "TabletopError"),
    ("\x00\x01 not python", "rejected", "PlanRejected"),
])
def test_sandbox_run_reports_every_outcome_and_exits_0(tmp_path, capsys, plan, status, kind):
    path = tmp_path / "plan.py"
    path.write_text(plan, encoding="utf-8")
    data = run_json(capsys, "sandbox", "run", str(path), "--task", "A", "--seed", "2", "--json")
    assert set(data) == {"status", "error", "reason", "actions", "printed", "output", "objects", "limits"}
    assert data["status"] == status and data["error"]["type"] == kind
    if status == "error" and kind == "ZeroDivisionError":
        assert data["actions"][0]["ok"] and data["error"]["line"] == 2
        assert data["objects"]["small red block with obj_id 3"][:2] == pytest.approx(
            data["objects"]["orange zone with obj_id 1"][:2], abs=0.01)
    assert "gray cloth with obj_id 6" in data["objects"] and "small yellow block with obj_id 4" in data["objects"]


def test_bench_table_json_with_few_seeds(capsys):
    data = run_json(capsys, "bench", "table3", "--seeds", "2", "--tasks", "A,H", "--variants", "cap,full", "--json")
    assert set(data["success_rate"]) == {"cap", "full"} and set(data["success_rate"]["full"]) == {"A", "H"}
    assert data["paper"]["cap"]["A"] == 86
    assert all(0 <= v <= 100 for row in data["success_rate"].values() for v in row.values())


def test_sandbox_run_of_a_non_utf8_file_is_a_one_line_error(tmp_path):
    path = tmp_path / "plan.py"
    path.write_bytes(b"\xff\xfe put")
    proc = lhref("sandbox", "run", str(path), "--task", "A")
    assert proc.returncode == 2 and "not UTF-8" in proc.stderr and "Traceback" not in proc.stderr


def test_calibration_command_rejects_bad_seeds():
    proc = lhref("bench", "dahlia-calibrate", "--seeds", "0")
    assert proc.returncode == 2 and "--seeds must be at least 1" in proc.stderr


def test_a_dead_planner_llm_is_an_error_exit_not_a_failed_task():
    proc = lhref("dahlia", "--task", "A", "--llm", "openai:http://127.0.0.1:9", "--model", "m", "--json")
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and lines[0].startswith("lhref: error: ")
    assert "127.0.0.1:9" in lines[0] and proc.stdout == ""  # no episode is printed as if it were a result

def test_the_reporter_always_gets_the_camera_images_so_there_is_no_images_flag(tmp_path, capsys):
    """The perceiving reporter's only view is the images: every run attaches them (a text-only server is what
    --llm-text-only is for), and the flag that once switched them on is gone rather than silently ignored."""
    record = tmp_path / "calls.jsonl"
    run_json(capsys, "dahlia", "--task", "A", "--seed", "0", "--record", str(record), "--json")
    reports = [json.loads(line) for line in record.read_text(encoding="utf-8").splitlines()]
    reports = [r for r in reports if r["request"]["purpose"] == "report"]
    assert reports and all(len([i for m in r["request"]["messages"] for i in m.get("images", ())]) == 4
                           for r in reports)  # before / after, RGB and depth
    proc = lhref("dahlia", "--task", "A", "--images")
    assert proc.returncode == 2 and "unrecognized arguments: --images" in proc.stderr
    assert "--images" not in lhref("dahlia", "--help").stdout


def test_the_sweep_runs_and_its_calibrated_point_is_table_iii(capsys):
    data = run_json(capsys, "bench", "dahlia-sweep", "--table", "table3", "--seeds", "1", "--values", "0,1", "--json")
    table3 = run_json(capsys, "bench", "table3", "--seeds", "1", "--json")["success_rate"]
    assert set(data["mean_sr"]) == {"0.0", "1.0"}
    for variant, rates in table3.items():
        assert data["mean_sr"]["1.0"][variant] == round(sum(rates.values()) / len(rates), 1)
    assert all(0.0 <= sr <= 100.0 for point in data["mean_sr"].values() for sr in point.values())
