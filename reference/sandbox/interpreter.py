"""The evaluator behind `reference.sandbox`: a small tree-walking interpreter for checked plans.

It evaluates only the node types `sandbox.check_plan` admits, and it is the only
thing that touches plan values: every node costs one step, every value it builds
is size-checked, every attribute is looked up in the (type, name) allowlist, and
every call goes to a plan function, an allowlisted builtin or a provided
callable. Plan-level exceptions are `PlanError`s; budget overruns are
`BudgetExceeded`, which a plan's ``try`` never catches: the first one is kept
(`Interpreter.exhausted`) and every later step raises it again, and a ``finally``
block does not run while a budget error (or any error that is not the plan's,
such as MemoryError) unwinds, so no ``finally: continue`` or ``return`` resumes.

Provided callables are reached through a channel (`Interpreter.channel`): a
function (name, args, kwargs, line) -> reply that is, in the process sandbox,
a message to the parent, which owns the world and the LLM
(`reference.sandbox.host`).
"""

from __future__ import annotations

import ast
import operator
import re
import sys
import time
from collections.abc import Callable

from reference.sandbox.budgets import Budgets
from reference.sandbox.checker import EXCEPTIONS, METHODS, check_plan, plan_builtins
from reference.sandbox.errors import MESSAGE_CHARS, BudgetExceeded, PlanError
from reference.sandbox.values import MathNamespace, Method, PlanSet


class _Break(Exception):
    pass


class _Continue(Exception):
    pass


class _Return(Exception):
    def __init__(self, value: object) -> None:
        self.value = value


BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
          ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow}
COMPARE = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
           ast.Gt: operator.gt, ast.GtE: operator.ge, ast.Is: operator.is_, ast.IsNot: operator.is_not,
           ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b}
UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_}
SIZED = (str, list, tuple, dict, PlanSet, range)
DICT_VIEWS = (type({}.keys()), type({}.items()))
WORK_BUILTINS = ("sorted", "min", "max", "sum", "set", "dict", "list", "tuple", "any", "all", "str")


class Provided:
    """An API or LMP callable as a plan sees it: every call goes through the interpreter's channel (to the
    parent process, which owns the callable), actions are counted, and the reply becomes a value, a PlanError
    the plan may catch, or a budget error it cannot."""

    def __init__(self, interpreter: Interpreter, name: str, is_action: bool) -> None:
        self.interpreter, self.name, self.is_action = interpreter, name, is_action

    def __repr__(self) -> str:
        return f"<function {self.name}>"

    def __call__(self, *args: object, **kwargs: object) -> object:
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

    def __init__(self, interpreter: Interpreter, name: str, node: ast.AST, scope: list[dict], defaults: list) -> None:
        self.interpreter, self.name, self.node, self.scope, self.defaults = interpreter, name, node, scope, defaults

    def __call__(self, *args: object, **kwargs: object) -> object:
        return self.interpreter.call_plan_function(self, list(args), kwargs, getattr(self.node, "lineno", None))

    def __repr__(self) -> str:
        return f"<function {self.name}>"


class CapturedPrint:
    """The plan's ``print``: whether called directly or passed as a value (a sort key), it writes to the capture."""

    def __init__(self, interpreter: Interpreter) -> None:
        self.interpreter = interpreter

    def __call__(self, *args: object, **kwargs: object) -> None:
        self.interpreter.print_values(args)

    def __repr__(self) -> str:
        return "<built-in function print>"


