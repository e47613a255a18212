"""`lhref golden conform`: a port that crashes, hangs, answers short or writes garbage fails, never passes; the
shrinker finds small inputs; the invariants hold on the reference's own answers and catch broken ones."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from real_llm import alive
from reference import golden
from reference.golden import invariants, shrink
from reference.golden.conform import conform_suite, render
from reference.golden.port import run_port
from reference.golden.tools import answer_line, generate

ROOT = Path(__file__).resolve().parent.parent
SUITES = golden.all_suites()

# costs.f in a few lines of Python; MODE makes it misbehave on the input with h = 0.45 (the golden case `sum`).
TOY_PORT = r'''
import json, os, sys, time
mode = os.environ.get("MODE", "")
for line in sys.stdin:
    d = json.loads(line)
    good = isinstance(d, dict) and all(type(d.get(k)) in (int, float) and 0 <= d[k] <= 1 for k in ("g", "h"))
    answer = json.dumps({"value": d["g"] + d["h"]} if good else {"error": "out of the domain"})
    if d.get("h") == 0.45:
        if mode == "crash":
            sys.exit("segfault, more or less")
        if mode == "hang":
            time.sleep(60)
        if mode == "garbage":
            answer = '{"value": NaN}'
        if mode == "not-utf8":
            sys.stdout.buffer.write(b'{"value": "\xff"}\n'); sys.stdout.flush(); continue
        if mode == "short":
            continue
        if mode == "wrong":
            answer = json.dumps({"value": d["g"] + d["h"] + 1e-6})
    print(answer, flush=True)
if mode == "extra":
    print("{}")
if mode == "exit-1":
    sys.exit(1)
'''


def sleeper() -> str:
    """A `sleep` argument no other process has, to find the port's child by (a pid may be reused at once)."""
    return f"60.{os.getpid()}{time.monotonic_ns() % 10**6:06d}"


def running(argument: str) -> bool:
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            argv = cmdline.read_bytes().split(b"\0")[:2]
            if argv == [b"sleep", argument.encode()] and alive(int(cmdline.parent.name)):
                return True
        except OSError:
            continue
    return False


def wait_gone(argument: str, seconds: float = 10) -> bool:
    """True once the `sleep argument` process has ended (SIGKILL is delivered, not waited for)."""
    deadline = time.monotonic() + seconds
    while running(argument) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not running(argument)


def lhref(*args, env=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})}, timeout=300)


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    path = tmp_path_factory.mktemp("toy") / "costs_f_port.py"
    path.write_text(TOY_PORT)
    return path


def test_a_correct_port_holds_and_exits_0(toy):
    proc = lhref("golden", "conform", "--port", f"{sys.executable} {toy}", "--suites", "costs.f", "--n", "20",
                 "--json")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads(proc.stdout)
    suite, = report["suites"]
    assert report["ok"] and suite["golden"] == {"agree": 3, "total": 3}
    assert suite["generated"] == {"agree": 20, "total": 20} and "hostile" not in suite
    assert suite["invariants"] == {"properties": ["costs-in-unit-interval"], "answers": 22, "checked": 22,
                                   "held": 22, "violated": {}}


