"""The process sandbox's guarantees (docs/sandbox.md, "Guarantees"): one test per class of failure it must stop.

Each class is tried with plans written for this file; budgets are made small where
that keeps a test fast, and the defaults are checked where a default is promised.
"""

import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from reference.sandbox import STATUSES, Budgets, SandboxResult, run_plan
from reference.sandbox.host import CallBudgetExceeded
from reference.sandbox.llm_meter import PlanLLMMeter

ROOT = Path(__file__).resolve().parent.parent


class APIError(ValueError):
    pass


class Desk:
    """A small world with plain data in and out; every move is recorded."""

    def __init__(self):
        self.where = {"cup": [0.1, 0.2], "pen": [0.3, 0.4]}
        self.moves = []

    def names(self):
        return sorted(self.where)

    def move(self, thing, to):
        if thing not in self.where:
            raise APIError(f"no {thing!r} on the desk")
        self.where[thing] = list(to) if isinstance(to, (list, tuple)) else list(self.where[to])
        self.moves.append(thing)

    def callables(self):
        return {"names": self.names, "move": self.move}


def run(code, budgets=Budgets(), isolation="process", extra=None):
    desk = Desk()
    callables = {**desk.callables(), **(extra or {})}
    start = time.monotonic()
    result = run_plan(code, callables, {"move"}, budgets, (APIError,), isolation=isolation)
    assert isinstance(result, SandboxResult) and result.status in STATUSES
    assert "\n" not in result.reason and len(result.reason) <= 300
    json.dumps(result.as_dict(), allow_nan=False)  # always strict JSON
    return result, desk, time.monotonic() - start


def lhref(*args, env=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})}, timeout=120)


def test_the_plan_runs_in_a_child_process_by_default():
    result, desk, _ = run("move('cup', [0.5, 0.5])")
    assert result.status == "ok" and result.isolation == "process" and desk.moves == ["cup"]


# --------------------------------------------------------------------------- 1. exceptions become results


@pytest.mark.parametrize("code, status, kind", [
    ("n = len(range(-7, 10**25, 3))", "budget_exceeded", "SizeLimitExceeded"),
    ("d = {'a': 1}\ndef grow(k):\n    d[k + 'x'] = 0\n    return 0\nbest = max(d, key=grow)", "error", "RuntimeError"),
    ("def down(n):\n    if n == 0:\n        return 0\n    return " + "-" * 88 + "down(n - 1)\ndown(39)", "budget_exceeded",
     "RecursionBudgetExceeded"),
    ("loop = ['cup']\nloop.append(loop)\nmove('cup', loop)", "error", "ValueError"),
    ("y = " + "-" * 9000 + "2", "rejected", "PlanRejected"),
    ("y = " + "(" * 300 + "2" + ")" * 300, "rejected", "PlanRejected"),
    ("key = 'k' * 99000\ntable = {}\nv = table[key]", "error", "KeyError"),
])
def test_every_python_exception_becomes_a_result(code, status, kind):
    result, _, _ = run(code)
    assert (result.status, result.error["type"]) == (status, kind), result.reason
    assert len(result.error["message"]) <= 500


# --------------------------------------------------------------------------- 2. one slow operation is killed


def test_a_single_endless_builtin_operation_is_killed_at_the_wall_clock_limit():
    code = "t = ('a', 'b')\nfor i in range(90):\n    t = (t, t)\nlookup = {t: 1}\n"  # hashing 2**90 leaves
    result, _, elapsed = run(code, Budgets(seconds=1.0))
    assert result.status == "budget_exceeded" and result.error["type"] == "TimeBudgetExceeded"
    assert elapsed < 4.0


def test_a_slow_provided_callable_stops_the_plan_at_the_deadline():
    def slow_lookup(x):
        time.sleep(0.25)
        return x
    code = "for i in range(1000):\n    slow_lookup(i)\n"
    result, _, elapsed = run(code, Budgets(seconds=1.0), extra={"slow_lookup": slow_lookup})
    assert result.status == "budget_exceeded" and result.error["type"] == "TimeBudgetExceeded"
    assert elapsed < 3.0


def test_the_default_wall_clock_limit_is_ten_seconds():
    assert Budgets().seconds == 10.0 and Budgets().cpu_seconds == 10


def test_the_cpu_limit_ends_a_busy_plan():
    result, _, elapsed = run("while True:\n    pass\n", Budgets(steps=10**12, cpu_seconds=1, seconds=60))
    assert result.status == "budget_exceeded" and result.error["type"] == "CpuBudgetExceeded", result.reason
    assert elapsed < 30


