"""reference.sandbox: one test per threat in the sandbox threat list (docs/sandbox.md), plus harmless code that must keep working."""

import os
import subprocess
import sys
import time

import pytest

from reference.sandbox import Budgets, run_plan, undefined_names


class APIError(ValueError):
    pass


class FakeAPI:
    """A tabletop-like API with plain data in and out."""

    def __init__(self):
        self.positions = {"red block": [0.5, 0.1, 0.02], "blue bowl": [0.6, -0.2, 0.0]}
        self.moves = []

    def get_obj_names(self):
        return sorted(self.positions)

    def get_obj_pos(self, obj):
        names = [obj] if isinstance(obj, str) else obj
        for name in names:
            if name not in self.positions:
                raise APIError(f"unknown object {name!r}")
        return [list(self.positions[n]) for n in names]

    def put_first_on_second(self, obj1, obj2):
        if obj1 not in self.positions:
            raise APIError(f"unknown object {obj1!r}")
        target = self.positions[obj2] if isinstance(obj2, str) else list(obj2)
        self.positions[obj1] = [target[0], target[1], target[2] + 0.04]
        self.moves.append(obj1)

    def callables(self):
        return {"get_obj_names": self.get_obj_names, "get_obj_pos": self.get_obj_pos,
                "put_first_on_second": self.put_first_on_second}


def run(code, budgets=Budgets()):
    api = FakeAPI()
    result = run_plan(code, api.callables(), {"put_first_on_second"}, budgets, (APIError,))
    return result, api


def rejected(code):
    result, api = run(code)
    assert result.status == "rejected", result
    assert api.moves == []
    return result.error


@pytest.mark.parametrize("code", [
    "().__class__.__bases__[0].__subclasses__()",  # 1
    "getattr((), chr(95)*2 + 'class' + chr(95)*2)",  # 2
    "'{0.__class__}'.format(())",  # 3
    "str.format('{0}', 1)",  # 3
    "'{a}'.format_map({'a': 1})",  # 3
    "x = 1\nf'{x.__class__}'",  # 4
    "(i for i in [1]).gi_frame.f_globals",  # 5
    "def f():\n    pass\nf.func_code",  # 5
    "import os",  # 6
    "from os import path",  # 6
    "__import__('os')",  # 6
    "eval('1')", "exec('x = 1')", "open('/etc/passwd')", "globals()", "vars()", "type(1)", "breakpoint()",  # 6
    "put_first_on_second = print",  # 7
    "def get_obj_pos(x):\n    return x",  # 7
    "put_first_on_second.__globals__",  # 7
    "def f(_getattr_=1):\n    pass",  # 8
    "class A:\n    def __del__(self):\n        pass",  # 8
    "try:\n    1/0\nexcept Exception as e:\n    e.__traceback__",  # 9
    "try:\n    pass\nexcept* ValueError:\n    pass",  # 9
    "x = {**{'a': 1}}",
    "async def f():\n    pass",
    "with open('x') as f:\n    pass",
    "lambda: (yield)",
    "global x",
    "del x",
    "x = b'bytes'",
    "def f(*args):\n    pass",
    "print(*[1, 2])",
    "x = 1 +",  # syntax error
])
def test_threats_are_rejected_before_running(code):
    error = rejected(code)
    assert error["type"] == "PlanRejected" and error["message"]


def test_api_attributes_are_out_of_reach_even_through_allowed_method_names():
    result, _ = run("put_first_on_second.get('x')")
    assert result.status == "error" and result.error["type"] == "AttributeError"


def test_a_rejection_names_the_line():
    assert rejected("x = 1\ny = 2\nimport os")["line"] == 3


