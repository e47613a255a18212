"""Running LLM-written code plans safely (DAHLIA Sec. III-B/III-C; docs/sandbox.md).

DAHLIA executes a complete Python program that an LLM wrote against the
manipulation API. We never hand that program to `exec`: it is parsed with `ast`,
checked against an allowlist before anything runs (`check_plan`), and then
evaluated node by node by our own small interpreter (`reference.interpreter`),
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
kill (`reference.sandbox_process`), while the API and LMP callables stay in
this process and answer the child's messages (`reference.sandbox_host`).
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field

from reference.interpreter import BudgetExceeded, Interpreter, MathNamespace, PlanError
from reference.sandbox_values import PlanSet

# The AST node types a plan may contain; anything else is rejected before running.
ALLOWED_NODES = frozenset({
    ast.Module, ast.Expr, ast.Assign, ast.AugAssign, ast.If, ast.For, ast.While, ast.Break, ast.Continue,
    ast.Pass, ast.FunctionDef, ast.Return, ast.Try, ast.ExceptHandler, ast.Raise, ast.Assert, ast.arguments, ast.arg,
    ast.keyword, ast.Lambda, ast.IfExp, ast.BoolOp, ast.And, ast.Or, ast.BinOp, ast.UnaryOp, ast.Compare,
    ast.Call, ast.Constant, ast.Name, ast.Load, ast.Store, ast.Attribute, ast.Subscript, ast.Slice,
    ast.List, ast.Tuple, ast.Dict, ast.Set, ast.ListComp, ast.DictComp, ast.SetComp, ast.GeneratorExp,
    ast.comprehension, ast.JoinedStr, ast.FormattedValue,
    ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow, ast.USub, ast.UAdd, ast.Not,
    ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn, ast.Is, ast.IsNot,
})

# Methods of plain data a plan may call: (type, name). Nothing else has attributes for a plan.
METHODS: dict[type, frozenset[str]] = {
    str: frozenset({"lower", "upper", "strip", "lstrip", "rstrip", "split", "join", "replace", "startswith",
                    "endswith", "find", "count", "title", "capitalize", "isdigit", "isalpha", "splitlines"}),
    list: frozenset({"append", "extend", "pop", "index", "count", "insert", "remove", "reverse", "sort", "copy"}),
    dict: frozenset({"get", "keys", "values", "items", "copy", "pop", "update", "setdefault"}),
    tuple: frozenset({"index", "count"}),
    PlanSet: frozenset({"add", "discard", "remove", "union", "intersection", "difference", "copy"}),
}
METHOD_NAMES = frozenset().union(*METHODS.values())

# Names that are never a plan's business; using one rejects the plan up front.
FORBIDDEN_NAMES = frozenset({
    "eval", "exec", "compile", "open", "globals", "locals", "vars", "type", "breakpoint", "getattr", "setattr",
    "delattr", "hasattr", "dir", "help", "input", "memoryview", "object", "super", "id", "hash", "iter", "next",
    "classmethod", "staticmethod", "property", "exit", "quit", "copyright", "credits", "license", "format",
})

EXCEPTIONS = {cls.__name__: cls for cls in (Exception, ValueError, KeyError, IndexError, TypeError,
                                             ZeroDivisionError, AssertionError, RuntimeError)}


@dataclass(frozen=True)
class Budgets:
    steps: int = 200_000  # interpreter steps (every evaluated node)
    actions: int = 200  # calls of action callables (e.g. put_first_on_second)
    recursion: int = 40  # plan call depth
    sequence: int = 100_000  # elements of one str / list / tuple / dict / set / range
    int_bits: int = 4096  # bits of one integer
    printed: int = 20_000  # characters of captured print output
    code_chars: int = 50_000  # size of the plan text
    seconds: float = 10.0  # wall clock: the parent kills the plan's process group at this limit
    cpu_seconds: int = 10  # RLIMIT_CPU of the plan's process
    memory_bytes: int = 1 << 30  # RLIMIT_AS of the plan's process (address space)
    result_bytes: int = 1_000_000  # any one message from the plan's process: its result, one call's arguments
    output_bytes: int = 4_096  # the plan process's own stdout/stderr kept (as data, never on the host's streams)
    llm_calls: int = 50  # LLM requests the plan's LMP calls may make
    llm_prompt_chars: int = 500_000  # prompt characters of those requests


STATUSES = ("ok", "rejected", "error", "budget_exceeded")


@dataclass
class SandboxResult:
    status: str  # "ok" | "rejected" | "error" | "budget_exceeded"
    error: dict | None  # {"type", "message", "line"}
    actions: list[dict] = field(default_factory=list)  # {"call", "args", "kwargs", "line", "ok"} per action call
    printed: str = ""
    steps: int = 0
    output: str = ""  # what the plan's process itself wrote to its stdout/stderr (capped; normally empty)
    isolation: str = "process"  # "process" (child under OS limits) or "in-process" (the fallback)

    @property
    def reason(self) -> str:
        """One line: the status and, if any, the error or budget with its plan line."""
        if self.error is None:
            return self.status
        where = f" at line {self.error['line']}" if self.error.get("line") else ""
        text = f"{self.status}: {self.error['type']}{where}: {self.error['message']}"
        text = " ".join(text.split())
        return text if len(text) <= 300 else text[:297] + "..."

    def as_dict(self) -> dict:
        return {"status": self.status, "error": self.error, "actions": self.actions, "printed": self.printed,
                "steps": self.steps, "reason": self.reason}


class PlanRejected(Exception):
    """The plan uses something outside the allowlist; raised before anything runs."""

    def __init__(self, message: str, line: int | None) -> None:
        super().__init__(message)
        self.line = line


def check_plan(code: str, protected: set[str], budgets: Budgets = Budgets()) -> ast.Module:
    """Parse and check a plan against the allowlist; raise PlanRejected naming the first problem."""
    if len(code) > budgets.code_chars:
        raise PlanRejected(f"the plan is {len(code)} characters long; at most {budgets.code_chars}", None)
    try:
        tree = ast.parse(code, mode="exec")
    except SyntaxError as exc:
        raise PlanRejected(f"syntax error: {exc.msg}", exc.lineno) from None
    except (ValueError, RecursionError, MemoryError) as exc:  # null bytes; nesting too deep for the parser
        raise PlanRejected(f"the plan cannot be parsed: {type(exc).__name__}", None) from None
    depth_limit = 100
    stack = [(tree, 0)]
    while stack:
        node, depth = stack.pop()
        line = getattr(node, "lineno", None)
        if depth > depth_limit:
            raise PlanRejected(f"the plan nests deeper than {depth_limit} levels", line)
        if type(node) not in ALLOWED_NODES:
            raise PlanRejected(f"{type(node).__name__} is not allowed in a plan", line)
        _check_node(node, protected, line)
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))
    return tree


def _check_name(name: str, line: int | None) -> None:
    if name.startswith("_") or "__" in name:
        raise PlanRejected(f"names starting with '_' or containing '__' are not allowed: {name!r}", line)
    if name in FORBIDDEN_NAMES:
        raise PlanRejected(f"{name!r} is not allowed in a plan", line)


def _check_node(node: ast.AST, protected: set[str], line: int | None) -> None:
    if isinstance(node, ast.Name):
        _check_name(node.id, line)
        if isinstance(node.ctx, ast.Store) and node.id in protected:  # assignment, for, comprehension, walrus...
            raise PlanRejected(f"{node.id!r} is provided to the plan and cannot be rebound", line)
    elif isinstance(node, ast.Attribute):
        if node.attr.startswith("_") or node.attr not in METHOD_NAMES | MathNamespace.members.keys():
            raise PlanRejected(f"attribute {node.attr!r} is not allowed", line)
        if not isinstance(node.ctx, ast.Load):
            raise PlanRejected(f"assigning to attribute {node.attr!r} is not allowed", line)
    elif isinstance(node, ast.FunctionDef):
        _check_name(node.name, line)
        if node.name in protected:
            raise PlanRejected(f"{node.name!r} is provided to the plan and cannot be redefined", line)
        if node.decorator_list or node.returns:
            raise PlanRejected(f"function {node.name!r}: decorators and annotations are not allowed", line)
    elif isinstance(node, ast.arg):
        _check_name(node.arg, line)
        if node.arg in protected:
            raise PlanRejected(f"{node.arg!r} is provided to the plan and cannot be a parameter name", line)
        if node.annotation is not None:
            raise PlanRejected("annotations are not allowed", line)
    elif isinstance(node, ast.arguments):
        if node.vararg or node.kwarg or node.kwonlyargs or node.posonlyargs:
            raise PlanRejected("only plain positional parameters (with defaults) are allowed", line)
    elif isinstance(node, ast.ExceptHandler):
        if node.name:
            _check_name(node.name, line)
            if node.name in protected:
                raise PlanRejected(f"{node.name!r} is provided to the plan and cannot be rebound", line)
        if node.type is not None and not (isinstance(node.type, ast.Name) and node.type.id in EXCEPTIONS):
            raise PlanRejected(f"except clauses may name only {', '.join(EXCEPTIONS)}", line)
    elif isinstance(node, ast.Call):
        if any(isinstance(a, ast.Starred) for a in node.args) or any(k.arg is None for k in node.keywords):
            raise PlanRejected("*args and **kwargs are not allowed", line)
    elif isinstance(node, ast.Constant):
        if not isinstance(node.value, (str, int, float, bool, type(None))):
            raise PlanRejected(f"a {type(node.value).__name__} literal is not allowed", line)
    elif isinstance(node, ast.comprehension):
        if node.is_async:
            raise PlanRejected("async comprehensions are not allowed", line)
    elif isinstance(node, ast.Dict):
        if any(key is None for key in node.keys):
            raise PlanRejected("** in a dict literal is not allowed", line)


def run_plan(code: str, callables: Mapping[str, Callable], action_names: set[str] = frozenset(),
             budgets: Budgets = Budgets(), error_types: tuple[type[Exception], ...] = (),
             llm_meter=None, isolation: str = "process") -> SandboxResult:
    """Check and run a plan; ``callables`` are the API and LMP functions, ``action_names`` those that act.

    ``error_types`` are the exception types the callables raise on bad arguments
    (the API's typed errors): they become plan errors the plan may catch.
    ``llm_meter`` (a `sandbox_llm.PlanLLMMeter` the LMPs call through) is armed with
    the plan's LLM budget while it runs. ``isolation`` is "process" (a child process
    under OS limits, where the platform has fork and AF_UNIX; otherwise the
    fallback) or "in-process" (the interpreter layer only).
    Whatever the plan does, this returns a SandboxResult; it never raises for the plan's sake.
    """
    from reference import sandbox_process
    from reference.sandbox_host import CallHost

    builtins = _builtins()
    protected = set(callables) | set(builtins) | set(EXCEPTIONS)
    try:
        check_plan(code, protected, budgets)
    except PlanRejected as exc:
        return SandboxResult("rejected", {"type": "PlanRejected", "message": str(exc), "line": exc.line},
                             isolation=isolation)
    host = CallHost(callables, set(action_names), tuple(error_types), budgets.actions, float("inf"), budgets.seconds)
    job = {"code": code, "budgets": asdict(budgets), "callables": sorted(callables), "actions": sorted(action_names)}
    if llm_meter is not None:
        llm_meter.arm(budgets.llm_calls, budgets.llm_prompt_chars)
    try:
        outcome, isolation = sandbox_process.run(job, host, budgets, isolation)
    finally:
        if llm_meter is not None:
            llm_meter.disarm()
    return SandboxResult(outcome["status"], outcome["error"], host.actions, outcome["printed"], outcome["steps"],
                         outcome.get("output", ""), isolation)


def execute(job: dict, channel_factory) -> dict:
    """Run a checked plan (in the child process, or in-process as the fallback): the outcome as plain data.

    Every exception becomes an outcome: the plan's errors, budget errors, and the
    machine's own (MemoryError, RecursionError, an interpreter failure)."""
    budgets = Budgets(**job["budgets"])
    builtins = _builtins()
    protected = set(job["callables"]) | set(builtins) | set(EXCEPTIONS)
    tree = check_plan(job["code"], protected, budgets)
    channel = channel_factory()
    interpreter = Interpreter(budgets, METHODS, {**builtins, **EXCEPTIONS}, job["callables"], set(job["actions"]),
                              channel)
    channel.interpreter = interpreter
    old_limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old_limit, 20 * budgets.recursion + 2000))  # room for the interpreter's own frames
    try:
        interpreter.run(tree)
        status, error = "ok", None
    except BudgetExceeded as exc:
        status, error = "budget_exceeded", {"type": exc.kind, "message": str(exc), "line": exc.line}
    except PlanError as exc:
        status, error = "error", {"type": exc.type_name, "message": exc.message, "line": exc.line}
    except RecursionError:
        status, error = "budget_exceeded", {"type": "RecursionBudgetExceeded", "message": "the plan nested too "
                                            "deeply", "line": interpreter.line}
    except MemoryError:
        interpreter.globals.clear()  # let the plan's values go, so that the result can still be built
        status, error = "budget_exceeded", {"type": "MemoryBudgetExceeded", "message": "the plan ran out of its "
                                            f"memory budget ({budgets.memory_bytes} bytes)", "line": interpreter.line}
    except Exception as exc:  # a failure of the sandbox itself: still a result, never a crash
        status, error = "error", {"type": type(exc).__name__, "message": f"sandbox failure: {str(exc)[:200]}",
                                  "line": interpreter.line}
    finally:
        sys.setrecursionlimit(old_limit)
    if interpreter.exhausted is not None and status != "budget_exceeded":
        exc = interpreter.exhausted
        status, error = "budget_exceeded", {"type": exc.kind, "message": str(exc), "line": exc.line}
    return {"status": status, "error": error, "printed": "".join(interpreter.printed), "steps": interpreter.steps}


def _builtins() -> dict[str, object]:
    names = ("len", "min", "max", "abs", "round", "sum", "sorted", "enumerate", "zip", "list", "dict", "tuple",
             "str", "int", "float", "bool", "any", "all", "reversed", "isinstance", "range", "print")
    import builtins as py

    table = {name: getattr(py, name) for name in names}  # print is replaced by the interpreter's capture
    table["set"] = PlanSet  # insertion-ordered: iteration never depends on the hash seed
    table["math"] = MathNamespace()
    return table


def undefined_names(code: str, known: set[str]) -> list[str]:
    """Names a plan calls but neither defines nor receives (nor finds among the sandbox's builtins), in order.

    DAHLIA's parse_function (after Code as Policies) generates these helpers before the plan runs.
    """
    tree = ast.parse(code)
    defined = set(known) | set(_builtins()) | set(EXCEPTIONS)
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            defined.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            defined.add(node.id)
        elif isinstance(node, ast.arg):
            defined.add(node.arg)
    seen: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            name = node.func.id
            if name not in defined and name not in seen:
                seen.append(name)
    return seen