@pytest.mark.parametrize("mode, problem", [
    ("crash", "crashed: exited with status 1; stderr: ...segfault, more or less"),
    ("hang", "hung: no answer within 1 s"),
    ("garbage", "invalid answer: not JSON"),
    ("not-utf8", "invalid answer: not UTF-8"),
    ("short", "answered too few lines: exited with status 0"),
    ("wrong", ".value: expected"),
])
def test_a_port_that_misbehaves_on_one_line_fails_on_that_line_only(toy, mode, problem, monkeypatch):
    monkeypatch.setenv("MODE", mode)
    report = conform_suite([sys.executable, str(toy)], SUITES["costs.f"], 0, 0, False, 1.0)
    assert not report.ok and report.counts["golden"][1] == 3
    assert any(problem in finding.what for finding in report.findings)
    if mode != "short":  # a dropped line shifts the answers after it: more than one line disagrees
        assert report.counts["golden"][0] == 2 and report.disagreements == 1
    if mode == "wrong":  # shrunk through the port, and still the same failure
        finding, = report.findings
        assert finding.input == {"g": 0, "h": 0.45} and finding.sizes == (18, 16) and "expected 0.45" in finding.what
        text = render("port", [report]).splitlines()
        assert text[2].split() == ["costs.f", "2/3", "0/0", "-", "2/2", "FAIL"]
        assert "  disagreement (golden sum): .value: expected 0.45, got 0.450001" in text
        assert any(line.startswith("    input, shrunk from 18 to 16 bytes") for line in text)
        assert text[-1] == "conform: 1 of 1 suites fail: costs.f"


@pytest.mark.parametrize("mode, note", [("extra", "more answer lines"), ("exit-1", "exited with status 1")])
def test_output_after_the_last_answer_and_a_failing_exit_are_failures(toy, mode, note, monkeypatch):
    monkeypatch.setenv("MODE", mode)
    report = conform_suite([sys.executable, str(toy)], SUITES["costs.f"], 0, 0, False, 5.0)
    assert report.disagreements == 0 and not report.ok and any(note in n for n in report.notes)


def test_a_hung_port_is_killed_with_its_children(tmp_path):
    script, argument = tmp_path / "hang.sh", sleeper()
    script.write_text(f"#!/bin/sh\nsleep {argument} &\nwait\n")
    script.chmod(0o755)
    run = run_port([str(script)], "costs.f", [b"{}"], 2.0)
    assert run.answers[0].problem.startswith("hung") and wait_gone(argument)


def test_a_crash_does_not_hide_the_lines_after_it(toy, monkeypatch):
    monkeypatch.setenv("MODE", "crash")
    lines = [b'{"g": 0, "h": 0}', b'{"g": 0, "h": 0.45}', b'{"g": 0, "h": 0}', b'{"g": 1, "h": 0}']
    run = run_port([sys.executable, str(toy)], "costs.f", lines, 5.0)
    assert [a.problem is None for a in run.answers] == [True, False, True, True] and run.starts == 2
    assert [a.value for a in run.answers if a.problem is None] == [{"value": 0}, {"value": 0}, {"value": 1}]


def test_the_command_errors_are_one_line_and_exit_2(toy):
    for args, message in [(["--port", ""], "--port: the command is empty"),
                          (["--port", "x", "--suites", "no.such"], "unknown suite 'no.such'"),
                          (["--port", "/no/such/program", "--suites", "costs.f", "--n", "0"], "cannot start the port"),
                          (["--port", "'unclosed", "--suites", "costs.f"], "--port: No closing quotation")]:
        proc = lhref("golden", "conform", *args)
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and message in proc.stderr, proc.stderr
    assert lhref("golden", "conform", "--help").returncode == 0


def test_the_reference_conforms_to_itself_on_hostile_input_too():
    """`golden run` is a port of itself: every golden, generated and hostile line agrees (lone surrogates too)."""
    proc = lhref("golden", "conform", "--port", f"{sys.executable} -m reference golden run",
                 "--suites", "parse.plan,costs.g", "--n", "10", "--hostile", "--json")
    report = json.loads(proc.stdout)
    assert proc.returncode == 0 and report["ok"], proc.stdout[:2000]
    assert all(s["hostile"]["total"] > 40 for s in report["suites"])


# --------------------------------------------------------------------------- the delta debugger


def test_shrinking_finds_the_smallest_failing_list_and_repeats():
    def fails(batch):
        return [isinstance(v, dict) and 7 in v.get("xs", []) and 3 in v.get("xs", []) for v in batch]
    value = {"xs": list(range(40)), "name": "a long irrelevant text"}
    small, tried = shrink.shrink(value, fails, 2000)
    assert small in ({"xs": [3, 7]}, {"xs": [7, 3]}) and 0 < tried < 2000
    assert shrink.shrink(value, fails, 2000) == (small, tried)