class Interpreter:
    def __init__(self, budgets, methods: dict[type, frozenset[str]], builtins: dict[str, object],
                 callable_names: list[str], action_names: set[str], channel: Callable) -> None:
        self.budgets, self.methods = budgets, methods
        self.builtins = {**builtins, "print": CapturedPrint(self)}
        self.channel = channel
        self.callables = {name: Provided(self, name, name in action_names) for name in callable_names}
        self.steps, self.depth, self.action_count = 0, 0, 0
        self.exhausted: BudgetExceeded | None = None
        self.printed: list[str] = []
        self.printed_chars = 0
        self.deadline = time.monotonic() + budgets.seconds
        self.globals: dict[str, object] = {}
        self.line: int | None = None

    # ----------------------------------------------------------------- budgets

    def exhaust(self, kind: str, message: str) -> BudgetExceeded:
        """The budget error to raise; the first one is kept, and every later step raises it again."""
        if self.exhausted is None:
            self.exhausted = BudgetExceeded(kind, message, self.line)
        return self.exhausted

    def tick(self, node: ast.AST) -> None:
        if self.exhausted is not None:
            raise self.exhausted
        self.line = getattr(node, "lineno", self.line)
        self.steps += 1
        if self.steps > self.budgets.steps:
            raise self.exhaust("StepBudgetExceeded", f"the plan ran more than {self.budgets.steps} steps")
        if self.steps % 1024 == 0 and time.monotonic() > self.deadline:
            raise self.exhaust("TimeBudgetExceeded", f"the plan ran longer than {self.budgets.seconds} s")

    def sized(self, value: object) -> object:
        if isinstance(value, SIZED):
            length = _length(value)
            if length > self.budgets.sequence:
                raise self.exhaust("SizeLimitExceeded", f"a {type(value).__name__} of {length} elements exceeds "
                                   f"{self.budgets.sequence}")
        if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > self.budgets.int_bits:
            raise self.exhaust("SizeLimitExceeded", f"an integer of more than {self.budgets.int_bits} bits")
        return value

    def too_big(self, what: str) -> BudgetExceeded:
        return self.exhaust("SizeLimitExceeded", f"{what} would exceed the plan's size limit")

    def _check_growth(self, op: type, left: object, right: object) -> None:
        """Refuse, before computing it, a product or power that would exceed the size caps."""
        cap, bits = self.budgets.sequence, self.budgets.int_bits
        if op is ast.Mult:
            for seq, times in ((left, right), (right, left)):
                if isinstance(seq, (str, list, tuple)) and isinstance(times, int) and len(seq) * max(times, 0) > cap:
                    raise self.too_big(f"a {type(seq).__name__} of {len(seq)} x {times} elements")
            if isinstance(left, int) and isinstance(right, int) and left.bit_length() + right.bit_length() > bits:
                raise self.too_big("an integer product")
        if op is ast.Pow and isinstance(left, int) and isinstance(right, int) and right > 0 and abs(left) > 1:
            if left.bit_length() * right > bits + right:
                raise self.too_big(f"{left} ** {right}")
        if op is ast.Add and isinstance(left, (str, list, tuple)) and isinstance(right, type(left)):
            if len(left) + len(right) > cap:
                raise self.too_big(f"a {type(left).__name__} of {len(left) + len(right)} elements")

    def text_size(self, value: object) -> int:
        """An upper estimate of len(str(value)), stopping once past the cap (so it costs at most O(cap))."""
        cap, total, stack = self.budgets.sequence, 0, [value]
        while stack and total <= cap:
            item = stack.pop()
            if isinstance(item, str):
                total += len(item) + 4
            elif isinstance(item, dict):
                stack.extend(item.keys())
                stack.extend(item.values())
                total += 2 * len(item) + 2
            elif isinstance(item, (list, tuple, PlanSet)):
                stack.extend(item)
                total += 2 * len(item) + 2
            else:
                total += 24
        return total

    def check_text(self, value: object) -> None:
        if not isinstance(value, (str, int, float, bool, type(None))) and self.text_size(value) > self.budgets.sequence:
            raise self.too_big("the text of this value")

    # ----------------------------------------------------------------- statements

    def run(self, tree: ast.Module) -> None:
        try:
            self.exec_block(tree.body, [self.globals])
        except (_Break, _Continue):
            raise PlanError("SyntaxError", "'break' or 'continue' outside a loop", self.line) from None
        except _Return:
            raise PlanError("SyntaxError", "'return' outside a function", self.line) from None
        if self.exhausted is not None:  # belt and braces: a budget error always ends the plan as one
            raise self.exhausted

    def exec_block(self, body: list[ast.stmt], scope: list[dict]) -> None:
        for stmt in body:
            self.exec_stmt(stmt, scope)

    def exec_stmt(self, node: ast.stmt, scope: list[dict]) -> None:
        self.tick(node)
        kind = type(node)
        if kind is ast.Expr:
            self.eval(node.value, scope)
        elif kind is ast.Assign:
            value = self.eval(node.value, scope)
            for target in node.targets:
                self.assign(target, value, scope)
        elif kind is ast.AugAssign:
            current = self.eval(_as_load(node.target), scope)
            self.assign(node.target, self.binary(type(node.op), current, self.eval(node.value, scope)), scope)
        elif kind is ast.If:
            self.exec_block(node.body if self.truth(self.eval(node.test, scope)) else node.orelse, scope)
        elif kind is ast.For:
            self.exec_for(node, scope)
        elif kind is ast.While:
            self.exec_while(node, scope)
        elif kind is ast.Break:
            raise _Break()
        elif kind is ast.Continue:
            raise _Continue()
        elif kind is ast.Pass:
            pass
        elif kind is ast.FunctionDef:
            defaults = [self.eval(d, scope) for d in node.args.defaults]
            scope[-1][node.name] = PlanFunction(self, node.name, node, scope, defaults)
        elif kind is ast.Return:
            raise _Return(None if node.value is None else self.eval(node.value, scope))
        elif kind is ast.Try:
            self.exec_try(node, scope)
        elif kind is ast.Raise:
            self.exec_raise(node, scope)
        elif kind is ast.Assert:
            if not self.truth(self.eval(node.test, scope)):
                message = "" if node.msg is None else self.eval(node.msg, scope)
                self.check_text(message)
                message = str(message)
                raise PlanError("AssertionError", message, node.lineno, AssertionError)
        else:  # check_plan admits nothing else
            raise PlanError("SyntaxError", f"{kind.__name__} is not supported", node.lineno)

    def loop_pass(self, body: list[ast.stmt], scope: list[dict]) -> bool:
        """One pass of a loop body; False when the plan broke out of the loop."""
        try:
            self.exec_block(body, scope)
        except _Break:
            return False
        except _Continue:
            pass
        return True

    def exec_for(self, node: ast.For, scope: list[dict]) -> None:
        for item in self.iterate(self.eval(node.iter, scope)):
            self.tick(node)
            self.assign(node.target, item, scope)
            if not self.loop_pass(node.body, scope):
                return
        self.exec_block(node.orelse, scope)

    def exec_while(self, node: ast.While, scope: list[dict]) -> None:
        while self.truth(self.eval(node.test, scope)):
            self.tick(node)
            if not self.loop_pass(node.body, scope):
                return
        self.exec_block(node.orelse, scope)

    def exec_try(self, node: ast.Try, scope: list[dict]) -> None:
        """try/except/else/finally; ``finally`` runs on the plan's own control flow and errors only.

        A budget error (or an error of the machine, MemoryError, RecursionError) unwinds past every
        ``finally``: running it could ``continue`` or ``return`` and so resume the plan."""
        try:
            try:
                self.exec_block(node.body, scope)
            except PlanError as error:  # never BudgetExceeded, _Break, _Continue or _Return
                for handler in node.handlers:
                    wanted = Exception if handler.type is None else self.builtins[handler.type.id]
                    if issubclass(error.exception_type, wanted):
                        if handler.name:
                            scope[-1][handler.name] = f"{error.type_name}: {error.message}"  # a plan sees only text
                        self.exec_block(handler.body, scope)
                        break
                else:
                    raise
            else:
                self.exec_block(node.orelse, scope)
        except (PlanError, _Break, _Continue, _Return):
            self.exec_block(node.finalbody, scope)
            raise
        self.exec_block(node.finalbody, scope)

    def exec_raise(self, node: ast.Raise, scope: list[dict]) -> None:
        exc = node.exc
        if isinstance(exc, ast.Call) and isinstance(exc.func, ast.Name) and exc.func.id in _exception_names(self.builtins):
            cls = self.builtins[exc.func.id]
            values = [self.eval(a, scope) for a in exc.args]
            for value in values:
                self.check_text(value)  # str() of a shared DAG is native work: bound it first
            message = " ".join(str(v) for v in values)
            raise PlanError(cls.__name__, message, node.lineno, cls)
        if isinstance(exc, ast.Name) and exc.id in _exception_names(self.builtins):
            cls = self.builtins[exc.id]
            raise PlanError(cls.__name__, "", node.lineno, cls)
        raise PlanError("TypeError", "a plan may raise only Exception, ValueError, ... by name", node.lineno, TypeError)

    def assign(self, target: ast.AST, value: object, scope: list[dict]) -> None:
        if isinstance(target, ast.Name):
            scope[-1][target.id] = value
        elif isinstance(target, (ast.Tuple, ast.List)):
            items = list(self.iterate(value))
            if len(items) != len(target.elts):
                raise PlanError("ValueError", f"cannot unpack {len(items)} values into {len(target.elts)}",
                                self.line, ValueError)
            for element, item in zip(target.elts, items):
                self.assign(element, item, scope)
        elif isinstance(target, ast.Subscript):
            container = self.eval(target.value, scope)
            if not isinstance(container, (list, dict)):
                raise PlanError("TypeError", f"{type(container).__name__} does not support item assignment",
                                self.line, TypeError)
            self.guard(operator.setitem, container, self.subscript_key(target.slice, scope), value)
            self.sized(container)
        else:
            raise PlanError("SyntaxError", "cannot assign to this", self.line)

    # ----------------------------------------------------------------- expressions

    def eval(self, node: ast.expr, scope: list[dict]) -> object:
        self.tick(node)
        kind = type(node)
        if kind is ast.Constant:
            return node.value
        if kind is ast.Name:
            return self.lookup(node.id, scope)
        if kind is ast.BinOp:
            return self.binary(type(node.op), self.eval(node.left, scope), self.eval(node.right, scope))
        if kind is ast.UnaryOp:
            return self.guard(UNARY[type(node.op)], self.eval(node.operand, scope))
        if kind is ast.BoolOp:
            is_and = isinstance(node.op, ast.And)
            value = None
            for operand in node.values:
                value = self.eval(operand, scope)
                if self.truth(value) != is_and:
                    return value
            return value
        if kind is ast.Compare:
            left = self.eval(node.left, scope)
            for op, comparator in zip(node.ops, node.comparators):
                right = self.eval(comparator, scope)
                for operand in (left, right):
                    if _nested(operand):
                        self.check_text(operand)  # comparing nested containers is native work: bound it
                if not self.truth(self.guard(COMPARE[type(op)], left, right)):
                    return False
                left = right
            return True
        if kind is ast.IfExp:
            return self.eval(node.body if self.truth(self.eval(node.test, scope)) else node.orelse, scope)
        if kind is ast.Call:
            return self.call(node, scope)
        if kind is ast.Attribute:
            return self.attribute(self.eval(node.value, scope), node.attr)
        if kind is ast.Subscript:
            return self.sized(self.guard(operator.getitem, self.eval(node.value, scope),
                                         self.subscript_key(node.slice, scope)))
        if kind is ast.List:
            return self.sized([self.eval(e, scope) for e in node.elts])
        if kind is ast.Tuple:
            return self.sized(tuple(self.eval(e, scope) for e in node.elts))
        if kind is ast.Set:
            return self.sized(self.guard(PlanSet, [self.eval(e, scope) for e in node.elts]))
        if kind is ast.Dict:
            return self.sized(self.guard(dict, [(self.eval(k, scope), self.eval(v, scope))
                                                for k, v in zip(node.keys, node.values)]))
        if kind in (ast.ListComp, ast.SetComp, ast.GeneratorExp, ast.DictComp):
            return self.comprehension(node, scope)
        if kind is ast.Lambda:
            return PlanFunction(self, "<lambda>", node, scope, [self.eval(d, scope) for d in node.args.defaults])
        if kind is ast.JoinedStr:
            return self.sized("".join(self.eval(v, scope) for v in node.values))
        if kind is ast.FormattedValue:
            return self.formatted(node, scope)
        raise PlanError("SyntaxError", f"{kind.__name__} is not supported", self.line)

    def lookup(self, name: str, scope: list[dict]) -> object:
        for frame in reversed(scope):
            if name in frame:
                return frame[name]
        if name in self.callables:
            return self.callables[name]
        if name in self.builtins:
            return self.builtins[name]
        raise PlanError("NameError", f"name {name!r} is not defined", self.line, NameError)

    def binary(self, op: type, left: object, right: object) -> object:
        if op is ast.Mod and isinstance(left, str):
            raise PlanError("TypeError", "%-formatting is not available in a plan; use an f-string", self.line, TypeError)
        self._check_growth(op, left, right)
        if op is ast.Sub and (isinstance(left, DICT_VIEWS) or isinstance(right, DICT_VIEWS)):
            left, right = self.guard(PlanSet, left), self.guard(PlanSet, right)  # keep set results insertion-ordered
        return self.sized(self.guard(BINARY[op], left, right))

    def truth(self, value: object) -> bool:
        return self.guard(bool, value)

    def iterate(self, value: object) -> list:
        """The items of an iterable value, at most the sequence cap of them."""
        if isinstance(value, PlanFunction) or callable(value):
            raise PlanError("TypeError", f"{type(value).__name__} object is not iterable", self.line, TypeError)
        iterator = self.guard(iter, value)
        items = []
        for item in iterator:  # only plain data and builtin iterators over it reach here
            items.append(item)
            if len(items) > self.budgets.sequence:
                raise self.too_big("iterating this value")
        return items

    def subscript_key(self, node: ast.AST, scope: list[dict]) -> object:
        if isinstance(node, ast.Slice):
            parts = [None if p is None else self.eval(p, scope) for p in (node.lower, node.upper, node.step)]
            return slice(*parts)
        return self.eval(node, scope)

    def attribute(self, obj: object, name: str) -> object:
        if isinstance(obj, MathNamespace):
            if name in MathNamespace.members:
                return MathNamespace.members[name]
        elif name in self.methods.get(type(obj), ()):
            return Method(obj, name, getattr(obj, name))
        raise PlanError("AttributeError", f"{type(obj).__name__} object has no attribute {name!r} a plan may use",
                        self.line, AttributeError)

    def formatted(self, node: ast.FormattedValue, scope: list[dict]) -> str:
        value = self.eval(node.value, scope)
        if node.conversion == ord("r"):
            self.check_text(value)
            value = repr(value)
        elif node.conversion in (ord("s"), ord("a")):
            self.check_text(value)
            value = str(value)
        spec = "" if node.format_spec is None else self.eval(node.format_spec, scope)
        if spec and not _plain_spec(spec):
            raise PlanError("ValueError", f"format spec {spec!r} is not allowed (width at most 99)", self.line, ValueError)
        self.check_text(value)
        if not isinstance(value, (str, int, float, bool, type(None), list, tuple, dict)):
            value = repr(value)
        return self.guard(format, value, spec)

    def comprehension(self, node: ast.AST, scope: list[dict]) -> object:
        inner = [*scope, {}]  # a comprehension has its own scope; it reads enclosing names
        results: list = []

        def walk(generators: list[ast.comprehension]) -> None:
            if not generators:
                if isinstance(node, ast.DictComp):
                    results.append((self.eval(node.key, inner), self.eval(node.value, inner)))
                else:
                    results.append(self.eval(node.elt, inner))
                if len(results) > self.budgets.sequence:
                    self.sized(range(len(results)))
                return
            first, rest = generators[0], generators[1:]
            for item in self.iterate(self.eval(first.iter, inner)):
                self.tick(first)
                self.assign(first.target, item, inner)
                if all(self.truth(self.eval(cond, inner)) for cond in first.ifs):
                    walk(rest)

        walk(node.generators)
        if isinstance(node, ast.DictComp):
            return self.guard(dict, results)
        if isinstance(node, ast.SetComp):
            return self.guard(PlanSet, results)
        return results  # a generator expression is evaluated eagerly into a list

    # ----------------------------------------------------------------- calls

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
        if isinstance(function, Method):
            self.sized(function.__self__)  # a mutating method may have grown its object
        return result

    def print_values(self, args: tuple | list) -> None:
        for a in args:
            self.check_text(a)
        text = " ".join(str(a) for a in args) + "\n"
        self.printed_chars += len(text)
        if self.printed_chars > self.budgets.printed:
            raise self.exhaust("SizeLimitExceeded", f"the plan printed more than {self.budgets.printed} characters")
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
        except _Return as ret:
            return ret.value
        finally:
            self.depth -= 1

    def guard(self, function: Callable, *args: object, **kwargs: object) -> object:
        """Run a Python operation for the plan, turning Python's own errors into PlanErrors."""
        try:
            return function(*args, **kwargs)
        except (BudgetExceeded, PlanError, _Return, _Break, _Continue):
            raise
        except RecursionError:
            raise self.exhaust("RecursionBudgetExceeded", "the plan nested too deeply") from None
        except MemoryError:
            raise self.exhaust("MemoryBudgetExceeded", "the plan ran out of its memory budget") from None
        except (ArithmeticError, LookupError, TypeError, ValueError, AttributeError, RuntimeError) as exc:
            raise PlanError(type(exc).__name__, _message(exc), self.line, type(exc)) from None
        except Exception as exc:  # anything else a builtin raises is still the plan's error, never a crash
            raise PlanError(type(exc).__name__, _message(exc), self.line, Exception) from None


