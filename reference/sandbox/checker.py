"""The first check of a plan: parsed with `ast` and held against an allowlist before anything runs
(DAHLIA Sec. III-B/III-C; docs/sandbox.md, "The interpreter").

`check_plan` rejects, with the first problem and its line, every node type, name, attribute,
literal and form of call that is not on the lists below; `plan_builtins` is what a plan may call
besides its own functions and the provided callables; `undefined_names` finds the helpers a plan
calls without defining them (DAHLIA's parse_function generates those).
"""

from __future__ import annotations

import ast
import warnings

from reference.sandbox.budgets import Budgets
from reference.sandbox.values import MathNamespace, PlanSet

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
        tree = parse_quietly(code)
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


def parse_quietly(code: str) -> ast.Module:
    """``ast.parse`` with Python's compile-time warnings turned off: a plan line such as ``1if x else 2`` would
    otherwise write a SyntaxWarning to the host's stderr, once per line, as often as the plan likes."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ast.parse(code, mode="exec")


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


def plan_builtins() -> dict[str, object]:
    """The builtins a plan may call, by name (``print`` is replaced by the interpreter's capture)."""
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
    tree = parse_quietly(code)
    defined = set(known) | set(plan_builtins()) | set(EXCEPTIONS)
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
