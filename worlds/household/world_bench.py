"""Timing our world against evolving_graph in the three phases search spends time in.

Both sides do the same work on the same virtualhome-eval programs (`interop.load_programs`):

- load: the parsed graph to a state (ours `State.from_dict`; theirs `EnvironmentGraph` +
  `EnvironmentState`);
- execute: each program replayed to its verdict on a freshly built state (building not timed);
- search: from every state along a program's gold trajectory, three tries: the program's own next
  line and two lines drawn by a fixed seed (`search_tries`); each try yields a successor and
  leaves the state it started from usable, which is what a search does;
- composite: load + execute in one timed span (the figure of the older single-number benchmark).

Timing is process CPU time (`time.process_time`) around each program's work, summed. The sides
take turns block by block (`BLOCK` programs, the side that goes first alternating), every phase
is repeated N times and a side's figure is its best total. The cyclic garbage collector is paused
(after a full collection) for the whole phase, for both sides. Results are dropped after each
timer stops, so neither side pays for freeing.

Like `interop`, this module touches virtualhome-eval only inside functions.
"""

from __future__ import annotations

import gc
import random
import time
from dataclasses import dataclass, field

from . import interop
from .errors import Failure, ScriptError
from .execute import apply, run_lines
from .scene import State
from .script import ScriptLine, parse_line
from .vocabulary import ACTION_ARITY

SEARCH_SEED = "bench-world-search"
TRIES_PER_STATE = 3
BLOCK = 32  # programs timed in a row per side (see `_blocks`)
_ACTIONS = tuple(sorted(ACTION_ARITY))


# One search try on our side is `execute.apply(state, line)` itself: the successor State or a
# Failure. (Theirs needs a wrapper, `_Theirs.step`: a generator to advance and exceptions to catch.)
_our_try = apply


@dataclass
class PhaseTimes:
    """Per-repeat totals of each side (seconds of CPU time); the figure is the minimum."""

    ours: list = field(default_factory=list)
    theirs: list = field(default_factory=list)

    def start_repeat(self) -> None:
        self.ours.append(0.0)
        self.theirs.append(0.0)

    @property
    def best(self) -> tuple[float, float]:
        return min(self.ours), min(self.theirs)


@dataclass
class Result:
    programs: int
    load: PhaseTimes
    execute: PhaseTimes
    search: PhaseTimes
    composite: PhaseTimes
    tries: int = 0
    verdicts_compared: int = 0
    verdict_disagreements: list = field(default_factory=list)   # (program, what) pairs
    finals_compared: int = 0
    final_disagreements: list = field(default_factory=list)     # program names

    @property
    def same_verdicts(self) -> bool:
        return not self.verdict_disagreements

    @property
    def same_final_graphs(self) -> bool:
        return not self.final_disagreements


def _paused_gc(phase):
    """Run `phase()` with the cyclic collector paused after a full collection."""
    gc.collect()
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return phase()
    finally:
        if was_enabled:
            gc.enable()


def _clock():
    return time.process_time()


class _Theirs:
    """evolving_graph's side: the modules, the name equivalence, the parsed scripts."""

    def __init__(self):
        self.scripts, self.EnvironmentGraph, self.ScriptExecutor, self.equivalence = interop._vh_modules()
        from virtualhome_eval.simulation.evolving_graph.environment import EnvironmentState
        self.EnvironmentState = EnvironmentState

    def script(self, lines):
        return interop._vh_script(self.scripts, lines)

    def load(self, graph):
        return self.EnvironmentState(self.EnvironmentGraph(graph), self.equivalence, instance_selection=True)

    def executor(self, graph):
        return self.ScriptExecutor(self.EnvironmentGraph(graph), self.equivalence)

    def execute(self, executor, script):
        """(executable, index of the first failing line or None), final state or None."""
        try:
            ok, final, _ = executor.execute(script, w_graph_list=False)
        except Exception:  # noqa: BLE001 - the reference executor asserts/crashes on some inputs
            return False, None
        return bool(ok), final

    def step(self, state, one_line_script, info):
        """The successor of one try, or None when it fails (an exception is a failure)."""
        try:
            return next(self.ScriptExecutor.call_action_method(one_line_script, state, info, 0), None)
        except Exception:  # noqa: BLE001
            return None


def _our_lines(program) -> list | None:
    try:
        return [parse_line(text, i + 1) for i, text in enumerate(program.lines)]
    except ScriptError:
        return None


def _first_unparsed(program) -> int:
    """Index of the first line we cannot parse (the program's verdict: it fails there)."""
    for i, text in enumerate(program.lines):
        try:
            parse_line(text, i + 1)
        except ScriptError:
            return i
    raise ValueError("every line parses")