def execute(job: dict, channel_factory) -> dict:
    """Run a checked plan (in the child process, or in-process as the fallback): the outcome as plain data.

    Every exception becomes an outcome: the plan's errors, budget errors, and the
    machine's own (MemoryError, RecursionError, an interpreter failure)."""
    budgets = Budgets(**job["budgets"])
    builtins = plan_builtins()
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


def _nested(value: object) -> bool:
    """A list/tuple/set/dict whose first element is itself a container."""
    if isinstance(value, dict):
        value = list(value.values())[:1]
    elif isinstance(value, PlanSet):
        value = list(value)[:1]
    return isinstance(value, (list, tuple)) and bool(value) and isinstance(value[0], (list, tuple, dict, PlanSet))


def _length(value: object) -> int:
    """len() that cannot overflow: a range of more than sys.maxsize items has a length too."""
    if isinstance(value, range):
        return max(0, (value.stop - value.start + value.step - (1 if value.step > 0 else -1)) // value.step)
    return len(value)


def _message(exc: BaseException) -> str:
    """str(exc), bounded: a KeyError's message is the repr of its key, which may be big."""
    if isinstance(exc, KeyError) and exc.args:
        key = exc.args[0]
        text = repr(key) if isinstance(key, (str, int, float, bool, type(None))) else f"<a {type(key).__name__} key>"
        return text[:MESSAGE_CHARS]
    return str(exc)[:MESSAGE_CHARS]


def _as_load(target: ast.AST) -> ast.AST:
    copy = ast.parse(ast.unparse(target), mode="eval").body
    ast.copy_location(copy, target)
    return copy


def _exception_names(builtins: dict) -> set[str]:
    return {n for n, v in builtins.items() if isinstance(v, type) and issubclass(v, BaseException)}


def _plain_spec(spec: str) -> bool:
    match = re.fullmatch(r"[<>^=]?[+\- ]?0?(\d{0,2})(,)?(\.\d{1,2})?[bdeEfFgGnosxX%]?", spec)
    return match is not None
