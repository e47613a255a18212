"""Calls in a checked plan: to the plan's own functions, to allowlisted builtins and methods, and to the
provided API and LMP callables, which live in the host (docs/sandbox.md, "The interpreter").

`Calls` is one of the three parts of `reference.sandbox.interpreter.Interpreter`; `Provided`,
`PlanFunction` and `CapturedPrint` are the callables a plan holds as values.
"""

from __future__ import annotations

import ast
from collections.abc import Callable

from reference.sandbox.errors import PlanError, Return
from reference.sandbox.sizes import text_bytes
from reference.sandbox.values import Method, stable_iterator

WORK_BUILTINS = ("sorted", "min", "max", "sum", "set", "dict", "list", "tuple", "any", "all", "str")
ITERATOR_BUILTINS = ("reversed", "enumerate", "zip")  # their iterators' own reprs hold an address


class Provided:
    """An API or LMP callable as a plan sees it: every call goes through the interpreter's channel (to the
    parent process, which owns the callable), actions are counted, and the reply becomes a value, a PlanError
    the plan may catch, or a budget error it cannot."""

    def __init__(self, interpreter: Calls, name: str, is_action: bool) -> None:
        self.interpreter, self.name, self.is_action = interpreter, name, is_action

    def __repr__(self) -> str:
        return f"<function {self.name}>"

    def __call__(self, /, *args: object, **kwargs: object) -> object:
        interp = self.interpreter
        if self.is_action:
            if interp.action_count >= interp.budgets.actions:
                raise interp.exhaust("ActionBudgetExceeded", f"the plan called more than {interp.budgets.actions} "
                                     "actions")
            interp.action_count += 1
        reply = interp.channel(self.name, list(args), kwargs, interp.line)
        if reply[0] == "ret":
            return reply[1]
        if reply[0] == "budget":
            raise interp.exhaust(reply[1], reply[2])
        _, type_name, message, catch = reply
        raise PlanError(type_name, message, interp.line, TypeError if catch == "TypeError" else Exception)


class PlanFunction:
    """A function (or lambda) the plan defined; callable from builtins such as sorted(key=...)."""

    def __init__(self, interpreter: Calls, name: str, node: ast.AST, scope: list[dict], defaults: list) -> None:
        self.interpreter, self.name, self.node, self.scope, self.defaults = interpreter, name, node, scope, defaults

    def __call__(self, /, *args: object, **kwargs: object) -> object:
        return self.interpreter.call_plan_function(self, list(args), kwargs, getattr(self.node, "lineno", None))

    def __repr__(self) -> str:
        return f"<function {self.name}>"


class CapturedPrint:
    """The plan's ``print``: whether called directly or passed as a value (a sort key), it writes to the capture."""

    def __init__(self, interpreter: Calls) -> None:
        self.interpreter = interpreter

    def __call__(self, /, *args: object, **kwargs: object) -> None:
        self.interpreter.print_values(args)

    def __repr__(self) -> str:
        return "<built-in function print>"


class Calls:
    """The call part of `reference.sandbox.interpreter.Interpreter`, which it reaches through ``self``."""

    def call(self, node: ast.Call, scope: list[dict]) -> object:
        function = self.eval(node.func, scope)
        args = [self.eval(a, scope) for a in node.args]
        kwargs = {k.arg: self.eval(k.value, scope) for k in node.keywords}
        self.line = node.lineno
        if isinstance(function, (PlanFunction, Provided)):
            return function(*args, **kwargs)
        if isinstance(function, CapturedPrint):
            self.print_values(args)
            return None
        if function is self.builtins.get("range"):
            return self.sized(self.guard(range, *args))
        if function is self.builtins.get("sum") and (len(args) > 1 or kwargs):
            raise PlanError("TypeError", "sum() takes one list of numbers in a plan", node.lineno, TypeError)
        if any(function is self.builtins.get(name) for name in WORK_BUILTINS):
            for a in [*args, *kwargs.values()]:
                self.check_text(a)  # bounds the native work of one call (sorting nested lists, str of a big dict)
        if isinstance(function, Method) and function.__name__ in ("join", "replace"):
            self.check_string_method(function, args)
        if isinstance(function, Method) and function.__name__ in ("sort", "index", "count", "remove"):
            self.check_text(function.__self__)  # comparing long strings or nested items is native work: bound it
        result = self.sized(self.guard(function, *args, **kwargs))
        if any(function is self.builtins.get(name) for name in ITERATOR_BUILTINS):
            return stable_iterator(result)
        if isinstance(function, Method):
            self.sized(function.__self__)  # a mutating method may have grown its object
        return result

    def print_values(self, args: tuple | list) -> None:
        for a in args:
            self.check_text(a)
        text = " ".join(str(a) for a in args) + "\n"
        self.printed_bytes += text_bytes(text)
        if self.printed_bytes > self.budgets.printed:
            raise self.exhaust("SizeLimitExceeded", f"the plan printed more than {self.budgets.printed} bytes")
        self.printed.append(text)

    def check_string_method(self, method: Callable, args: list) -> None:
        target = getattr(method, "__self__", None)
        if not isinstance(target, str):
            return
        if method.__name__ == "join" and args:
            items = self.iterate(args[0])
            if sum(len(x) if isinstance(x, str) else 0 for x in items) + len(target) * len(items) > self.budgets.sequence:
                raise self.too_big("this join")
        if method.__name__ == "replace" and len(args) >= 2 and all(isinstance(a, str) for a in args[:2]):
            count = target.count(args[0]) if args[0] else len(target) + 1
            if len(target) + count * len(args[1]) > self.budgets.sequence:
                raise self.too_big("this replace")

    def call_plan_function(self, fn: PlanFunction, args: list, kwargs: dict, line: int | None) -> object:
        params = [a.arg for a in fn.node.args.args]
        if len(args) > len(params):
            raise PlanError("TypeError", f"{fn.name}() takes {len(params)} arguments, got {len(args)}", self.line, TypeError)
        frame: dict[str, object] = dict(zip(params, args))
        for name, value in kwargs.items():
            if name not in params or name in frame:
                raise PlanError("TypeError", f"{fn.name}() got an unexpected or repeated argument {name!r}",
                                self.line, TypeError)
            frame[name] = value
        for name, default in zip(params[len(params) - len(fn.defaults):], fn.defaults):
            frame.setdefault(name, default)
        missing = [p for p in params if p not in frame]
        if missing:
            raise PlanError("TypeError", f"{fn.name}() is missing argument {missing[0]!r}", self.line, TypeError)
        self.depth += 1
        if self.depth > self.budgets.recursion:
            self.depth -= 1
            raise self.exhaust("RecursionBudgetExceeded", f"plan calls nested deeper than {self.budgets.recursion}")
        try:
            if isinstance(fn.node, ast.Lambda):
                return self.eval(fn.node.body, [*fn.scope, frame])
            self.exec_block(fn.node.body, [*fn.scope, frame])
            return None
        except Return as ret:
            return ret.value
        finally:
            self.depth -= 1
