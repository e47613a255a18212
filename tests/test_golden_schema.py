"""fixtures/golden/case.schema.json describes every case file, and the worked port example passes its suites."""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from reference.golden import tools as golden_tools

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "fixtures" / "golden"
SCHEMA = json.loads((GOLDEN / "case.schema.json").read_text(encoding="utf-8"))
TYPES = {"object": dict, "string": str, "array": list, "boolean": bool}


def errors(value, schema, path="$"):
    """A validator for the JSON Schema keywords the case schema uses (no dependency needed)."""
    found = []
    kind = schema.get("type")
    if kind == "number":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return [f"{path}: not a number"]
    elif kind and not isinstance(value, TYPES[kind]):
        return [f"{path}: not of type {kind}"]
    if "const" in schema and (value != schema["const"] or type(value) is not type(schema["const"])):
        found.append(f"{path}: must be {schema['const']!r}")
    if "minLength" in schema and len(value) < schema["minLength"]:
        found.append(f"{path}: too short")
    if "minimum" in schema and value < schema["minimum"]:
        found.append(f"{path}: below {schema['minimum']}")
    if isinstance(value, dict):
        found += [f"{path}: missing {name!r}" for name in schema.get("required", []) if name not in value]
        properties = schema.get("properties", {})
        if schema.get("additionalProperties") is False:
            found += [f"{path}: unexpected {name!r}" for name in sorted(set(value) - set(properties))]
        for name, sub in properties.items():
            if name in value:
                found += errors(value[name], sub, f"{path}.{name}")
    return found


CASES = sorted(GOLDEN.glob("*/*.json"))


@pytest.mark.parametrize("path", CASES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_every_case_file_matches_the_schema(path):
    assert errors(json.loads(path.read_text(encoding="utf-8")), SCHEMA) == []


@pytest.mark.parametrize("broken", [
    {"suite": "x", "case": "y", "description": "d", "spec": {"ref": "r", "quote": "q"}, "input": {}, "expected": {}},
    {"format": 2, "suite": "x", "case": "y", "description": "d", "spec": {"ref": "r", "quote": "q"}, "input": {},
     "expected": {}},
    {"format": 1, "suite": "x", "case": "y", "description": "", "spec": {"ref": "r", "quote": "q"}, "input": {},
     "expected": {}},
    {"format": 1, "suite": "x", "case": "y", "description": "d", "spec": {"ref": "r"}, "input": {}, "expected": {}},
    {"format": 1, "suite": "x", "case": "y", "description": "d", "spec": {"ref": "r", "quote": "q"}, "input": {},
     "expected": {}, "tolerance": {"abs": -1}},
    {"format": 1, "suite": "x", "case": "y", "description": "d", "spec": {"ref": "r", "quote": "q"}, "input": [],
     "expected": {}, "extra": 1},
])
def test_the_schema_rejects_malformed_cases(broken):
    assert errors(broken, SCHEMA)


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
@pytest.mark.parametrize("suite", ["task_tree.construct", "task_tree.trunk", "task_tree.expand", "task_tree.execute"])
def test_the_worked_javascript_port_passes_the_task_tree_suites(suite):
    docs = [json.loads(p.read_text(encoding="utf-8")) for p in sorted((GOLDEN / suite).glob("*.json"))]
    stdin = "".join(json.dumps(d["input"]) + "\n" for d in docs)
    proc = subprocess.run(["node", str(ROOT / "docs" / "examples" / "task_tree_port.mjs"), suite], input=stdin,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    outputs = [json.loads(line) for line in proc.stdout.split("\n") if line]  # lines end at LF only: U+2028 is text
    assert len(outputs) == len(docs)
    for doc, output in zip(docs, outputs):  # error messages are not part of the contract
        assert golden_tools.value_difference(doc["expected"], output, doc.get("tolerance")) is None, doc["case"]
