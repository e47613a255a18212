"""The dependency rules of docs/index.md, checked on the source: algorithms are pure standard library."""

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
OUTER_RING = {"cli.py", "golden.py", "__main__.py", "testing.py"}  # wiring, vectors, and hypothesis strategies
OUTER_PACKAGES = {"commands", "suites", "harness"}


def imported_modules(path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0]


def algorithm_modules():
    for path in sorted((ROOT / "reference").rglob("*.py")):
        rel = path.relative_to(ROOT / "reference")
        if rel.parts[0] in OUTER_PACKAGES or (len(rel.parts) == 1 and rel.name in OUTER_RING):
            continue
        yield path


@pytest.mark.parametrize("path", list(algorithm_modules()), ids=lambda p: p.name)
def test_algorithm_modules_import_only_the_standard_library_and_reference(path):
    foreign = {m for m in imported_modules(path) if m != "reference" and m not in sys.stdlib_module_names}
    assert foreign == set(), f"{path.name} imports {sorted(foreign)}"


@pytest.mark.parametrize("path", sorted((ROOT / "worlds").rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT)))
def test_worlds_import_neither_reference_nor_llm_stub(path):
    assert {"reference", "llm_stub"} & set(imported_modules(path)) == set()