def _ours_verdict(steps) -> tuple:
    failed = [i for i, step in enumerate(steps) if not step.ok]
    return (not failed, failed[0] if failed else None)


def _their_first_failure(theirs: _Theirs, program, script) -> int | None:
    return interop._vh_first_failure(script, program, (theirs.scripts, theirs.EnvironmentGraph,
                                                       theirs.ScriptExecutor, theirs.equivalence))


def _same_final(their_final, our_final: State) -> bool:
    return interop._same_graph(their_final.to_dict(), our_final)


def search_tries(state: State, own: ScriptLine, rng: random.Random, mentioned: tuple,
                 class_of: dict) -> list[ScriptLine]:
    """The three tries from one gold-trajectory state: the program's own next line, then two
    lines drawn by `rng`: an action uniformly from the 42, each argument uniformly from the nodes
    the program mentions and the nodes the character is close to (what a planner would propose).
    Class names come from `class_of` (id -> class_name, read from the document) so that drawing
    the tries warms none of our graph's lazily made node objects."""
    pool = sorted(set(mentioned) | set(state.targets(state.char, "CLOSE")))
    tries = [own]
    for _ in range(TRIES_PER_STATE - 1):
        action = rng.choice(_ACTIONS)
        ids = [rng.choice(pool) for _ in range(ACTION_ARITY[action])]
        tries.append(ScriptLine(action, tuple((class_of[i], i) for i in ids)))
    return tries


def run(programs, repeat: int = 1, phases=("load", "execute", "search", "composite")) -> Result:
    """Time every phase `repeat` times on `programs`; verdicts and final graphs are compared on the
    first repeat of the execute phase and on every try of the search phase."""
    theirs = _Theirs()
    repeat = max(1, repeat)
    result = Result(len(programs), PhaseTimes(), PhaseTimes(), PhaseTimes(), PhaseTimes())
    our_lines = [_our_lines(p) for p in programs]
    their_scripts = [theirs.script(p.lines) for p in programs]
    if "load" in phases:
        _paused_gc(lambda: _load_phase(programs, theirs, repeat, result.load))
    if "execute" in phases:
        _paused_gc(lambda: _execute_phase(programs, our_lines, their_scripts, theirs, repeat, result))
    if "search" in phases:
        _paused_gc(lambda: _search_phase(programs, our_lines, theirs, repeat, result))
    if "composite" in phases:
        _paused_gc(lambda: _composite_phase(programs, our_lines, their_scripts, theirs, repeat, result.composite))
    return result


def _blocks(count: int):
    """The programs in blocks of `BLOCK`: each side runs a whole block in a row (as a search runs
    many tries in a row), the sides take turns block by block, and the side that goes first
    alternates between blocks and repeats. Interleaving program by program instead let each side
    run on caches the other had just filled with its own data, which costs the lighter side most."""
    for number, start in enumerate(range(0, count, BLOCK)):
        yield number, range(start, min(count, start + BLOCK))


def _order(block_number: int, r: int) -> tuple:
    """True for our side: the order in which the sides time this block in this repeat."""
    ours_first = (block_number + r) % 2 == 0
    return (ours_first, not ours_first)


def _load_phase(programs, theirs: _Theirs, repeat: int, times: PhaseTimes) -> None:
    for _ in range(repeat):
        times.start_repeat()
    for number, block in _blocks(len(programs)):
        for r in range(repeat):
            for ours_side in _order(number, r):
                build = State.from_dict if ours_side else theirs.load
                total = 0.0
                for i in block:
                    graph = programs[i].graph
                    start = _clock()
                    built = build(graph)
                    total += _clock() - start
                    del built
                (times.ours if ours_side else times.theirs)[r] += total


def _execute_phase(programs, our_lines, their_scripts, theirs: _Theirs, repeat: int, result: Result) -> None:
    times = result.execute
    for _ in range(repeat):
        times.start_repeat()
    for number, block in _blocks(len(programs)):
        ours_first_run, theirs_first_run = {}, {}
        for r in range(repeat):
            for ours_side in _order(number, r):
                total = 0.0
                for i in block:
                    graph = programs[i].graph
                    if ours_side:
                        state = State.from_dict(graph)
                        start = _clock()
                        steps, final = run_lines(state, our_lines[i] or [])
                        total += _clock() - start
                        if r == 0:
                            ours_first_run[i] = (_ours_verdict(steps) if our_lines[i] is not None
                                                 else (False, _first_unparsed(programs[i])), final)
                    else:
                        executor = theirs.executor(graph)
                        start = _clock()
                        ran = theirs.execute(executor, their_scripts[i])
                        total += _clock() - start
                        if r == 0:
                            theirs_first_run[i] = ran
                (times.ours if ours_side else times.theirs)[r] += total
        for i in block:
            program = programs[i]
            our_verdict, our_final = ours_first_run[i]
            their_ok, their_final = theirs_first_run[i]
            their_verdict = (True, None) if their_ok else (False, _their_first_failure(theirs, program, their_scripts[i]))
            result.verdicts_compared += 1
            if their_verdict != our_verdict:
                result.verdict_disagreements.append(
                    (program.name, f"execute: ours {our_verdict}, evolving_graph {their_verdict}"))
            elif their_ok:
                result.finals_compared += 1
                if not _same_final(their_final, our_final):
                    result.final_disagreements.append(program.name)


