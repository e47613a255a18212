"""The Rust port of the parse.* suites and costs.score in docs/examples/rust_port (standard library only, no
crates) is built with cargo and passes `lhref golden conform --hostile` on each: the grammar of LLM text and the
cost terms are portable to a language with none of Python's string functions, JSON reader or exact sums.

Skipped when cargo is absent, except when ``LHREF_REQUIRE_RUST=1`` (as .ci/run sets it): then it fails.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from reference import golden

ROOT = Path(__file__).resolve().parents[1]
CRATE = ROOT / "docs" / "examples" / "rust_port"
SUITES = [name for name in golden.all_suites() if name.startswith("parse.")] + ["costs.score"]


def cargo() -> str | None:
    """cargo on PATH, or where rustup installs it (a non-login shell often lacks it on PATH)."""
    found = shutil.which("cargo")
    home = Path.home() / ".cargo" / "bin" / "cargo"
    return found or (str(home) if home.is_file() else None)


@pytest.fixture(scope="module")
def port(tmp_path_factory) -> str:
    command = cargo()
    if command is None:
        if os.environ.get("LHREF_REQUIRE_RUST") == "1":
            pytest.fail("cargo is not installed, and LHREF_REQUIRE_RUST=1")
        pytest.skip("cargo is not installed")
    target = tmp_path_factory.mktemp("rust-target")  # the build stays out of the repository
    env = {**os.environ, "CARGO_TARGET_DIR": str(target), "PATH": f"{Path(command).parent}{os.pathsep}{os.environ['PATH']}"}
    build = subprocess.run([command, "build", "--offline", "--release", "--locked", "--manifest-path",
                            str(CRATE / "Cargo.toml")], capture_output=True, text=True, env=env, timeout=900)
    assert build.returncode == 0, build.stderr
    return str(target / "release" / "lhref-rust-port")


def test_the_rust_port_conforms_on_its_suites_with_hostile_inputs(port):
    proc = subprocess.run([sys.executable, "-m", "reference", "golden", "conform", "--port", port, "--suites",
                           ",".join(SUITES), "--hostile", "--n", "200", "--json"], cwd=ROOT, capture_output=True,
                          text=True, timeout=900)
    report = json.loads(proc.stdout)
    assert proc.returncode == 0, proc.stdout
    assert sorted(s["suite"] for s in report["suites"]) == sorted(SUITES)


def test_the_rust_port_answers_each_vector_as_committed(port):
    """The same check without conform: every golden case's input, one stream per suite, compared by value."""
    from reference.golden.tools import value_difference
    for suite in SUITES:
        docs = [json.loads(p.read_text(encoding="utf-8")) for p in sorted((golden.DEFAULT_DIR / suite).glob("*.json"))]
        stdin = "".join(json.dumps(d["input"]) + "\n" for d in docs)
        proc = subprocess.run([port, suite], input=stdin.encode(), capture_output=True, timeout=60)
        answers = [json.loads(line) for line in proc.stdout.decode("utf-8").split("\n") if line]
        assert proc.returncode == 0 and len(answers) == len(docs), proc.stderr
        for doc, answer in zip(docs, answers):
            assert value_difference(doc["expected"], answer, doc.get("tolerance")) is None, (suite, doc["case"])
