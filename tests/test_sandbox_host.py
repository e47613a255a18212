"""The host never pays for a plan (docs/sandbox.md, "What the host spends"): each class of plan that made the host
do unbounded work, broke under an inherited limit, reached the host's streams or printed an address, tried the
way a user meets it, through `lhref sandbox run` in a subprocess."""

import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

from reference.sandbox import METHODS, Budgets
from reference.sandbox.checker import plan_builtins
from reference.sandbox.host import LOGGED_ARGUMENT_BYTES
from reference.sandbox.sizes import json_bytes, text_bytes
from reference.sandbox.values import MathNamespace
from test_openai_compat import FakeServer

ROOT = Path(__file__).resolve().parent.parent


def sandbox_run(tmp_path, code, *extra, limits=(), env=None, json_output=True, timeout=120):
    """`lhref sandbox run PLAN --task A --seed 0 [--json]` in a subprocess; ``limits`` are (RLIMIT_x, soft, hard)
    set in the subprocess before it starts, as ``ulimit`` would."""
    plan = tmp_path / "plan.py"
    plan.write_text(code, encoding="utf-8")

    def inherit():
        for kind, soft, hard in limits:
            resource.setrlimit(kind, (soft, hard))

    args = [sys.executable, "-m", "reference", "sandbox", "run", str(plan), "--task", "A", "--seed", "0", *extra]
    return subprocess.run(args + (["--json"] if json_output else []), capture_output=True, cwd=ROOT, timeout=timeout,
                          env={**os.environ, **(env or {})}, preexec_fn=inherit if limits else None)


def result_of(proc) -> dict:
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == b""
    lines = proc.stdout.decode("ascii").splitlines()
    assert len(lines) == 1
    return json.loads(lines[0])


# --------------------------------------------------------------------------- 1. bounded decoding


def test_a_set_of_look_alike_opaque_values_costs_the_host_almost_nothing(tmp_path):
    """30,000 exceptions whose reprs all have the same length once cost minutes of host CPU to rebuild."""
    code = ("xs = set()\nfor i in range(10000, 40000):\n    xs.add(ValueError(i))\n"
            "try:\n    get_obj_pos(xs)\nexcept Exception as e:\n    print(str(e)[:40])\n")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    data = result_of(sandbox_run(tmp_path, code, "--budget", "steps=10000000"))
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert data["status"] == "ok" and data["printed"].startswith("TabletopError")
    host_cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    assert host_cpu < 10, host_cpu  # the whole command, its start-up and the plan process included


def test_keys_whose_hashes_collide_are_refused_by_the_host_decoder():
    from reference.sandbox.wire import MAX_EQUAL_HASHES, WireError, decode
    colliding = [k * (2**61 - 1) for k in range(1, MAX_EQUAL_HASHES + 2)]  # every one hashes to 0
    for message in ({"S": colliding}, {"D": [[k, 1] for k in colliding]}):
        with pytest.raises(WireError, match="hash value"):
            decode(message)
    assert len(decode({"S": colliding[:MAX_EQUAL_HASHES]})) == MAX_EQUAL_HASHES
    assert decode({"D": [[-1, "a"], [-2, "b"]]}) == {-1: "a", -2: "b"}  # CPython hashes both to -2: allowed


def test_a_plan_passing_colliding_keys_gets_an_error_it_can_catch(tmp_path):
    code = ("keys = set()\nfor k in range(1, 20):\n    keys.add(k * (2**61 - 1))\n"
            "try:\n    get_obj_pos(keys)\nexcept ValueError as e:\n    print(e)\n"
            "get_obj_pos({k: 1 for k in keys})\n")
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "error" and data["error"]["type"] == "ValueError" and data["error"]["line"] == 8
    assert "keys of one hash value" in data["printed"] and "keys of one hash value" in data["error"]["message"]


def test_decoding_stops_at_its_node_budget_and_its_check():
    from reference.sandbox.wire import CHECK_EVERY, WireError, decode
    with pytest.raises(WireError, match="more than 10 parts"):
        decode(list(range(20)), max_nodes=10)
    calls = []

    def check():
        calls.append(1)
        if len(calls) == 3:
            raise TimeoutError("stop")

    with pytest.raises(TimeoutError):
        decode([[0] * 100] * 100, check=check)  # 10,101 nodes
    assert len(calls) == 3
    calls.clear()
    decode([[0] * 100] * 100, check=lambda: calls.append(1))
    assert len(calls) == 10_101 // CHECK_EVERY


