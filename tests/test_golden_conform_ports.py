"""`lhref golden conform` on real ports: the JavaScript ports of docs/examples/ hold on every suite they port,
hostile inputs included, and deliberately broken copies of them fail with small shrunk counterexamples.

Needs node; without it these tests are skipped, except when ``LHREF_REQUIRE_NODE=1`` (as .ci/run sets it):
then a missing node fails them, so CI cannot pass by skipping.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from reference import golden

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "docs" / "examples"
PORTS = {
    "task_tree_port.mjs": [name for name in golden.all_suites() if name.startswith("task_tree.")],
    "costs_port.mjs": [name for name in golden.all_suites() if name.startswith(("costs.", "embedding."))],
}


@pytest.fixture(scope="module")
def node() -> str:
    """The node command line; with the flag that shows JSON.parse's number texts where node 20 needs it."""
    if shutil.which("node") is None:
        if os.environ.get("LHREF_REQUIRE_NODE") == "1":
            pytest.fail("node is not installed, and LHREF_REQUIRE_NODE=1")
        pytest.skip("node is not installed")
    flag = "--harmony-json-parse-with-source"
    probe = subprocess.run(["node", flag, "-e", 'JSON.parse("1", (k, v, c) => { if (!c) process.exit(1); })'],
                           capture_output=True)
    return f"node {flag}" if probe.returncode == 0 else "node"


def conform(port: str, *args: str) -> tuple[int, dict]:
    proc = subprocess.run([sys.executable, "-m", "reference", "golden", "conform", "--port", port, "--json", *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert proc.returncode in (0, 1), proc.stderr
    return proc.returncode, json.loads(proc.stdout)


@pytest.mark.parametrize("port", PORTS)
def test_the_worked_ports_conform_on_every_suite_they_port(node, port):
    status, report = conform(f"{node} {EXAMPLES / port}", "--suites", ",".join(PORTS[port]), "--n", "10",
                             "--hostile")
    assert status == 0 and report["ok"], [s for s in report["suites"] if not s["ok"]]
    for suite in report["suites"]:
        cases = len(list((golden.DEFAULT_DIR / suite["suite"]).glob("*.json")))
        assert suite["golden"] == {"agree": cases, "total": cases}
        assert suite["generated"]["total"] == 10 and suite["hostile"]["total"] >= 20
        assert suite["findings"] == [] and suite["invariants"]["held"] == suite["invariants"]["checked"]


def broken_copy(tmp_path: Path, good: str, bad: str) -> Path:
    source = (EXAMPLES / "task_tree_port.mjs").read_text(encoding="utf-8")
    assert source.count(good) == 1
    path = tmp_path / "broken_port.mjs"
    path.write_text(source.replace(good, bad), encoding="utf-8")
    return path


def test_a_port_that_prepends_new_children_fails_with_a_two_plan_counterexample(node, tmp_path):
    """Alg. 1 l.9 AddChild appends; a port that prepends agrees on every single-plan input and on no other."""
    port = broken_copy(tmp_path, "current.children.push(match)", "current.children.unshift(match)")
    status, report = conform(f"{node} {port}", "--suites", "task_tree.construct", "--n", "20")
    suite, = report["suites"]
    assert status == 1 and not report["ok"] and suite["golden"]["agree"] < suite["golden"]["total"]
    assert suite["invariants"]["violated"] == {"first-appearance-order": suite["invariants"]["violated"]
                                               ["first-appearance-order"]}
    disagreement = next(f for f in suite["findings"] if f["kind"] == "disagreement")
    violation = next(f for f in suite["findings"] if f["kind"] == "invariant")
    for finding in (disagreement, violation):  # the smallest such input: two one-subtask plans that differ
        plans = finding["input"]["plans"]
        assert len(plans) == 2 and all(len(plan) == 1 for plan in plans) and plans[0] != plans[1], finding
        assert finding["shrunk"]["to_bytes"] <= 24 < finding["shrunk"]["from_bytes"]
    assert violation["invariant"] == "first-appearance-order"


def test_a_port_that_inserts_alternatives_left_of_their_target_breaks_the_default_path(node, tmp_path):
    port = broken_copy(tmp_path, "siblings.splice(++at, 0, head)", "siblings.splice(at, 0, head)")
    status, report = conform(f"{node} {port}", "--suites", "task_tree.expand", "--n", "20")
    suite, = report["suites"]
    assert status == 1 and set(suite["invariants"]["violated"]) >= {"inserted-right-of-targets",
                                                                     "default-path-kept"}
    for finding in suite["findings"]:
        small = finding["input"]
        nodes = json.dumps(small["tree"]).count('"subtask"')
        assert nodes <= 4 and len(small["alternatives"]) == 1 and finding["shrunk"]["to_bytes"] <= 200, finding