def test_shrinking_stops_at_its_budget_with_a_failing_value():
    small, tried = shrink.shrink(list(range(100)), lambda batch: [len(v) > 0 for v in batch], 5)
    assert tried == 5 and len(small) > 0


# --------------------------------------------------------------------------- the invariants


@pytest.mark.parametrize("name", sorted({s for i in invariants.INVARIANTS for s in i.suites}))
def test_the_invariants_hold_on_the_references_own_answers(name):
    suite, checked = SUITES[name], 0
    cases = [json.loads(p.read_text(encoding="utf-8")) for p in sorted((golden.DEFAULT_DIR / name).glob("*.json"))]
    recorded = name in ("astar.search", "tta.episode")  # a generated input records a whole run: slow
    inputs = [c["input"] for c in cases] + list(generate(suite, 0 if recorded else 40, 3))
    for data in inputs:
        answer = golden.expected_output(suite, data)
        if not golden.is_error(answer):
            checked += 1
            assert invariants.violations(name, data, answer) == []
    assert checked >= 3


def _broken(name, data, change):
    answer = golden.expected_output(SUITES[name], data)
    change(answer)
    return {i.name for i, _ in invariants.violations(name, data, answer)}


def test_the_invariants_catch_answers_that_break_the_papers():
    plans = {"plans": [["A(x)", "B(y)"], ["C(z)"], ["C(z)", "D(w)"], ["C(z)", "E(v)"]]}
    swap = lambda a: a["tree"]["children"].reverse()  # noqa: E731
    assert _broken("task_tree.construct", plans, swap) == {"first-appearance-order"}
    assert _broken("task_tree.trunk", plans, swap) == {"trunk-by-agreement"}
    assert "trie" in _broken("task_tree.construct", plans, lambda a: a["tree"]["children"].append(
        {"subtask": "A(x)", "children": []}))
    tree = {"subtask": None, "children": [{"subtask": "Acquire(p, fridge)", "children": [
        {"subtask": "Place(p, t)", "children": []}]}]}
    expand = {"tree": tree, "failure_prone_types": ["Acquire"], "alternatives": {"0": [["Acquire(p, cab)"]]}}
    assert _broken("task_tree.expand", expand, lambda a: a["tree"]["children"].reverse()) == {
        "inserted-right-of-targets", "default-path-kept"}
    execute = {"tree": tree, "outcomes": {"0": False}}
    assert _broken("task_tree.execute", execute, lambda a: a.update(status="SUCCESS")) == {
        "success-iff-a-path-succeeds"}
    assert _broken("task_tree.execute", {"tree": tree, "outcomes": {"0": True, "0.0": True}},
                   lambda a: a["visits"].append("0")) >= {"no-rerun", "depth-first"}
    assert _broken("costs.softmax_weights", {"similarities": [0.2, 0.9], "temperature": 0.5},
                   lambda a: a["weights"].__setitem__(0, 0.5)) == {"softmax-sums-to-one"}
    assert _broken("costs.g", {"alpha": 0.5, "c_path": 0.5, "c_state": 1}, lambda a: a.update(value=1.5)) == {
        "costs-in-unit-interval"}


def test_an_astar_that_pops_out_of_f_order_is_caught():
    case = json.loads((golden.DEFAULT_DIR / "astar.search" / "edge-backtrack-to-a-sibling.json").read_text())
    answer = case["expected"]
    assert invariants.violations("astar.search", case["input"], answer) == []
    assert len(answer["tries"]) >= 2
    answer["tries"][0], answer["tries"][1] = answer["tries"][1], answer["tries"][0]
    assert "pops-in-f-order" in {i.name for i, _ in invariants.violations("astar.search", case["input"], answer)}


