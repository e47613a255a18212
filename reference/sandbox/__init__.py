"""Running LLM-written code plans safely (DAHLIA Sec. III-B/III-C; docs/sandbox.md).

DAHLIA executes a complete Python program that an LLM wrote against the
manipulation API. We never hand that program to `exec`: it is parsed with `ast`,
checked against an allowlist before anything runs (`check_plan`), and then
evaluated node by node by our own small interpreter (`reference.sandbox.interpreter`),
which counts every step, every API action, every call level and the size of
every value it builds. What the plan can reach is exactly:

- literals, names, arithmetic, comparisons, lists / tuples / dicts / sets,
  indexing and slicing, comprehensions, f-strings with plain format specs;
- ``if`` / ``for`` / ``while`` / ``break`` / ``continue`` / ``try`` / ``raise``,
  functions and lambdas it defines itself;
- the API and LMP callables it is given, a few builtins, a ``math`` namespace,
  and the methods of str / list / dict / tuple / set named in ``METHODS``.

Budget errors (steps, actions, recursion, sizes, time, memory, CPU, LLM requests)
cannot be caught by the plan. Every other error ends the run with a structured
(type, message, line), which the reporter turns into feedback. API calls made
before an error stay done and are in the action log.

The interpreter is the first layer. The second is the operating system: the
checked plan runs in a child process under `resource` limits with a wall-clock
kill (`reference.sandbox.process`), while the API and LMP callables stay in
this process and answer the child's messages (`reference.sandbox.host`).

The package, one idea per module:

    checker.py      the allowlist and `check_plan`: what a plan may contain, decided before it runs
    budgets.py      `Budgets`: every limit of one plan
    interpreter.py  the evaluator (`Interpreter`, with statements.py, expressions.py, calls.py) and
                    `execute`, which runs one checked plan and returns its outcome as plain data
    errors.py       what ends or unwinds a plan: `PlanError` (the plan's), `BudgetExceeded` (a limit's)
    values.py       plan values whose behaviour is independent of hash seeds and addresses
    sizes.py        sizes in bytes (of the ASCII-escaped JSON form) and cutting text to them
    run.py          `run_plan`, the host's entry, and `SandboxResult`
    process.py      the process layer on the host's side: the fork server, the deadline, the outcome
    zygote.py       the fork server and the plan processes it forks
    wire.py         the frames and messages that cross between the plan process and the host (decoding
                    linear in a message's bytes)
    host.py         `CallHost`: the provided callables, answered in the host process; the host's CPU budget
    llm_meter.py    `PlanLLMMeter`: the per-plan LLM budget of the LMPs
"""

import importlib

# Each name is imported from its module on first use (PEP 562), so that reading `Budgets` (a command's
# --help lists its fields) does not load the interpreter and the process layer.
_HOME = {"Budgets": "budgets", "METHODS": "checker", "PlanRejected": "checker", "check_plan": "checker",
         "parse_quietly": "checker", "undefined_names": "checker", "PlanLLMMeter": "llm_meter",
         "STATUSES": "run", "SandboxResult": "run", "run_plan": "run"}

__all__ = sorted(_HOME, key=str.lower)


def __getattr__(name: str):
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_HOME[name]}"), name)
    globals()[name] = value  # later reads skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOME))
