"""Cross-check against VirtualHome's evolving_graph (virtualhome-eval 0.1.1, the `interop` extra).

Replays every gold program of the package through both executors and compares executability and
the first failing line; prints the agreement rate. Skips cleanly when the package is absent.
"""

import pytest

pytest.importorskip("virtualhome_eval")
pytest.importorskip("networkx")

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from virtualhome_eval.simulation.evolving_graph.environment import EnvironmentState  # noqa: E402

from worlds.household import State, attempt, interop  # noqa: E402
from worlds.household.testing import tiny_scene  # noqa: E402
from worlds.household.vocabulary import ACTION_ARITY  # noqa: E402

# Programs on which the two executors are known to disagree, each explained in
# docs/spec-notes.md ("Household world") ("Interop disagreements"). Empty: full agreement.
EXPLAINED_DISAGREEMENTS = {}


@pytest.fixture(scope="module")
def programs():
    loaded = interop.load_programs()
    assert len(loaded) >= 500
    return loaded


@pytest.fixture(scope="module")
def rows(interop_rows, programs):
    """`interop.compare(programs)`, computed in a job beside the suite (tests/interop_rows_job.py)."""
    assert interop_rows["programs"] == len(programs)
    return interop_rows["rows"]


def test_gold_program_verdicts_agree_with_evolving_graph(rows, capsys):
    disagreements = {r["program"]: r for r in rows if not r["agree"]}
    with capsys.disabled():
        print(f"\ninterop: {len(rows) - len(disagreements)}/{len(rows)} programs agree "
              f"({100.0 * (len(rows) - len(disagreements)) / len(rows):.2f}%)")
    assert set(disagreements) == set(EXPLAINED_DISAGREEMENTS), disagreements
    executable = sum(1 for r in rows if r["ours"][0])
    assert executable < len(rows)  # some gold programs really fail in both


def test_virtualhome_graphs_load_and_save_unchanged(programs):
    for program in programs[::25]:
        assert State.from_dict(program.graph).to_dict() == program.graph


def test_final_graphs_equal_evolving_graph(rows):
    """Same effects, not only the same verdicts: every executable program ends in the same graph."""
    compared = [r for r in rows if r["same_final_graph"] is not None]
    assert len(compared) >= 500
    assert [r["program"] for r in compared if not r["same_final_graph"]] == []


def test_documented_divergence_held_objects_follow_the_character():
    """evolving_graph puts a carried object INSIDE the room the walk started from (it reads the
    room before applying the walk); ours puts it in the room the character arrives in. No gold
    program's verdict or final graph depends on it (docs/spec-notes.md ("Household world"))."""
    from worlds.household.testing import KITCHEN, LIVINGROOM, PLATE
    scripts, EnvironmentGraph, ScriptExecutor, equivalence = interop._vh_modules()
    lines = ["[Walk] <fridge> (10)", "[Open] <fridge> (10)", "[Grab] <plate> (100)", "[Walk] <sofa> (13)"]
    ok, theirs, _ = ScriptExecutor(EnvironmentGraph(tiny_scene()), equivalence).execute(
        interop._vh_script(scripts, lines), w_graph_list=False)
    assert ok
    their_rooms = {e["to_id"] for e in theirs.to_dict()["edges"] if e["from_id"] == PLATE and e["relation_type"] == "INSIDE"}
    state = State.from_dict(tiny_scene())
    for line in lines:
        _, state, _ = attempt(state, line)
    assert their_rooms == {KITCHEN} and state.targets(PLATE, "INSIDE") == (LIVINGROOM,)


MOVING = ["Walk", "Grab", "Open", "PutIn", "PutBack", "Find", "Close", "SwitchOn", "Sit", "StandUp"]
STEPS = st.lists(st.tuples(st.sampled_from(MOVING + sorted(ACTION_ARITY)), st.integers(0, 2),
                           st.integers(0, 10**6), st.integers(0, 10**6)), max_size=30)


def _pick(state, where, number):
    """An argument node: one the character is close to or holds / one in its room / any."""
    ids = sorted(state.graph.nodes)
    room = state.room_of(state.char)
    pools = [sorted(set(state.targets(state.char, "CLOSE")) | set(state.held())),
             sorted(state.sources(room, "INSIDE")) if room is not None else ids, ids]
    pool = pools[where] or ids
    return pool[number % len(pool)]


def _unsupported(state, obj):
    return not any(not state.node(t).is_room for r in ("ON", "INSIDE") for t in state.targets(obj, r))


def _vh_step(executor, theirs, line, scripts):
    try:
        return next(executor.call_action_method(interop._vh_script(scripts, [line]), theirs, executor.info, 0), None)
    except Exception:  # noqa: BLE001 - the reference executor crashes on some inputs
        return None


def test_random_sequences_step_like_evolving_graph(programs):
    """Differential test: random action sequences give the same verdict and the same graph after
    every step. Excluded by construction: walking while holding something (H1) and grabbing an
    object with no ON/INSIDE support (H3's residual); see docs/spec-notes.md ("Household world")."""
    scripts, EnvironmentGraph, ScriptExecutor, equivalence = interop._vh_modules()
    scenes = [tiny_scene(), programs[0].graph]

    @settings(max_examples=40)
    @given(st.integers(0, len(scenes) - 1), STEPS)
    def run(scene, steps):
        executor = ScriptExecutor(EnvironmentGraph(scenes[scene]), equivalence)
        theirs = EnvironmentState(executor.graph, equivalence, instance_selection=True)
        ours = State.from_dict(scenes[scene])
        for action, where, first, second in steps:
            if ours.held() and action in ("Walk", "Run", "Find"):
                continue
            args = [_pick(ours, where, n) for n in (first, second)[:ACTION_ARITY[action]]]
            if action == "Grab" and _unsupported(ours, args[0]):
                continue
            line = f"[{action}]" + "".join(f" <{ours.node(a).class_name}> ({a})" for a in args)
            following = _vh_step(executor, theirs, line, scripts)
            ok, ours, reason = attempt(ours, line)
            assert ok == (following is not None), (line, reason)
            if ok:
                theirs = following
                saved = theirs.to_dict()
                assert {(e["from_id"], e["relation_type"], e["to_id"]) for e in saved["edges"]} == ours.edge_set(), line
                assert {n["id"]: set(n["states"]) for n in saved["nodes"]} == \
                       {n["id"]: set(n["states"]) for n in ours.to_dict()["nodes"]}, line

    run()