def test_golden_run_refuses_a_lone_surrogate_instead_of_crashing():
    proc = subprocess.run([sys.executable, "-m", "reference", "golden", "run", "parse.future"], cwd=ROOT,
                          input=b'{"text": "\\ud800 DONE"}\n{"text": "\\ud83d\\ude00 DONE"}\n', capture_output=True)
    first, second = (json.loads(line) for line in proc.stdout.splitlines())
    assert proc.returncode == 0 and golden.is_error(first) and second == {"length": None, "rejected": ["😀 DONE"]}


@pytest.mark.parametrize("sig, status, said", [(signal.SIGINT, 130, "lhref: interrupted"),
                                               (signal.SIGTERM, 143, "lhref: terminated")])
def test_an_interrupted_conform_leaves_no_port_running(tmp_path, sig, status, said):
    marker, script, argument = tmp_path / "started", tmp_path / "slow.sh", sleeper()
    script.write_text(f"#!/bin/sh\ntouch {marker}\nexec sleep {argument}\n")
    script.chmod(0o755)
    proc = subprocess.Popen([sys.executable, "-m", "reference", "golden", "conform", "--port", str(script),
                             "--suites", "costs.f", "--n", "0", "--timeout", "60"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # as at a terminal:
    # a shell starts a background job (`pytest &`) with SIGINT ignored, and Python keeps an inherited SIG_IGN
    deadline = time.monotonic() + 30
    while not (marker.exists() and running(argument)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert running(argument)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    assert (proc.returncode, err.strip(), out) == (status, said, "")
    assert wait_gone(argument)


def _smallest_input(name, needs=None):
    paths = sorted((golden.DEFAULT_DIR / name).glob("*.json"), key=lambda p: (p.stat().st_size, p.name))
    return next(d["input"] for d in (json.loads(p.read_text(encoding="utf-8")) for p in paths)
                if not golden.is_error(d["expected"]) and (needs is None or needs in d["input"]))


@pytest.mark.parametrize("name, path, value", [
    ("astar.search", ("world",), None), ("astar.search", ("subtask",), 0),
    ("astar.search", ("config", "costs", "top_k"), -1), ("astar.search", ("config", "costs", "temperature"), -1),
    ("tta.episode", ("world",), []), ("baselines.cot", ("world",), "x"),
    ("dahlia.prompt", ("ctxt",), None), ("dahlia.episode", ("instruction",), 5),
])
def test_golden_run_answers_the_hostile_fields_that_crashed_it_with_an_error(name, path, value):
    """Found by `conform --hostile` against `golden run` itself: each raised past the suite's domain errors."""
    data = _smallest_input(name, path[0])
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    answer = answer_line(SUITES[name], json.dumps(data).encode(), 1)
    assert golden.is_error(answer), answer


def test_the_hostile_inputs_are_deterministic_distinct_and_cover_every_documented_variant():
    from reference.golden import hostile
    paths = sorted((golden.DEFAULT_DIR / "costs.score").glob("*.json"))
    cases = [json.loads(p.read_text(encoding="utf-8")) for p in paths]
    bases = hostile.choose_bases([(c["case"], c["input"], c["expected"]) for c in cases])
    first = hostile.hostile_inputs(bases)
    assert first == hostile.hostile_inputs(bases) and len(bases) == hostile.BASES
    assert len({item.line for item in first}) == len(first)
    variants = {item.name.rsplit(":", 1)[1] for item in first}
    documented = {name for name, _ in hostile.STRING_VARIANTS + hostile.NUMBER_VARIANTS + hostile.TYPE_VARIANTS}
    assert documented | {"missing", "long-line", f"nested-{hostile.DEEP}-deep"} <= variants
    assert {f"no-input:{name}" for name, _ in hostile.NO_INPUT} <= {item.name for item in first}
    assert max(len(item.line) for item in first) > hostile.LONG_LINE