# --------------------------------------------------------------------------- 3. memory is capped in bytes


@pytest.mark.parametrize("code", [
    "s = 'm' * 99000\nrows = [s + str(i) for i in range(90000)]",
    "row = list(range(99000))\nrows = []\nfor i in range(99000):\n    rows.append(row[:])",
])
def test_memory_is_capped_in_bytes_not_items(code):
    result, _, elapsed = run(code, Budgets(memory_bytes=256 << 20, steps=10**8, seconds=30))
    assert result.status == "budget_exceeded" and result.error["type"] == "MemoryBudgetExceeded", result.reason
    assert elapsed < 25


def test_the_default_address_space_limit_is_one_gibibyte():
    assert Budgets().memory_bytes == 1 << 30


# --------------------------------------------------------------------------- 4. budget errors cannot be caught


@pytest.mark.parametrize("code, kind", [
    ("n = 0\nwhile True:\n    try:\n        n += 1\n    finally:\n        continue\n", "StepBudgetExceeded"),
    ("def spin():\n    try:\n        while True:\n            pass\n    finally:\n        return 7\nx = spin()\n",
     "StepBudgetExceeded"),
    ("def big():\n    try:\n        s = 'z' * 10**7\n    except:\n        return 1\n    finally:\n        return 2\nbig()\n",
     "SizeLimitExceeded"),
    ("for i in range(500):\n    try:\n        move('pen', [0.1, 0.1])\n    except Exception:\n        pass\n    finally:\n"
     "        continue\n", "ActionBudgetExceeded"),
    ("for i in range(100):\n    try:\n        print('w' * 900)\n    finally:\n        continue\n", "SizeLimitExceeded"),
])
def test_a_budget_error_ends_the_plan_whatever_it_catches(code, kind):
    result, _, _ = run(code + "print('resumed')\n")
    assert result.status == "budget_exceeded" and result.error["type"] == kind
    assert "resumed" not in result.printed


# --------------------------------------------------------------------------- 5. nothing reaches the host's streams


def test_print_as_a_value_and_huge_failing_arguments_never_reach_the_host(tmp_path):
    plan = tmp_path / "noisy.py"
    plan.write_text("show = print\nfor i in range(2000):\n    show(i)\norder = sorted(['b'], key=print)\n"
                    "huge = 'q' * 99000\nfor i in range(3):\n"
                    "    try:\n        put_first_on_second(huge, huge)\n    except Exception:\n        pass\n"
                    "for i in range(20000):\n    max([i], key=print)\n", encoding="utf-8")
    proc = lhref("sandbox", "run", str(plan), "--task", "A", "--json")
    assert proc.returncode == 0 and proc.stderr == ""
    lines = proc.stdout.splitlines()
    assert len(lines) == 1 and len(proc.stdout) < 60_000
    data = json.loads(lines[0], parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "SizeLimitExceeded"
    assert len(data["printed"]) <= Budgets().printed and data["printed"].startswith("0\n1\n")
    assert all(isinstance(a["args"], str) and "not logged" in a["args"] for a in data["actions"])


# --------------------------------------------------------------------------- 6. provided names cannot be rebound


@pytest.mark.parametrize("code", [
    "move = 1",
    "move += 1",
    "a, move = 1, 2",
    "for move in range(2):\n    pass",
    "try:\n    pass\nexcept Exception as move:\n    pass",
    "def f(move):\n    return move",
    "def f(x, names=1):\n    return x",
    "g = lambda move: 1",
    "def move(a, b):\n    return a",
    "def f():\n    global move\n    move = 1",
    "def f():\n    x = 1\n    def g():\n        nonlocal x\n    return g",
    "xs = [move for move in range(3)]",
    "xs = {names: 1 for names in range(3)}",
    "if (names := 3):\n    pass",
    "with open('f') as move:\n    pass",
    "import math as names",
])
def test_no_binding_form_can_rebind_a_provided_name(code):
    result, desk, _ = run(code)
    assert result.status == "rejected" and result.error["type"] == "PlanRejected" and desk.moves == []


# --------------------------------------------------------------------------- 7. determinism


DETERMINISM_PLAN = ("seen = set()\nfor n in ['pen', 'cup', 'ink', 'map', 'bag', 'key', 'box']:\n    seen.add(n + 's')\n"
                    "for n in seen:\n    print(n)\ndef helper(x):\n    return x\n"
                    "print(f'{helper} {move} {names} {math} {print} {len} {seen} {set} {(lambda: 1)}')\n"
                    "print(str('a b'.split), str({'k': helper}), {1, 2} == {2, 1}, sorted(seen - {'pens'}))\n"
                    "for n in set(names()):\n    move(n, [0.5, 0.5])\n")


@pytest.mark.parametrize("isolation", ["process", "in-process"])
def test_same_plan_same_result_under_any_hash_seed_and_no_addresses(isolation):
    script = ("import json, sys; sys.path.insert(0, 'tests'); from test_sandbox_guarantees import run, DETERMINISM_PLAN;"
              f" r, desk, _ = run(DETERMINISM_PLAN, isolation={isolation!r});"
              " print(json.dumps([r.as_dict(), desk.moves], sort_keys=True))")
    outputs = {subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True, cwd=ROOT,
                              env={**os.environ, "PYTHONHASHSEED": seed}).stdout for seed in ("0", "1", "4242")}
    assert len(outputs) == 1
    result, moves = json.loads(outputs.pop())
    assert result["status"] == "ok" and "0x" not in result["printed"]
    assert result["printed"].split("\n")[:7] == ["pens", "cups", "inks", "maps", "bags", "keys", "boxs"]
    assert "<function helper> <function move> <function names> <module 'math'> <built-in function print>" in \
        result["printed"]
    assert moves == ["cup", "pen"]


