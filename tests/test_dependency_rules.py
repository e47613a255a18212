"""The dependency rules of docs/index.md ("The house"), checked on the source with `ast`.

- The algorithms and their machinery (everything in `reference/` but the outer ring) import only the
  standard library and `reference` itself.
- `worlds/` imports neither `reference/` nor `llm_stub/`; `llm_stub/` imports nothing from `worlds/` and
  from `reference/` only the LLM protocol (and the embedding and seeding it shares).
- No module imports another in a circle, counting the imports made inside functions: a lazy import
  hides a circle from Python, not from a reader.
"""

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("reference", "llm_stub", "worlds")
# The outer ring: wiring of concrete worlds and LLMs, the vector generators, and hypothesis strategies.
OUTER_RING = {"cli.py", "__main__.py", "golden/strategies.py"}
OUTER_PACKAGES = {"commands", "harness", "golden/suites"}
# What llm_stub/ may take from reference/: the protocol it implements, and the shared seeding and embedding.
LLM_STUB_MAY_IMPORT = {"reference.llm", "reference.rng", "reference.embedding"}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


SOURCES = {module_name(p): p for top in PACKAGES for p in sorted((ROOT / top).rglob("*.py"))}


def imported_modules(path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0]


def project_imports(name: str) -> set[str]:
    """The project modules that module ``name`` imports, anywhere in its body.

    ``from a.b import c`` is an edge to ``a.b.c`` when that is a module, else to ``a.b``; a relative
    import is resolved against the module's package. A package's parent packages, which Python
    initialises first, are not edges: only what the source names is.
    """
    path = SOURCES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - (node.level - 1)]
                base = ".".join([*anchor, *([base] if base else [])])
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in SOURCES else base for a in node.names]
        else:
            continue
        found |= {t for t in targets if t in SOURCES and t != name}
    return found


GRAPH = {name: project_imports(name) for name in SOURCES}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as a list of modules (the first repeated at the end), or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for start in sorted(graph):
        if state.get(start):
            continue
        path, stack = [start], [iter(sorted(graph[start]))]
        state[start] = 1
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                state[path.pop()] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            elif not state.get(nxt):
                state[nxt] = 1
                path.append(nxt)
                stack.append(iter(sorted(graph[nxt])))
    return None


def algorithm_modules():
    for path in sorted((ROOT / "reference").rglob("*.py")):
        rel = path.relative_to(ROOT / "reference").as_posix()
        if rel in OUTER_RING or any(rel.startswith(p + "/") for p in OUTER_PACKAGES):
            continue
        yield path


@pytest.mark.parametrize("path", list(algorithm_modules()), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_algorithm_modules_import_only_the_standard_library_and_reference(path):
    foreign = {m for m in imported_modules(path) if m != "reference" and m not in sys.stdlib_module_names}
    assert foreign == set(), f"{path.name} imports {sorted(foreign)}"


@pytest.mark.parametrize("path", sorted((ROOT / "worlds").rglob("*.py")), ids=lambda p: str(p.relative_to(ROOT)))
def test_worlds_import_neither_reference_nor_llm_stub(path):
    assert {"reference", "llm_stub"} & set(imported_modules(path)) == set()


def test_llm_stub_takes_only_the_llm_protocol_from_reference():
    taken = {(name, target) for name, targets in GRAPH.items() if name.startswith("llm_stub")
             for target in targets if target.startswith("reference")}
    assert {t for _, t in taken} <= LLM_STUB_MAY_IMPORT, sorted(taken)
    assert not {(n, t) for n, targets in GRAPH.items() if n.startswith("llm_stub") for t in targets
                if t.startswith("worlds")}


def test_no_module_imports_another_in_a_circle():
    assert find_cycle(GRAPH) is None, " -> ".join(find_cycle(GRAPH))


def test_the_graph_sees_every_module_and_its_lazy_imports():
    """The checks above are only as good as the graph: it holds every module and the imports inside functions."""
    assert len(GRAPH) == len(list(ROOT.glob("reference/**/*.py"))) + len(list(ROOT.glob("llm_stub/**/*.py"))) + \
        len(list(ROOT.glob("worlds/**/*.py")))
    assert "reference.sandbox.interpreter" in GRAPH["reference.sandbox.process"]  # execute, for the fallback
    assert "reference.sandbox.zygote" in SOURCES and "reference.sandbox.wire" in GRAPH["reference.sandbox.zygote"]
    assert "llm_stub.tabletop.kitchen" in GRAPH["llm_stub.tabletop.model"]  # imported inside a function
    assert "reference.golden.vectors" in GRAPH["reference.golden"]  # a package re-exporting its module


def test_the_cycle_finder_finds_a_lazy_circle_and_a_long_one():
    assert find_cycle({"a": {"b"}, "b": {"a"}}) == ["a", "b", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"d"}, "d": {"b"}}) == ["b", "c", "d", "b"]
    assert find_cycle({"a": {"b", "c"}, "b": {"c"}, "c": set()}) is None
    # the edges of a module that imports inside a function, as the old sandbox and its process layer did
    assert find_cycle({"sandbox": {"process"}, "process": {"sandbox", "wire"}, "wire": set()}) == \
        ["process", "sandbox", "process"]