@pytest.mark.parametrize("code", [
    "while True:\n    pass",
    "while True:\n    try:\n        pass\n    except:\n        pass",
    "try:\n    while True:\n        pass\nexcept Exception:\n    pass",
    "try:\n    while True:\n        pass\nfinally:\n    x = 1",
])
def test_infinite_loops_hit_the_step_budget_which_the_plan_cannot_catch(code):  # 10
    start = time.monotonic()
    result, _ = run(code)
    assert result.status == "budget_exceeded" and result.error["type"] == "StepBudgetExceeded"
    assert time.monotonic() - start < 5


@pytest.mark.parametrize("code", [
    "[0]*10**9", "'a'*10**9", "x = 2**10**8", "range(10**9)", "list(range(10**9))", "for i in range(10**9):\n    pass",
    "s = 'a'*60000\nt = s + s", "s = 'ab'*1000\nt = s.replace('', 'x'*999)", "x = ['a'*50000]*10\n''.join(x)",
    "x = ['a'*1000]*1000\nstr(x)", "x = ['a'*1000]*1000\nf'{x}'", "x = [1]\nwhile True:\n    x.extend(x)",
    "x = 10**1000 * 10**1000 * 10**1000 * 10**1000 * 10**1000",
])
def test_huge_values_are_a_clean_error_in_well_under_a_second(code):  # 11
    start = time.monotonic()
    result, _ = run(code)
    assert result.status == "budget_exceeded", result
    assert result.error["type"] in ("SizeLimitExceeded", "StepBudgetExceeded")
    assert time.monotonic() - start < 1.0


def test_unbounded_recursion_is_a_clean_error():  # 12
    result, _ = run("def f(n):\n    return f(n + 1)\nf(0)")
    assert result.status == "budget_exceeded" and result.error["type"] == "RecursionBudgetExceeded"


def test_too_many_actions_hit_the_action_budget():  # 13
    result, api = run("for i in range(10000):\n    put_first_on_second('red block', 'blue bowl')")
    assert result.status == "budget_exceeded" and result.error["type"] == "ActionBudgetExceeded"
    assert len(api.moves) == Budgets().actions == len(result.actions)


def test_actions_through_an_alias_or_a_builtin_are_still_counted():
    result, api = run("f = put_first_on_second\nf('red block', 'blue bowl')\n"
                      "sorted(['red block'], key=lambda o: put_first_on_second(o, 'blue bowl'))")
    assert result.status == "ok" and len(result.actions) == 2 == len(api.moves)


def test_api_misuse_is_a_typed_error_with_its_line():  # 14
    result, _ = run("x = 1\npos = get_obj_pos('ghost')")
    assert result.status == "error"
    assert result.error == {"type": "APIError", "message": "unknown object 'ghost'", "line": 2}


def test_an_api_error_can_be_caught_by_the_plan():
    result, _ = run("try:\n    get_obj_pos('ghost')\nexcept Exception as e:\n    print('caught', e)")
    assert result.status == "ok" and result.printed == "caught APIError: unknown object 'ghost'\n"


def test_moves_before_an_error_stay_done_and_are_logged():  # 15
    result, api = run("for i in range(3):\n    put_first_on_second('red block', 'blue bowl')\nx = 1 / 0")
    assert result.status == "error" and result.error["type"] == "ZeroDivisionError" and result.error["line"] == 3
    assert len(api.moves) == 3 and [a["call"] for a in result.actions] == ["put_first_on_second"] * 3
    assert all(a["ok"] for a in result.actions)


def test_a_failed_action_is_logged_as_failed():
    result, _ = run("put_first_on_second('ghost', 'blue bowl')")
    assert result.status == "error" and result.actions[0]["ok"] is False


def test_an_undefined_name_is_a_name_error_with_its_line():  # 16
    result, _ = run("blocks = get_obj_names()\nfor b in blocks:\n    put_first_on_second(b, bowl)")
    assert result.error == {"type": "NameError", "message": "name 'bowl' is not defined", "line": 3}


