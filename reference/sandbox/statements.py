"""The statements of a checked plan: blocks, assignment, ``if`` / ``for`` / ``while``, ``try``, ``raise``,
``assert``, function definitions (docs/sandbox.md, "The interpreter").

`Statements` is one of the three parts of `reference.sandbox.interpreter.Interpreter`; it uses the
others' ``eval``, ``iterate``, ``guard`` and budget checks through ``self``.
"""

from __future__ import annotations

import ast
import operator

from reference.sandbox.calls import PlanFunction
from reference.sandbox.errors import Break, Continue, PlanError, Return


class Statements:
    """The statement part of `reference.sandbox.interpreter.Interpreter`, which it reaches through ``self``."""

    def run(self, tree: ast.Module) -> None:
        try:
            self.exec_block(tree.body, [self.globals])
        except (Break, Continue):
            raise PlanError("SyntaxError", "'break' or 'continue' outside a loop", self.line) from None
        except Return:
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
            raise Break()
        elif kind is ast.Continue:
            raise Continue()
        elif kind is ast.Pass:
            pass
        elif kind is ast.FunctionDef:
            defaults = [self.eval(d, scope) for d in node.args.defaults]
            scope[-1][node.name] = PlanFunction(self, node.name, node, scope, defaults)
        elif kind is ast.Return:
            raise Return(None if node.value is None else self.eval(node.value, scope))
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
        except Break:
            return False
        except Continue:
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
            except PlanError as error:  # never BudgetExceeded, Break, Continue or Return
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
        except (PlanError, Break, Continue, Return):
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


def _as_load(target: ast.AST) -> ast.AST:
    copy = ast.parse(ast.unparse(target), mode="eval").body
    ast.copy_location(copy, target)
    return copy


def _exception_names(builtins: dict) -> set[str]:
    return {n for n, v in builtins.items() if isinstance(v, type) and issubclass(v, BaseException)}
