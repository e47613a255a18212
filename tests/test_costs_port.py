"""The worked JavaScript port of the costs.* and embedding suites (docs/examples/costs_port.mjs) passes every
vector and agrees with the reference on random inputs from `golden gen`, whenever node is installed."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from reference import golden
from reference.golden import tools as golden_tools

ROOT = Path(__file__).resolve().parent.parent
PORT = ROOT / "docs" / "examples" / "costs_port.mjs"
SUITES = [name for name in golden.all_suites() if name.startswith(("costs.", "embedding."))]
pytestmark = pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")


def port(suite: str, inputs: list[dict]) -> list[bytes]:
    stdin = "".join(json.dumps(d) + "\n" for d in inputs)
    proc = subprocess.run(["node", str(PORT), suite], input=stdin.encode(), capture_output=True, timeout=120)
    assert proc.returncode == 0, proc.stderr.decode()
    return proc.stdout.split(b"\n")


@pytest.mark.parametrize("suite", SUITES)
def test_the_costs_port_passes_every_vector(suite):
    docs = [json.loads(p.read_text(encoding="utf-8")) for p in sorted((golden.DEFAULT_DIR / suite).glob("*.json"))]
    expected = [golden.compact_json(d["expected"]).encode() for d in docs]
    result = golden_tools.compare(golden.all_suites()[suite], expected, port(suite, [d["input"] for d in docs]))
    assert result.differences == [] and result.agree == len(docs)


@pytest.mark.parametrize("suite", SUITES)
def test_the_costs_port_agrees_on_random_inputs(suite):
    definition = golden.all_suites()[suite]
    inputs = list(golden_tools.generate(definition, 60, 11))
    expected = [golden.compact_json(golden.expected_output(definition, d)).encode() for d in inputs]
    result = golden_tools.compare(definition, expected, port(suite, inputs))
    assert result.differences == [] and result.agree == len(inputs)
