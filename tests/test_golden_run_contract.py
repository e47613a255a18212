"""`lhref golden run` keeps its contract: every stdin line, whatever it holds, gets exactly one line of strict JSON
in UTF-8 (the expected object, or {"error": ...} outside the domain), and the run goes on.

The regressions are the inputs that once stopped it (fixtures/golden/README.md, "Layout and case format"); the
properties feed it arbitrary bytes, arbitrary JSON and golden inputs with one value replaced by arbitrary JSON, in
every suite. An answer that names an internal error is a bug of the reference, so it fails them too.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from reference import golden
from reference.golden import json_text
from reference.golden.tools import INTERNAL_ERROR, answer_text

ROOT = Path(__file__).resolve().parents[1]
SUITES = golden.all_suites()
# suites that replay a whole run answer in seconds, not milliseconds: fewer examples
SLOW = {"astar.search", "tta.episode", "dahlia.episode", "sandbox.verdict"} | {s for s in SUITES if s.startswith("baselines.")}
BIG = "1" + "0" * 400


def golden_input(name: str, needs: str | None = None) -> dict:
    """The smallest in-domain golden input of the suite (holding field ``needs`` and a non-empty transcript)."""
    paths = sorted((golden.DEFAULT_DIR / name).glob("*.json"), key=lambda p: (p.stat().st_size, p.name))
    for path in paths:
        case = json.loads(path.read_text(encoding="utf-8"))
        data = case["input"]
        if golden.is_error(case["expected"]) or (needs and needs not in data) or data.get("llm") == [] \
                or (isinstance(data.get("world"), dict) and data["world"].get("attempts") == {}):
            continue
        return data
    raise LookupError(name)


def strict_answer(name: str, line: bytes) -> object:
    """The one answer line to ``line``, parsed strictly (UTF-8, no NaN); fails on an internal error."""
    out = answer_text(SUITES[name], line, 1)
    assert out.endswith(b"\n") and out.count(b"\n") == 1
    answer = json_text.loads(out.decode("utf-8", errors="strict"))  # strict: NaN and Infinity refused; any depth
    assert isinstance(answer, dict)
    assert not (golden.is_error(answer) and INTERNAL_ERROR in answer["error"]), answer
    return answer


def _set(data: dict, path: tuple, value: object) -> dict:
    data = copy.deepcopy(data)
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return data


def _first_key(data: dict, table: str) -> str:
    return sorted(data["world"][table])[0]


# --------------------------------------------------------------------------- regressions

def _search_with(path_of, value):
    data = golden_input("astar.search")
    return _set(data, path_of(data), value)


CRASHES = [  # (suite, what it held, the input line): each once ended `golden run` with exit 2
    ("parse.plan", "a lone high surrogate", b'{"text": "\\ud800 DONE"}'),
    ("parse.plan", "a lone low surrogate (once written as a raw 0x80 byte)", b'{"text": "\\udc80"}'),
    ("parse.report", "a 400-digit integer inside a location",
     json.dumps({"text": '{"success": false, "residuals": [{"object": "a", "location": [%s, 0, 0], '
                         '"action": "put", "target": "b"}]}' % BIG}).encode()),
    ("astar.search", "config.costs.top_k: 0",
     json.dumps(_set(golden_input("astar.search"), ("config", "costs", "top_k"), 0)).encode()),
    ("astar.search", "config.costs.alpha: 2",
     json.dumps(_set(golden_input("astar.search"), ("config", "costs", "alpha"), 2)).encode()),
    ("astar.search", "a non-text observation",
     json.dumps(_search_with(lambda d: ("world", "observations", "0"), 5)).encode()),
    ("astar.search", 'done: {"error"} in the start state',
     json.dumps(_search_with(lambda d: ("world", "done", _first_key(d, "done")), {"error": "unreadable"})).encode()),
    ("astar.search", "done: a string", json.dumps(_search_with(lambda d: ("world", "done", _first_key(d, "done")),
                                                               "yes")).encode()),
    ("astar.search", "an expert segment missing its last observation",
     json.dumps(_search_with(lambda d: ("expert", 0, "observations"), [])).encode()),
    ("astar.search", "subtask: 5", json.dumps(_search_with(lambda d: ("subtask",), 5)).encode()),
    ("astar.search", "an attempt whose ok is 1",
     json.dumps(_search_with(lambda d: ("world", "attempts", _first_key(d, "attempts"), "ok"), 1)).encode()),
    ("dahlia.prompt", 'dsc: ["a"]', json.dumps(_set(golden_input("dahlia.prompt", "dsc"), ("dsc",), ["a"])).encode()),
    ("dahlia.prompt", "execution: 5",
     json.dumps(_set(golden_input("dahlia.prompt", "execution"), ("execution",), 5)).encode()),
    ("dahlia.prompt", "cot: 1", json.dumps(_set(golden_input("dahlia.prompt", "cot"), ("cot",), 1)).encode()),
    ("dahlia.prompt", 'objects: "a"',
     json.dumps(_set(golden_input("dahlia.prompt", "objects"), ("objects",), "a")).encode()),
    ("costs.norm", "an unknown field", b'{"x": 1, "y": 2}'),
]


@pytest.mark.parametrize("name, what, line", CRASHES, ids=[f"{n}: {w}" for n, w, _ in CRASHES])
def test_an_input_that_once_stopped_golden_run_is_answered(name, what, line):
    answer = strict_answer(name, line)
    expected_result = name == "parse.report"  # a report it cannot print is unreadable, not outside the domain
    assert answer == {"report": None} if expected_result else golden.is_error(answer), (what, answer)


def test_an_unreadable_subtask_fails_its_node_in_an_episode():
    """tta.episode (G2): done {"error"} for the last visited subtask makes that node fail with no try; where the
    new course of the episode asks what the transcript does not hold, the answer is an error, not a node failure."""
    failed = []
    for path in sorted((golden.DEFAULT_DIR / "tta.episode").glob("*.json")):
        case = json.loads(path.read_text(encoding="utf-8"))
        if golden.is_error(case["expected"]):
            continue
        data, subtask = case["input"], case["expected"]["visits"][-1]["subtask"]
        world = data["world"]
        for key in [k for k in world["done"] if k.split("|", 1)[1] == subtask]:
            world["done"][key] = {"error": "the world cannot read it"}
        for state in world["observations"]:  # the verdict reads the goal status of whichever state the run ends in
            world["goal"].setdefault(state, [0, 1])
        answer = strict_answer("tta.episode", json.dumps(data).encode())
        if golden.is_error(answer):
            assert "no answer" in answer["error"] or "replay miss" in answer["error"], answer
            continue
        last = [run for visit, run in zip(answer["visits"], answer["subtasks"]) if visit["subtask"] == subtask][-1]
        assert last["reason"].startswith("invalid subtask") and last["tried"] == 0
        failed.append(path.stem)
    assert failed


def test_golden_run_answers_every_crashing_line_in_one_stream_and_goes_on():
    streams: dict[str, list[bytes]] = {}
    for name, _, line in CRASHES:
        streams.setdefault(name, []).append(line)
    streams["parse.plan"] += [b"\xff\xfe", b'{"text": "Acquire(plate, fridge)"}']  # not UTF-8, then a good line
    for name, lines in streams.items():  # one process per suite, all its lines in one stream
        proc = subprocess.run([sys.executable, "-m", "reference", "golden", "run", name], cwd=ROOT,
                              input=b"\n".join(lines) + b"\n", capture_output=True, timeout=600)
        answers = [json.loads(a) for a in proc.stdout.decode("utf-8", errors="strict").splitlines()]
        assert proc.returncode == 0 and len(answers) == len(lines), proc.stderr
        if name == "parse.plan":
            assert answers[-1] == {"items": ["Acquire(plate, fridge)"], "rejected": []}
            assert all(golden.is_error(a) for a in answers[:-1])


# --------------------------------------------------------------------------- properties

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.integers(min_value=-10 ** 400, max_value=10 ** 400)
    | st.floats(allow_nan=False, allow_infinity=False) | st.text(),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=12)


def _examples(name: str, fast: int) -> settings:
    return settings(max_examples=fast // 3 if name in SLOW else fast, deadline=None,
                    suppress_health_check=list(HealthCheck))


def _paths(value, path=()):
    yield path
    if isinstance(value, dict):
        for key in sorted(value):
            yield from _paths(value[key], path + (key,))
    elif isinstance(value, list):
        for i, item in enumerate(value[:3]):
            yield from _paths(item, path + (i,))


@pytest.mark.parametrize("name", sorted(SUITES))
def test_arbitrary_bytes_get_one_strict_json_line(name):
    @_examples(name, 60)
    @given(st.binary(max_size=200).filter(lambda b: b"\n" not in b))
    def check(raw):
        strict_answer(name, raw)
    check()


@pytest.mark.parametrize("name", sorted(SUITES))
def test_arbitrary_json_gets_one_strict_json_line(name):
    @_examples(name, 60)
    @given(JSON_VALUES)
    def check(value):
        strict_answer(name, json.dumps(value).encode())
    check()


@pytest.mark.parametrize("name", sorted(SUITES))
def test_a_golden_input_with_one_value_replaced_by_arbitrary_json_gets_one_strict_json_line(name):
    base = golden_input(name)
    paths = [p for p in _paths(base) if p][:400]

    @_examples(name, 100)
    @given(st.sampled_from(paths), JSON_VALUES)
    def check(path, value):
        strict_answer(name, json.dumps(_set(base, path, value)).encode())
    check()
