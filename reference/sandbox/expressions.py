"""The expressions of a checked plan: names, operators, comparisons, containers, comprehensions,
attributes, subscripts and f-strings (docs/sandbox.md, "The interpreter").

`Expressions` is one of the three parts of `reference.sandbox.interpreter.Interpreter`. Every value it
builds passes the size check (``sized``), and every Python operation runs under ``guard``, so that
Python's own errors become the plan's.
"""

from __future__ import annotations

import ast
import operator
import re

from reference.sandbox.calls import PlanFunction
from reference.sandbox.errors import PlanError
from reference.sandbox.values import MathNamespace, Method, PlanSet

BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
          ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow}
COMPARE = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
           ast.Gt: operator.gt, ast.GtE: operator.ge, ast.Is: operator.is_, ast.IsNot: operator.is_not,
           ast.In: lambda a, b: a in b, ast.NotIn: lambda a, b: a not in b}
UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_}
DICT_VIEWS = (type({}.keys()), type({}.items()))


class Expressions:
    """The expression part of `reference.sandbox.interpreter.Interpreter`, which it reaches through ``self``."""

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


def _nested(value: object) -> bool:
    """A list/tuple/set/dict whose first element is itself a container."""
    if isinstance(value, dict):
        value = list(value.values())[:1]
    elif isinstance(value, PlanSet):
        value = list(value)[:1]
    return isinstance(value, (list, tuple)) and bool(value) and isinstance(value[0], (list, tuple, dict, PlanSet))


def _plain_spec(spec: str) -> bool:
    match = re.fullmatch(r"[<>^=]?[+\- ]?0?(\d{0,2})(,)?(\.\d{1,2})?[bdeEfFgGnosxX%]?", spec)
    return match is not None