# --------------------------------------------------------------------------- 8. the world stays valid


def _tabletop():
    from reference.harness.tabletop import plan_interface, tabletop_env
    env = tabletop_env("A", 3)
    return env, plan_interface(env.api)


BAD_POSES = [
    "[[0.5, 0.1, 0.0], [1e200, -1e200, 1e200, 1e200]]",
    "[[0.5, 0.1, 0.0], [1e308, 1e308, 0.0, 0.0]]",
    "[2**4000, 0]",
    "[0.5, -(2**1100)]",
    "[float('nan'), 0.1]",
    "[0.5, float('inf')]",
    "[[0.5, 0.1, 0.0], [0.0, 0.0, 0.0, 0.0]]",
    "[[0.5, 0.1, 0.0], [0.0, 0.0, 1e-320, 0.0]]",
    "[[0.5, 0.1, float('-inf')], [0.0, 0.0, 0.0, 1.0]]",
    "[0.5, 0.1, 0.0, 0.0, 0.0]",
    "[True, 0.1]",
]


@pytest.mark.parametrize("pose", BAD_POSES)
def test_a_bad_pose_is_a_typed_error_that_changes_nothing(pose):
    env, interface = _tabletop()
    before = env.state_hash()
    block = next(n for n in env.api.get_obj_names() if "block" in n)
    code = f"put_first_on_second({block!r}, {pose})\n"
    result = run_plan(code, interface.callables, set(interface.action_names), error_types=interface.error_types)
    assert result.status == "error" and result.error["type"] == "TabletopError", result.reason
    assert env.state_hash() == before
    positions = [v for o in env.state()["objects"] for v in o["pos"]]
    assert all(math.isfinite(v) for v in positions)


def test_is_target_occupied_and_free_pos_refuse_bad_numbers_and_huge_lists():
    env, interface = _tabletop()
    for code in ("is_target_occupied([float('nan'), 0.0])",
                 "get_random_free_pos(targ=[[0.5, 0.0]] * 5000)",
                 "get_random_free_pos(search_area=[0.3, -0.4, 0.6, float('inf')])",
                 "get_obj_pos(['x'] * 10000)"):
        result = run_plan(code, interface.callables, set(interface.action_names), error_types=interface.error_types)
        assert result.status == "error" and result.error["type"] == "TabletopError", (code, result.reason)


def test_a_plan_killed_mid_way_leaves_the_world_as_after_its_last_completed_action():
    env, interface = _tabletop()
    blocks = [n for n in env.api.get_obj_names() if "block" in n][:2]
    moves = "".join(f"put_first_on_second({b!r}, [0.6, {0.1 * i - 0.2:.2f}])\n" for i, b in enumerate(blocks))
    hang = "t = (1, 2)\nfor i in range(90):\n    t = (t, t)\nx = {t: 0}\n"
    result = run_plan(moves + hang, interface.callables, set(interface.action_names), Budgets(seconds=1.0),
                      interface.error_types)
    assert result.status == "budget_exceeded" and result.error["type"] == "TimeBudgetExceeded"
    assert [a["ok"] for a in result.actions] == [True, True]
    replay, replay_interface = _tabletop()
    done = run_plan(moves, replay_interface.callables, set(replay_interface.action_names),
                    error_types=replay_interface.error_types)
    assert done.status == "ok" and env.state_hash() == replay.state_hash() != replay.initial_state() and \
        env.state() == replay.state()


