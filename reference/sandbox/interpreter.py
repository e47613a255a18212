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
import sys
import time
from collections.abc import Callable

from reference.sandbox.budgets import Budgets
from reference.sandbox.calls import Calls, CapturedPrint, Provided
from reference.sandbox.checker import EXCEPTIONS, METHODS, check_plan, plan_builtins
from reference.sandbox.errors import MESSAGE_BYTES, Break, BudgetExceeded, Continue, PlanError, Return
from reference.sandbox.expressions import Expressions
from reference.sandbox.sizes import cut
from reference.sandbox.statements import Statements
from reference.sandbox.values import PlanSet

SIZED = (str, list, tuple, dict, PlanSet, range)


class Interpreter(Statements, Expressions, Calls):
    """One checked plan's evaluation: its counters and budget checks here; its statements, expressions and
    calls in the three parts it is made of (statements.py, expressions.py, calls.py)."""

    def __init__(self, budgets, methods: dict[type, frozenset[str]], builtins: dict[str, object],
                 callable_names: list[str], action_names: set[str], channel: Callable) -> None:
        self.budgets, self.methods = budgets, methods
        self.builtins = {**builtins, "print": CapturedPrint(self)}
        self.channel = channel
        self.callables = {name: Provided(self, name, name in action_names) for name in callable_names}
        self.steps, self.depth, self.action_count = 0, 0, 0
        self.exhausted: BudgetExceeded | None = None
        self.printed: list[str] = []
        self.printed_bytes = 0  # of the ASCII-escaped JSON form (reference.sandbox.sizes)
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

    # ----------------------------------------------------------------- Python's errors

    def guard(self, function: Callable, /, *args: object, **kwargs: object) -> object:
        """Run a Python operation for the plan, turning Python's own errors into PlanErrors."""
        try:
            return function(*args, **kwargs)
        except (BudgetExceeded, PlanError, Return, Break, Continue):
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
        status, error = "error", {"type": type(exc).__name__, "message": cut(f"sandbox failure: {str(exc)[:200]}", 300),
                                  "line": interpreter.line}
    finally:
        sys.setrecursionlimit(old_limit)
    if interpreter.exhausted is not None and status != "budget_exceeded":
        exc = interpreter.exhausted
        status, error = "budget_exceeded", {"type": exc.kind, "message": str(exc), "line": exc.line}
    return {"status": status, "error": error, "printed": "".join(interpreter.printed), "steps": interpreter.steps}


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
        return cut(text, MESSAGE_BYTES)
    return cut(str(exc)[:MESSAGE_BYTES], MESSAGE_BYTES)