def test_the_host_cpu_budget_ends_a_plan_whose_calls_cost_the_host(tmp_path):
    """A plan making many cheap calls spends host CPU in their messages; a small host budget ends it, uncatchably."""
    code = ("n = 0\nwhile True:\n    try:\n        get_obj_names()\n        n += 1\n    except Exception:\n"
            "        pass\n")
    data = result_of(sandbox_run(tmp_path, code, "--budget", "host_cpu_seconds=0.05", "--budget", "steps=100000000",
                                 "--budget", "seconds=30"))
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "HostCpuBudgetExceeded", data["reason"]


@pytest.mark.parametrize("isolation", ["process", "in-process"])
def test_the_host_cpu_budget_counts_the_callables_and_holds_in_both_isolations(isolation):
    import time

    from reference.sandbox import run_plan

    def busy():  # a provided callable that costs the host 20 ms of CPU a call
        end = time.thread_time() + 0.02
        while time.thread_time() < end:
            pass
        return 1

    code = "n = 0\nwhile True:\n    try:\n        n += busy()\n    except Exception:\n        pass\n"
    result = run_plan(code, {"busy": busy}, set(), Budgets(host_cpu_seconds=0.3, steps=10**9, seconds=30),
                      isolation=isolation)
    assert result.status == "budget_exceeded" and result.error["type"] == "HostCpuBudgetExceeded", result.reason
    assert 0.3 <= result.host_cpu_seconds + result.callable_cpu_seconds < 1.0
    assert result.callable_cpu_seconds > result.host_cpu_seconds  # almost all of it was the callable's


def test_the_default_host_cpu_budget_is_two_seconds():
    assert Budgets().host_cpu_seconds == 2.0


# --------------------------------------------------------------------------- 2. inherited limits


INHERITED = [
    ("ulimit -t 3600", [(resource.RLIMIT_CPU, 3600, 3600)], {}),
    ("ulimit -v 900000", [(resource.RLIMIT_AS, 900000 * 1024, 900000 * 1024)], {"memory_bytes": 900000 * 1024}),
    ("ulimit -S -v 900000", [(resource.RLIMIT_AS, 900000 * 1024, resource.RLIM_INFINITY)],
     {"memory_bytes": 900000 * 1024}),
    ("ulimit -f 100000", [(resource.RLIMIT_FSIZE, 100000 * 1024, 100000 * 1024)], {}),
    ("ulimit -n 256", [(resource.RLIMIT_NOFILE, 256, 256)], {}),
    ("ulimit -t 5", [(resource.RLIMIT_CPU, 5, 5)], {"cpu_seconds": 3}),
]


@pytest.mark.parametrize("name, limits, in_force", INHERITED, ids=[i[0] for i in INHERITED])
def test_a_plan_runs_under_any_finite_inherited_limit_and_says_which_was_in_force(tmp_path, name, limits, in_force):
    data = result_of(sandbox_run(tmp_path, "x = 1\nprint(get_obj_names()[0])\n", limits=limits))
    assert data["status"] == "ok", data["reason"]
    assert data["limits"] == in_force
    text = sandbox_run(tmp_path, "x = 1\n", limits=limits, json_output=False)
    assert text.returncode == 0 and text.stderr == b"" and text.stdout.startswith(b"status: ok")
    assert (b"inherited limits in force: " in text.stdout) == bool(in_force)


def test_a_busy_plan_under_a_low_inherited_cpu_limit_ends_as_a_cpu_budget_error(tmp_path):
    data = result_of(sandbox_run(tmp_path, "while True:\n    pass\n", "--budget", "steps=1000000000000",
                                 "--budget", "seconds=60", limits=[(resource.RLIMIT_CPU, 5, 5)]))
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "CpuBudgetExceeded", data["reason"]
    assert data["limits"] == {"cpu_seconds": 3}


def test_the_guarantee_tests_pass_under_inherited_cpu_and_address_space_limits():
    """The suite's own guarantee tests, run in a pytest under ``ulimit -t 3600`` and ``ulimit -v 900000`` (less
    than the sandbox's own 1 GiB, so every plan process runs under the inherited address-space limit)."""
    def inherit():
        resource.setrlimit(resource.RLIMIT_CPU, (3600, 3600))
        resource.setrlimit(resource.RLIMIT_AS, (900000 * 1024, 900000 * 1024))

    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                           "tests/test_sandbox_guarantees.py"], capture_output=True, text=True, cwd=ROOT,
                          preexec_fn=inherit, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert " passed" in proc.stdout and "failed" not in proc.stdout


