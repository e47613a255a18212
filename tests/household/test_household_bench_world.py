"""`lhref bench world`: its output shape, its gates and the search tries (not its speed: the figures
go to docs/benchmarks.md). Skips cleanly when the interop extra is absent."""

import json
import random

import pytest

pytest.importorskip("virtualhome_eval")
pytest.importorskip("networkx")

from reference.cli import main  # noqa: E402
from worlds.household import State, interop, world_bench  # noqa: E402
from worlds.household.script import parse_line  # noqa: E402
from worlds.household.vocabulary import ACTION_ARITY  # noqa: E402


def test_json_has_the_documented_shape_and_both_gates_hold(capsys):
    assert main(["bench", "world", "--json", "--limit", "3", "--repeat", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"programs", "phases", "composite", "same_verdicts", "same_final_graphs"}
    assert doc["programs"] == 3 and doc["same_verdicts"] is True and doc["same_final_graphs"] is True
    assert set(doc["phases"]) == {"load", "execute", "search"}
    for name in ("load", "execute"):
        assert set(doc["phases"][name]) == {"ours_seconds", "evolving_graph_seconds"}
        assert all(v > 0 for v in doc["phases"][name].values())
    search = doc["phases"]["search"]
    assert set(search) == {"tries", "ours_us_per_try", "evolving_graph_us_per_try"}
    assert search["tries"] % world_bench.TRIES_PER_STATE == 0 and search["tries"] > 0
    assert set(doc["composite"]) == {"ours_seconds", "evolving_graph_seconds"}


def test_text_output_names_every_phase_and_its_target(capsys):
    assert main(["bench", "world", "--limit", "2"]) == 0
    out = capsys.readouterr().out
    for phase in ("load:", "execute:", "search:", "composite:", "target >= 5x", "target >= 25x", "target >= 40x",
                  "load average", "same verdicts: true", "same final graphs: true"):
        assert phase in out


def test_a_final_graph_disagreement_fails_the_command_with_one_line(monkeypatch, capsys):
    monkeypatch.setattr(interop, "_same_graph", lambda theirs, ours: False)
    assert main(["bench", "world", "--json", "--limit", "2"]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["same_final_graphs"] is False
    assert captured.err.count("\n") == 1 and "final graph(s) differ" in captured.err


def test_a_search_verdict_disagreement_fails_the_command(monkeypatch, capsys):
    real = world_bench._our_try
    flipped = {"done": False}

    def try_once_wrong(state, line):
        result = real(state, line)
        if not flipped["done"] and not isinstance(result, world_bench.Failure):
            flipped["done"] = True
            return world_bench.Failure("not-close", "flipped for the test")
        return result

    monkeypatch.setattr(world_bench, "_our_try", try_once_wrong)
    assert main(["bench", "world", "--json", "--limit", "1"]) == 1
    captured = capsys.readouterr()
    assert json.loads(captured.out)["same_verdicts"] is False
    assert captured.err.count("\n") == 1 and "search:" in captured.err


@pytest.mark.parametrize("argv", [["--repeat", "0"], ["--limit", "0"]])
def test_bad_counts_are_one_line_errors(argv, capsys):
    assert main(["bench", "world", *argv]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_search_tries_are_the_own_line_then_two_seeded_draws():
    program = interop.load_programs(1)[0]
    state = State.from_dict(program.graph)
    own = parse_line(program.lines[0])
    mentioned = (own.ids[0],)
    class_of = {node["id"]: node["class_name"] for node in program.graph["nodes"]}
    first = world_bench.search_tries(state, own, random.Random("x"), mentioned, class_of)
    again = world_bench.search_tries(state, own, random.Random("x"), mentioned, class_of)
    assert first == again and len(first) == world_bench.TRIES_PER_STATE and first[0] == own
    pool = set(mentioned) | set(state.targets(state.char, "CLOSE"))
    for line in first[1:]:
        assert len(line.ids) == ACTION_ARITY[line.action] and set(line.ids) <= pool
        assert all(name == class_of[i] for name, i in line.args)