def test_harmless_code_keeps_working():  # 17
    code = """
important = 1
names = get_obj_names()
blocks = [n for n in names if 'block' in n and important]
def stack(objs, base):
    def above(p):
        return [p[0], p[1], p[2] + 0.04]
    for o in objs:
        put_first_on_second(o, above(get_obj_pos(base)[0]))
    return len(objs)
count = stack(blocks, 'blue bowl')
best = max(names, key=lambda n: len(n))
table = {n: i for i, n in enumerate(sorted(names))}
total = sum([abs(x) for x in get_obj_pos('red block')[0]])
print(f"moved {count} of {len(names)}; best={best}; {total:.3f}; {table!r}; {math.sqrt(4.0)}")
a, b = 1, 2
a += b
pairs = list(zip(names, range(10)))
try:
    assert a == 3, 'three'
except AssertionError:
    a = 0
while a < 5:
    a += 1
    if a == 4:
        break
"""
    result, api = run(code)
    assert result.status == "ok", result.error
    assert api.moves == ["red block"]
    assert result.printed == ("moved 1 of 2; best=blue bowl; 0.880; {'blue bowl': 0, 'red block': 1}; 2.0\n")


def test_same_plan_same_log_under_any_hash_seed():  # 18
    code = ("names = get_obj_names()\nfor n in set(names):\n    put_first_on_second('red block', 'blue bowl')\n"
            "print(sorted(set(names)))")
    script = ("import json, sys; sys.path.insert(0, 'tests'); from test_sandbox import run; "
              f"r, api = run({code!r}); print(json.dumps([r.as_dict(), api.positions], sort_keys=True))")
    outputs = {subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True,
                              env={**os.environ, "PYTHONHASHSEED": seed}).stdout for seed in ("0", "1", "99")}
    assert len(outputs) == 1


def test_plan_errors_inside_functions_report_the_failing_line():
    result, _ = run("def f(x):\n    return x[5]\nf([1])")
    assert result.error["type"] == "IndexError" and result.error["line"] == 2


def test_plans_may_raise_named_exceptions():
    result, _ = run("raise ValueError('no block', 3)")
    assert result.error == {"type": "ValueError", "message": "no block 3", "line": 1}


def test_format_specs_are_limited():
    result, _ = run("x = 1\ny = f'{x:>100000}'")
    assert result.status == "error" and result.error["type"] == "ValueError"


def test_undefined_names_finds_helpers_to_generate():
    code = "blocks = get_obj_names()\nstack_blocks(blocks)\nput_first_on_second(blocks[0], 'x')\nalign(blocks)"
    assert undefined_names(code, {"get_obj_names", "put_first_on_second"}) == ["stack_blocks", "align"]


@pytest.mark.parametrize("code", [
    "x = [0]*50000\ny = [x]*50000\nsorted(y)",
    "x = [0]*50000\ny = [x]*50000\ny < y",
    "x = []\nx.append(x)\nprint(x)",
    "d = {}\nd['a'] = d\nstr(d)",
])
def test_native_work_on_nested_values_is_bounded(code):
    start = time.monotonic()
    result, _ = run(code)
    assert result.status == "budget_exceeded" and time.monotonic() - start < 1.0


def test_percent_formatting_is_refused():
    result, _ = run("x = '%999999999d' % 1")
    assert result.status == "error" and "f-string" in result.error["message"]


def test_a_callable_that_fails_unexpectedly_is_a_clean_error_not_a_crash():
    def broken(x):
        raise RuntimeError("sensor offline")
    result = run_plan("y = 1\nbroken(3)", {"broken": broken}, {"broken"})
    assert result.status == "error" and result.error["type"] == "RuntimeError" and result.error["line"] == 2
    assert result.actions == [{"call": "broken", "args": [3], "kwargs": {}, "line": 2, "ok": False}]


def test_undefined_names_knows_the_sandbox_builtins():
    assert undefined_names("x = len(sorted([1]))\nprint(abs(-1))\nhelper(x)", set()) == ["helper"]
