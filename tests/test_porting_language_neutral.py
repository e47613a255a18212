"""The porting docs state their rules in terms any language has (issue: "a contract any language can meet"):
outside fenced examples they name no Python function a port would have to imitate."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "docs" / "porting.md", ROOT / "fixtures" / "golden" / "README.md"]
# Python functions, and Unicode tables a rule would depend on (a port must not need Python's version of them).
PYTHON_ONLY = re.compile(r"\brepr\b|\bstr\.strip\b|\bsplitlines\b|\bjson\.dumps\b|\bascii\(|\bisspace\b"
                         r"|\bisprintable\b|general categor|Unicode \d+\.\d")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)  # a quoted example: a fenced block, kept out of the check


def python_only_terms(text: str) -> list[str]:
    prose = FENCE.sub(lambda block: "\n" * block.group(0).count("\n"), text)  # keeps line numbers
    return [f"line {prose.count(chr(10), 0, m.start()) + 1}: {m.group(0)}" for m in PYTHON_ONLY.finditer(prose)]


def test_the_porting_docs_name_no_python_only_function_outside_examples():
    found = {doc.name: python_only_terms(doc.read_text(encoding="utf-8")) for doc in DOCS}
    assert found == {doc.name: [] for doc in DOCS}


def test_the_check_finds_a_term_in_prose_and_not_in_a_fenced_example():
    text = "Write it as Python's repr.\n```\nprint(json.dumps(x))\n```\nthen splitlines() it.\n"
    assert python_only_terms(text) == ["line 1: repr", "line 5: splitlines"]
    assert python_only_terms("escaped unless printable in the Unicode 14.0 general categories") == [
        "line 1: Unicode 14.0", "line 1: general categor"]