# --------------------------------------------------------------------------- 4. sizes are bytes


def test_the_action_log_of_emoji_arguments_is_capped_in_bytes(tmp_path):
    """200 failing actions whose arguments are 990 emoji each: under 1,000 characters, 11,880 bytes of JSON."""
    code = "e = '\U0001F600' * 990\nfor i in range(200):\n    try:\n        put_first_on_second(e, e)\n" \
           "    except Exception:\n        pass\nprint(e)\nprint(e)\n"
    proc = sandbox_run(tmp_path, code)
    data = result_of(proc)
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "SizeLimitExceeded", data["reason"]
    assert len(data["actions"]) == 200
    assert data["printed"] == "\U0001F600" * 990 + "\n"  # the second print would make it 23,762 bytes
    for action in data["actions"]:
        assert json_bytes(action["args"]) <= LOGGED_ARGUMENT_BYTES + 200 and "not logged" in action["args"]
    assert text_bytes(data["printed"]) <= Budgets().printed
    assert len(proc.stdout) < 200 * 2 * (LOGGED_ARGUMENT_BYTES + 200) + Budgets().printed + 10_000
    text = sandbox_run(tmp_path, code, json_output=False)
    assert text.returncode == 0 and text.stderr == b"" and len(text.stdout) < 400_000


def test_printed_text_and_messages_are_cut_in_bytes(tmp_path):
    code = "print('\u00e9' * 9000)\n"  # 9,000 characters, 54,000 bytes escaped
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "SizeLimitExceeded"
    code = "raise ValueError('\U0001F600' * 400)\n"  # 400 characters, 4,800 bytes escaped
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "error" and json_bytes(data["error"]["message"]) <= 502
    assert json_bytes(data["reason"]) <= 302


# --------------------------------------------------------------------------- 5. no address anywhere


SAMPLES = {  # a call of every builtin the plan may use, by name; the test fails for a builtin missing here
    "len": "len([1])", "min": "min([1, 2])", "max": "max([1, 2])", "abs": "abs(-1)", "round": "round(1.5)",
    "sum": "sum([1, 2])", "sorted": "sorted([2, 1])", "enumerate": "enumerate(['a'])", "zip": "zip([1], [2])",
    "list": "list('ab')", "dict": "dict(a=1)", "tuple": "tuple([1])", "str": "str(1)", "int": "int('1')",
    "float": "float('1')", "bool": "bool(1)", "any": "any([1])", "all": "all([1])", "isinstance": "isinstance(1, int)",
    "reversed": "reversed([1])", "range": "range(3)", "print": "print", "set": "set([1])", "math": "math",
}
MORE_ITERATORS = ["reversed((1, 2))", "reversed('ab')", "reversed(range(2))", "reversed({'a': 1})",
                  "reversed({'a': 1}.items())", "reversed({'a': 1}.keys())", "reversed({'a': 1}.values())",
                  "enumerate({'a': 1})", "zip('ab', (1, 2), [3, 4])", "{'a': 1}.keys()", "{'a': 1}.items()",
                  "{'a': 1}.values()", "lambda x: x", "ValueError(zip([1]))", "[enumerate([1])]"]
RECEIVERS = {str: "'a b'", list: "[3, 1, 2]", dict: "{'a': 1}", tuple: "(1, 2)"}
METHOD_ARGS = {"split": "()", "join": "(['x'])", "replace": "('a', 'b')", "startswith": "('a')", "endswith": "('a')",
               "find": "('a')", "count": "(1)", "append": "(4)", "extend": "([5])", "pop": "()", "index": "(1)",
               "insert": "(0, 9)", "remove": "(1)", "get": "('a')", "update": "({'b': 2})",
               "setdefault": "('c', 3)", "add": "(4)", "discard": "(1)", "union": "([7])",
               "intersection": "([1])", "difference": "([1])"}


def _reachable_values() -> list[str]:
    values = [SAMPLES[name] for name in plan_builtins()] + MORE_ITERATORS
    values += [f"math.{name}" for name in MathNamespace.members]
    values += [f"math.{name}(2, 1)" if name in ("atan2", "hypot", "isclose") else
               "math.dist([0], [1])" if name == "dist" else f"math.{name}" if name == "pi" else f"math.{name}(1)"
               for name in MathNamespace.members]
    for kind, names in METHODS.items():
        receiver = RECEIVERS.get(kind, "set([1, 2])")
        for name in sorted(names):
            values.append(f"({receiver}).{name}")
            args = METHOD_ARGS.get(name, "()")
            if kind is str and name == "count":
                args = "('a')"
            values.append(f"({receiver}).{name}{args}")
    return values