def _trajectories(program, lines, theirs: _Theirs):
    """The gold trajectory on both sides: the states before each line that is attempted (up to
    and including the first failing one), ours and theirs, or None where ours cannot parse."""
    ours = [State.from_dict(program.graph)]
    executor = theirs.executor(program.graph)
    state = theirs.EnvironmentState(executor.graph, theirs.equivalence, instance_selection=True)
    their_states = [state]
    for i, line in enumerate(lines[:-1]):
        following = apply(ours[-1], line)
        if isinstance(following, Failure):  # the trajectory ends at this line
            break
        state = theirs.step(state, theirs.script([program.lines[i]]), executor.info)
        if state is None:
            break
        ours.append(following)
        their_states.append(state)
    return ours, their_states, executor.info


def _prepared_tries(program, lines, theirs: _Theirs):
    """Both sides' tries of one program on freshly built trajectories: [(our state, line)],
    [(their state, one-line script)], their executor info."""
    our_states, their_states, info = _trajectories(program, lines, theirs)
    rng = random.Random(f"{SEARCH_SEED}:{program.name}")
    mentioned = tuple(sorted({i for line in lines for i in line.ids}))
    class_of = {node["id"]: node["class_name"] for node in program.graph["nodes"]}
    ours_tries, their_tries = [], []
    for position, state in enumerate(our_states):
        for line in search_tries(state, lines[position], rng, mentioned, class_of):
            ours_tries.append((state, line))
            their_tries.append((their_states[position], theirs.script([str(line)])))
    return ours_tries, their_tries, info


def _search_phase(programs, our_lines, theirs: _Theirs, repeat: int, result: Result) -> None:
    """Every repeat starts from freshly built trajectories (not timed), so our graph's lazily
    filled caches are as cold in every repeat as in the first: best of N removes noise, not work."""
    times = result.search
    for _ in range(repeat):
        times.start_repeat()
    for number, block in _blocks(len(programs)):
        verdicts = {}
        for r in range(repeat):
            prepared = {i: _prepared_tries(programs[i], our_lines[i], theirs) for i in block if our_lines[i]}
            for ours_side in _order(number, r):
                total = 0.0
                for i, (ours_tries, their_tries, info) in prepared.items():
                    # Successors are kept until the timer stops (a search keeps them too).
                    if ours_side:
                        start = _clock()
                        successors = [_our_try(s, line) for s, line in ours_tries]
                        total += _clock() - start
                        ok = [not isinstance(s, Failure) for s in successors]
                    else:
                        start = _clock()
                        successors = [theirs.step(s, script, info) for s, script in their_tries]
                        total += _clock() - start
                        ok = [s is not None for s in successors]
                    del successors
                    if r == 0:
                        verdicts.setdefault(i, {})[ours_side] = (ok, ours_tries)
                (times.ours if ours_side else times.theirs)[r] += total
            del prepared
        for i, sides in verdicts.items():
            our_ok, ours_tries = sides[True]
            their_ok, _ = sides[False]
            result.tries += len(our_ok)
            for (_, line), ours_verdict, theirs_verdict in zip(ours_tries, our_ok, their_ok):
                if ours_verdict != theirs_verdict:
                    result.verdict_disagreements.append(
                        (programs[i].name, f"search: {line}: ours {ours_verdict}, evolving_graph {theirs_verdict}"))


def _composite_phase(programs, our_lines, their_scripts, theirs: _Theirs, repeat: int, times: PhaseTimes) -> None:
    for _ in range(repeat):
        times.start_repeat()
    for number, block in _blocks(len(programs)):
        for r in range(repeat):
            for ours_side in _order(number, r):
                total = 0.0
                for i in block:
                    graph = programs[i].graph
                    start = _clock()
                    if ours_side:
                        done = run_lines(State.from_dict(graph), our_lines[i] or [])
                    else:
                        done = theirs.execute(theirs.executor(graph), their_scripts[i])
                    total += _clock() - start
                    del done
                (times.ours if ours_side else times.theirs)[r] += total