def test_the_cli_output_is_strict_json_for_a_world_breaking_plan(tmp_path):
    plan = tmp_path / "nan.py"
    plan.write_text("put_first_on_second('small red block with obj_id 3', [[0.5, 0, 0], [1e200, -1e200, 1e200, "
                    "1e200]])\n", encoding="utf-8")
    proc = lhref("sandbox", "run", str(plan), "--task", "A", "--seed", "2", "--json")
    assert proc.returncode == 0
    data = json.loads(proc.stdout, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    assert data["status"] == "error" and data["error"]["type"] == "TabletopError"
    assert all(math.isfinite(v) for pos in data["objects"].values() for v in pos)


# --------------------------------------------------------------------------- 9. LLM-backed calls have a budget


class CountingLLM:
    def __init__(self):
        self.requests = []

    def complete(self, request):
        from reference.llm import LLMResponse
        self.requests.append(request)
        return LLMResponse(("['cup']",))


def _lmp_plan_run(budgets, loop="for i in range(100000):\n    try:\n        parse_obj_name('the cup', 'cup, pen')\n"
                                  "    except Exception:\n        pass\n"):
    from reference import dahlia
    llm = CountingLLM()
    meter = PlanLLMMeter(llm)
    lmps = dahlia.LMPs(meter, dahlia.PlanInterface({}, frozenset()), 0)
    result = run_plan(loop, lmps.callables(), set(), budgets, (dahlia.LMPError,), llm_meter=meter)
    return result, llm


def test_lmp_calls_stop_at_the_request_budget_which_the_plan_cannot_catch():
    result, llm = _lmp_plan_run(Budgets(llm_calls=7))
    assert result.status == "budget_exceeded" and result.error["type"] == "LLMBudgetExceeded"
    assert len(llm.requests) == 7


def test_lmp_calls_stop_at_the_prompt_character_budget():
    result, llm = _lmp_plan_run(Budgets(llm_prompt_chars=3_000))
    assert result.status == "budget_exceeded" and result.error["type"] == "LLMBudgetExceeded"
    sizes = [sum(len(m.content) for m in r.messages) for r in llm.requests]
    assert sum(sizes) <= 3_000 < sum(sizes) + sizes[0]


def test_the_meter_counts_only_inside_a_plan():
    llm = CountingLLM()
    meter = PlanLLMMeter(llm)
    result = run_plan("x = 1", {}, set(), Budgets(llm_calls=1), llm_meter=meter)
    assert result.status == "ok" and meter.limits is None
    for _ in range(3):  # the planner and reporter calls of the loop are not the plan's
        meter.complete(CountingLLMRequest())
    assert len(llm.requests) == 3


def CountingLLMRequest():
    from reference.llm import LLMRequest, Message
    return LLMRequest((Message("user", "hello"),), "test")


def test_a_callable_raising_a_call_budget_error_ends_the_plan():
    def spend(x):
        raise CallBudgetExceeded("LLMBudgetExceeded", "spent")
    result, _, _ = run("try:\n    spend(1)\nexcept Exception:\n    pass\nprint('resumed')", extra={"spend": spend})
    assert result.status == "budget_exceeded" and result.printed == ""


def test_dahlia_runs_its_plans_with_the_llm_budget():
    from reference.dahlia import Config
    from reference.harness.tabletop import make_llm, run_episode
    config = Config(seed=1, budgets=Budgets(llm_calls=0))
    result, _, _ = run_episode("A", 1, "full", make_llm("scripted"), config)
    statuses = {e.status for e in result.episodes}
    uses_lmp = any("parse_" in e.code for e in result.episodes)
    assert statuses <= set(STATUSES) and (not uses_lmp or "budget_exceeded" in statuses)


# --------------------------------------------------------------------------- the other budgets


def test_a_result_larger_than_the_result_budget_is_a_budget_error():
    result, _, _ = run("for i in range(40):\n    print('r' * 100)\n", Budgets(result_bytes=2_000))
    assert result.status == "budget_exceeded" and result.error["type"] == "ResultSizeExceeded"


def test_arguments_larger_than_the_result_budget_are_a_budget_error():
    result, desk, _ = run("move('cup', ['a' * 5000])\n", Budgets(result_bytes=2_000))
    assert result.status == "budget_exceeded" and result.error["type"] == "SizeLimitExceeded" and desk.moves == []


def test_a_plan_longer_than_the_code_budget_is_rejected():
    result, _, _ = run("x = 1\n" * 200, Budgets(code_chars=1_000))
    assert result.status == "rejected"


def test_the_in_process_fallback_keeps_the_interpreter_guarantees():
    result, desk, _ = run("move('cup', [0.2, 0.2])\nwhile True:\n    pass\n", isolation="in-process")
    assert result.isolation == "in-process" and result.status == "budget_exceeded" and desk.moves == ["cup"]


def test_a_lost_fork_server_is_replaced():
    from reference.sandbox.process import Zygote
    run("x = 1")
    server = Zygote.get()
    server.process.kill()
    server.process.wait(timeout=10)
    result, _, _ = run("move('cup', [0.2, 0.2])")
    assert result.status == "ok" and result.isolation == "process"


def test_plans_sharing_a_plan_process_do_not_see_each_other():
    first, _, _ = run("secret = 41\nmove('cup', [0.1, 0.1])")
    second, _, _ = run("print(secret)")
    assert first.status == "ok" and second.status == "error" and second.error["type"] == "NameError"


def test_after_a_memory_heavy_plan_the_next_plan_gets_a_fresh_process_and_its_full_budget():
    from reference.sandbox.process import Zygote
    heavy, _, _ = run("s = 'm' * 99000\nrows = [s + str(i) for i in range(90000)]",
                      Budgets(memory_bytes=256 << 20, steps=10**8, seconds=30))
    assert heavy.error["type"] == "MemoryBudgetExceeded" and Zygote.get().worker is None
    light, _, _ = run("rows = ['r' * 99000 for i in range(1000)]\nprint(len(rows))",
                      Budgets(memory_bytes=256 << 20, steps=10**8, seconds=30))
    assert light.status == "ok" and light.printed == "1000\n"


@pytest.mark.parametrize("data, too_big", [
    (b"\x00\x00\x00\x05hello", False),  # not JSON
    (b"\x00\x00\x00\x03[1]", False),  # JSON, not an object
    (b"\x00\x00\x00\x04\xff\xfe{}", False),  # not ASCII
    (b"\x7f\xff\xff\xff", True),  # a frame larger than the budget
])
def test_garbage_from_a_plan_process_is_refused_by_the_host(data, too_big):
    from reference.sandbox.wire import FrameReader, WireError
    with pytest.raises(WireError) as caught:
        FrameReader(1_000).feed(data)
    assert caught.value.too_big is too_big


@pytest.mark.parametrize("message", [{"t": "ret", "value": {"Q": 1}}, {"t": "err", "error": ["x"]}, {"t": "boom"},
                                     {"t": "ret", "value": {"D": [[1]]}}])
def test_malformed_replies_and_values_are_refused(message):
    from reference.sandbox.process import decode_reply
    from reference.sandbox.wire import WireError
    with pytest.raises(WireError):
        decode_reply(message)


def test_wire_values_round_trip_with_their_types():
    from reference.sandbox.values import PlanSet
    from reference.sandbox.wire import decode, encode
    value = [(1, 2.5), {3: "x", "k": [None, True]}, PlanSet(["b", "a"]), float("inf"), 2**200]
    back = decode(json.loads(json.dumps(encode(value, 100), allow_nan=False)))
    assert back[0] == (1, 2.5) and back[1] == {3: "x", "k": [None, True]} and list(back[2]) == ["b", "a"]
    assert back[3] == float("inf") and back[4] == 2**200


def test_the_plan_process_output_capture_keeps_at_most_output_bytes():
    """No plan can write to its process's streams through the interpreter, so the cap is tried on the capture
    itself: a pipe holding far more than the budget gives exactly the budget's bytes, and reading goes on."""
    from types import SimpleNamespace

    from reference.sandbox.process import _Watch

    read_end, write_end = os.pipe()
    try:
        os.write(write_end, b"w" * 10_000)
        watch = SimpleNamespace(out_r=read_end, output=b"", budgets=Budgets(output_bytes=100))
        assert _Watch._drain_output(watch) is True
        assert watch.output == b"w" * 100
        os.write(write_end, b"more")
        assert _Watch._drain_output(watch) is True and len(watch.output) == 100  # kept at the cap, still drained
        os.close(write_end)
        write_end = None
        assert _Watch._drain_output(watch) is False  # the writer is gone: the capture stops
    finally:
        os.close(read_end)
        if write_end is not None:
            os.close(write_end)