def test_every_value_a_plan_can_reach_prints_without_an_address(tmp_path):
    assert set(SAMPLES) == set(plan_builtins())
    lines = ["seen = []"]
    for value in _reachable_values():
        lines += [f"try:\n    v = {value}\nexcept Exception as e:\n    v = e", "seen.append(v)",
                  "print(v, [v], f'{v}', str({'k': v}))",
                  "try:\n    put_first_on_second(v, [v])\nexcept Exception as e:\n    print(e)",
                  "try:\n    v + 1\nexcept Exception as e:\n    print(e)",
                  "try:\n    len(v)\nexcept Exception as e:\n    print(e)"]
    lines.append("raise ValueError(str(seen[:40]))")
    code = "\n".join(lines) + "\n"
    proc = sandbox_run(tmp_path, code, "--budget", "printed=1000000", "--budget", "result_bytes=4000000")
    data = result_of(proc)
    assert data["status"] == "error" and data["error"]["type"] == "ValueError", data["reason"]
    assert len(data["actions"]) > 100
    assert "<enumerate object>" in data["printed"] and "<zip object>" in data["printed"]
    assert "<list_reverseiterator object>" in data["printed"]
    assert b"0x" not in proc.stdout and b" at 0" not in proc.stdout
    text = sandbox_run(tmp_path, code, "--budget", "printed=1000000", "--budget", "result_bytes=4000000",
                       json_output=False)
    assert text.returncode == 0 and b"0x" not in text.stdout


def test_a_wrapped_iterator_behaves_as_the_builtin_one(tmp_path):
    code = ("print(list(reversed([1, 2, 3])), list(enumerate('ab', 1)), list(zip([1, 2], 'xy')))\n"
            "for i, (a, b) in enumerate(zip('pq', reversed('rs'))):\n    print(i, a, b)\n"
            "print(sorted(reversed([2, 1, 3])), dict(enumerate('ab')), len(list(zip(range(5)))))\n")
    data = result_of(sandbox_run(tmp_path, code))
    assert data["printed"] == ("[3, 2, 1] [(1, 'a'), (2, 'b')] [(1, 'x'), (2, 'y')]\n0 p s\n1 q r\n"
                               "[1, 2, 3] {0: 'a', 1: 'b'} 5\n")


# --------------------------------------------------------------------------- 6. nothing on the host's streams


def test_compile_time_warnings_of_a_plan_never_reach_the_hosts_stderr(tmp_path):
    code = "x = 1\n" + "y = 1if x else 2\nz = '\\d'\n" * 1500
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "ok" and data["output"] == ""


def test_a_rejected_plan_with_warnings_is_quiet_too(tmp_path):
    code = "y = 1if x else 2\n" * 100 + "import os\n"
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "rejected"


# --------------------------------------------------------------------------- 7. text mode


@pytest.mark.parametrize("encoding", [None, "ascii", "latin-1"])
def test_text_mode_prints_whatever_the_plan_printed_and_exits_0(tmp_path, encoding):
    code = "print('\\ud800', '\U0001F600', '\\udcff')\nput_first_on_second('\\ud800', 'x')\n"
    proc = sandbox_run(tmp_path, code, json_output=False, env={"PYTHONIOENCODING": encoding} if encoding else None)
    assert proc.returncode == 0 and proc.stderr == b""
    assert b"status: error: TabletopError" in proc.stdout
    assert b"\\ud800" in proc.stdout and b"\\udcff" in proc.stdout


# --------------------------------------------------------------------------- 8. small things


def test_a_self_or_function_keyword_is_an_error_the_plan_can_catch(tmp_path):
    calls = ["get_obj_pos(self=1)", "put_first_on_second(self=1, obj2='x')", "(lambda x: x)(self=1)",
             "'a b'.split(self=1)", "[1].append(self=1)", "sorted([1], function=1)", "max([1], self=2)",
             "math.sqrt(self=4)", "set([1]).union(self=2)", "f = print\nf(self=1)"]
    code = "".join(f"try:\n    {c}\nexcept Exception as e:\n    print('caught')\n".replace("\nf(", "\n    f(")
                   for c in calls) + "print('end')\n"
    data = result_of(sandbox_run(tmp_path, code))
    assert data["status"] == "ok", data["reason"]
    assert data["printed"].count("caught") == len(calls) - 1 and data["printed"].endswith("end\n")  # print ignores it


