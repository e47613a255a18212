"""Cross-check against VirtualHome's own executor as shipped in `virtualhome-eval` (optional).

This is the only module that touches the optional package, and only inside functions: the
household world itself stays pure standard library. It replays the package's gold programs
(`programs_processed_precond_nograb_morepreconds`: a program file and its initial graph each)
through our world and through `evolving_graph.ScriptExecutor.execute`, instance-bound by node id
as the package's evaluation does (`eval_utils.reformat_actions`).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass

from .errors import ScriptError
from .execute import run_lines
from .scene import State
from .script import parse_line, script_lines

_DATASET = os.path.join("dataset", "programs_processed_precond_nograb_morepreconds")


@dataclass(frozen=True)
class Program:
    name: str          # e.g. results_intentions_march-13-18/file628_2
    lines: tuple       # the action lines as written in the program file
    graph: dict        # the parsed initial scene graph


def dataset_root() -> str:
    import virtualhome_eval  # optional dependency (the `interop` extra)
    return os.path.join(os.path.dirname(virtualhome_eval.__file__), _DATASET)


def load_programs(limit: int | None = None) -> list[Program]:
    """Every program with an initial graph, in sorted path order (JSON parsed here, outside timing)."""
    root = dataset_root()
    programs_dir = os.path.join(root, "executable_programs")
    found = []
    for dirpath, _, files in os.walk(programs_dir):
        for name in files:
            if name.endswith(".txt"):
                found.append(os.path.join(dirpath, name))
    programs = []
    for path in sorted(found):
        graph_path = path.replace("executable_programs", "init_and_final_graphs")[:-4] + ".json"
        if not os.path.exists(graph_path):
            continue
        with open(path, encoding="utf-8") as handle:
            lines = tuple(line for _, line in script_lines(handle.read()))
        with open(graph_path, encoding="utf-8") as handle:
            graph = json.load(handle)["init_graph"]
        rel = os.path.relpath(path, programs_dir)
        programs.append(Program(rel.split(os.sep, 1)[-1][:-4], lines, graph))
        if limit is not None and len(programs) >= limit:
            break
    return programs


def ours_run(program: Program):
    """((executable, index of the first failing line or None), final State) in our world; the
    character is the first node of class `character`, as VirtualHome's char_index 0."""
    state = State.from_dict(program.graph)
    try:
        lines = [parse_line(text, i + 1) for i, text in enumerate(program.lines)]
    except ScriptError as exc:
        return (False, exc.line - 1), state
    steps, final = run_lines(state, lines)
    failed = [i for i, step in enumerate(steps) if not step.ok]
    return ((not failed), (failed[0] if failed else None)), final


def _vh_modules():
    from virtualhome_eval.simulation.evolving_graph import scripts
    from virtualhome_eval.simulation.evolving_graph.environment import EnvironmentGraph
    from virtualhome_eval.simulation.evolving_graph.execution import ScriptExecutor
    from virtualhome_eval.simulation.evolving_graph.utils import load_name_equivalence
    return scripts, EnvironmentGraph, ScriptExecutor, load_name_equivalence()


def _vh_script(scripts, lines):
    """The package's own line format: `(1.229)` rewritten to `(229)` as `reformat_actions` does."""
    parsed = []
    for i, text in enumerate(lines):
        parts = []
        for part in text.split():
            if "(" in part and ")" in part:
                part = "(" + part.split(".")[-1].strip("()") + ")"
            parts.append(part)
        parsed.append(scripts.parse_script_line(" ".join(parts), i))
    return scripts.Script(parsed)


def vh_run(program: Program, modules=None):
    """((executable, index of the first failing line or None), final graph dict or None) in
    evolving_graph; an exception inside its executor counts as a failure at the line executed."""
    scripts, EnvironmentGraph, ScriptExecutor, equivalence = modules or _vh_modules()
    script = _vh_script(scripts, program.lines)
    executor = ScriptExecutor(EnvironmentGraph(program.graph), equivalence)
    try:
        ok, final, _ = executor.execute(script, w_graph_list=False)
    except Exception:  # noqa: BLE001 - the reference executor asserts/crashes on some inputs
        ok = False
    if ok:
        return (True, None), final.to_dict()
    modules = (scripts, EnvironmentGraph, ScriptExecutor, equivalence)
    return (False, _vh_first_failure(script, program, modules)), None


def _vh_first_failure(script, program, modules):
    scripts, EnvironmentGraph, ScriptExecutor, equivalence = modules
    for n in range(1, len(script) + 1):
        executor = ScriptExecutor(EnvironmentGraph(program.graph), equivalence)
        try:
            ok, _, _ = executor.execute(scripts.Script(script[:n]), w_graph_list=False)
        except Exception:  # noqa: BLE001
            ok = False
        if not ok:
            return n - 1
    return None


def _same_graph(theirs: dict, ours: State) -> bool:
    their_edges = {(e["from_id"], e["relation_type"], e["to_id"]) for e in theirs["edges"]}
    their_states = {n["id"]: set(n["states"]) for n in theirs["nodes"]}
    our_states = {n["id"]: set(n["states"]) for n in ours.to_dict()["nodes"]}
    return their_edges == ours.edge_set() and their_states == our_states


def compare(programs: list[Program]) -> list[dict]:
    """Per program: both verdicts, whether they agree (executability and first failing line) and,
    when both executed it, whether the final graphs (edge sets and node states) are the same."""
    modules = _vh_modules()
    rows = []
    for program in programs:
        ours, our_final = ours_run(program)
        theirs, their_final = vh_run(program, modules)
        same = _same_graph(their_final, our_final) if ours[0] and theirs[0] else None
        rows.append({"program": program.name, "ours": list(ours), "evolving_graph": list(theirs),
                     "agree": ours == theirs, "same_final_graph": same})
    return rows
