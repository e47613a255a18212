"""The parent's side of a plan run: it owns the world, the API callables and the LLM (docs/sandbox.md).

A plan's child process never holds a provided callable: each call is a message
(name, tagged arguments, plan line) that `CallHost.call` executes here and
answers with a value, an error the plan may catch, or a budget error that ends
the plan. The action log and the LLM budget live here too, so they survive
whatever happens to the child, and the world changes only through completed
calls: a child killed mid-way leaves the world as after its last completed one.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping

from reference.sandbox.wire import plain

LOGGED_ARGUMENT_CHARS = 1_000  # an action's logged arguments beyond this are summarised, not echoed
MESSAGE_CHARS = 500  # error messages coming back from a callable are cut to this


class CallBudgetExceeded(BaseException):
    """Raised by a provided callable (e.g. an LMP's LLM meter) when a per-plan budget is spent.

    A BaseException so that no ``except Exception`` of a callable swallows it; the
    plan sees it as a budget error, which it cannot catch either."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


class CallHost:
    """Executes the plan's calls of provided callables, logs actions, enforces actions and the deadline."""

    def __init__(self, callables: Mapping[str, Callable], action_names: set[str], error_types: tuple[type, ...],
                 max_actions: int, deadline: float, seconds: float) -> None:
        self.callables, self.action_names, self.error_types = dict(callables), set(action_names), error_types
        self.max_actions, self.deadline, self.seconds = max_actions, deadline, seconds
        self.actions: list[dict] = []

    def call(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        """One call: ("ret", value) | ("err", type name, message, "TypeError" | "Exception") | ("budget", kind, message)."""
        function = self.callables.get(name)
        if function is None:
            return ("err", "NameError", f"name {name!r} is not provided", "Exception")
        entry = None
        if name in self.action_names:
            if len(self.actions) >= self.max_actions:
                return ("budget", "ActionBudgetExceeded", f"the plan called more than {self.max_actions} actions")
            entry = {"call": name, "args": _logged(list(args)), "kwargs": _logged(kwargs), "line": line, "ok": True}
            self.actions.append(entry)
        try:
            reply = ("ret", function(*args, **kwargs))
        except CallBudgetExceeded as exc:
            reply = ("budget", exc.kind, _cut(str(exc)))
        except self.error_types as exc:
            reply = ("err", type(exc).__name__, _cut(str(exc)), "Exception")
        except TypeError as exc:
            reply = ("err", "TypeError", _cut(f"{name}(): {exc}"), "TypeError")
        except (RecursionError, MemoryError) as exc:  # a callable drowned in its arguments: still a clean result
            reply = ("err", type(exc).__name__, f"{name}() failed: {type(exc).__name__}", "Exception")
        except Exception as exc:  # a callable's own failure: a clean plan error, never a crash of the run
            reply = ("err", type(exc).__name__, _cut(f"{name}() failed: {exc}"), "Exception")
        if entry is not None and reply[0] != "ret":
            entry["ok"] = False
        if reply[0] != "budget" and time.monotonic() > self.deadline:
            return ("budget", "TimeBudgetExceeded", f"the plan ran longer than {self.seconds} s")
        return reply


def _logged(value: object) -> object:
    data = plain(value)
    text = repr(data)
    if len(text) <= LOGGED_ARGUMENT_CHARS:
        return data
    return f"<{len(text)} characters, not logged: {text[:80]}...>"


def _cut(text: str) -> str:
    text = text if len(text) <= MESSAGE_CHARS else text[:MESSAGE_CHARS - 3] + "..."
    return text