def test_large_arguments_are_a_size_error_before_their_bytes_exist(tmp_path):
    """Ten thousand references to one 100,000-character string are 1 GB of JSON: refused while encoding."""
    code = "s = 'x' * 100000\nxs = [s] * 10000\nput_first_on_second(xs, 'a')\n"
    data = result_of(sandbox_run(tmp_path, code, timeout=60))
    assert data["status"] == "budget_exceeded" and data["error"]["type"] == "SizeLimitExceeded", data["reason"]
    assert "too big" in data["error"]["message"]


# --------------------------------------------------------------------------- 3. helper requests are counted


class PlanningServer(FakeServer):
    """An OpenAI-compatible server on 127.0.0.1: a parse_function request for ``name`` is answered with a helper
    that calls two more undefined helpers, every other request with ``plan``; requests are counted by kind."""

    def __init__(self, plan: str):
        self.plan, self.counts = plan, {"parse_function": 0, "other": 0}
        super().__init__()

    def echo(self):
        last = self.requests[-1]
        text = "\n".join(str(m.get("content")) for m in last["messages"])
        if "Function To Write" in text:
            self.counts["parse_function"] += 1
            name = text.split("Function To Write")[1].split(":")[0].split()[-1]
            answer = f"def {name}():\n    return {name}_a() + {name}_b()\n"
        else:  # the planner (and the reporter, which cannot read this answer: a failed judgement)
            self.counts["other"] += 1
            answer = f"```python\n{self.plan}\n```"
        return {"choices": [{"message": {"content": answer}}] * last.get("n", 1)}


def dahlia_episode(plan: str):
    server = PlanningServer(plan)
    try:
        proc = subprocess.run([sys.executable, "-m", "reference", "dahlia", "--task", "A", "--seed", "0", "--variant",
                               "cap", "--json", "--llm", f"openai:{server.url}", "--model", "m", "--llm-text-only"],
                              capture_output=True, cwd=ROOT, timeout=300)
    finally:
        server.close()
    assert proc.returncode == 0 and proc.stderr == b"", proc.stderr[-2000:]
    return json.loads(proc.stdout), server.counts, len(proc.stdout)


def test_a_plan_naming_thousands_of_undefined_helpers_makes_no_helper_request():
    plan = "\n".join(f"helper_{i}()" for i in range(3000))
    data, counts, size = dahlia_episode(plan)
    episode = data["episodes"][0]
    assert counts["parse_function"] == 0
    assert episode["status"] == "budget_exceeded" and episode["error"]["type"] == "HelperBudgetExceeded"
    assert "3000 functions" in episode["error"]["message"] and json_bytes(episode["error"]["message"]) <= 502
    assert size < 2 * len(plan) + 50_000  # the plan itself is in the output (twice: code and prompt-free record)


def test_recursive_helpers_stop_at_the_helper_budget_and_their_requests_count_as_the_plans():
    plan = "\n".join(f"top_{i}()" for i in range(5))  # each helper calls two more: 5 + 10 + 20 wanted
    data, counts, size = dahlia_episode(plan)
    episode = data["episodes"][0]
    assert counts["parse_function"] == Budgets().helpers
    assert len(episode["helpers"]) == Budgets().helpers
    assert json_bytes(episode["error"]["message"]) <= 502 and "at most 10 helpers" in episode["error"]["message"]


def test_helper_requests_share_the_plans_llm_budget():
    from reference import dahlia
    from reference.harness.tabletop import plan_interface, tabletop_env
    from reference.llm import LLMResponse
    from reference.sandbox.llm_meter import PlanLLMMeter

    class Helpers:
        requests = 0

        def complete(self, request):
            Helpers.requests += 1
            return LLMResponse(("def h():\n    return 1\n",) * request.n)

    env = tabletop_env("A", 0)
    interface = plan_interface(env.api)
    lmps = dahlia.LMPs(PlanLLMMeter(Helpers()), interface, seed=0)
    config = dahlia.Config(budgets=Budgets(llm_calls=3))
    code = "\n".join(f"h{i}()" for i in range(5))
    record = dahlia._execute(code, dict(interface.callables), interface, lmps, "", config, 1)
    assert Helpers.requests == 3
    assert record.status == "budget_exceeded" and record.error["type"] == "LLMBudgetExceeded"
    assert not lmps.llm.armed
