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
from contextlib import contextmanager

from reference.sandbox.errors import MESSAGE_BYTES
from reference.sandbox.sizes import cut, json_bytes
from reference.sandbox.wire import plain

LOGGED_ARGUMENT_BYTES = 1_000  # an action's logged arguments beyond this (as ASCII-escaped JSON) are summarised


class CallBudgetExceeded(BaseException):
    """Raised by a provided callable (e.g. an LMP's LLM meter) when a per-plan budget is spent.

    A BaseException so that no ``except Exception`` of a callable swallows it; the
    plan sees it as a budget error, which it cannot catch either."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


class HostBudgetExceeded(Exception):
    """The host's own limits for a plan (its deadline, its CPU) ran out while it worked for the plan."""

    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


class CallHost:
    """Executes the plan's calls of provided callables, logs actions, enforces actions, the deadline and the
    host's CPU budget: ``cpu_spent`` is the thread CPU the host has spent on this plan (``spending`` adds to it),
    the provided callables' own CPU included; ``callable_cpu`` is that part alone."""

    def __init__(self, callables: Mapping[str, Callable], action_names: set[str], error_types: tuple[type, ...],
                 max_actions: int, deadline: float, seconds: float, cpu_seconds: float = float("inf")) -> None:
        self.callables, self.action_names, self.error_types = dict(callables), set(action_names), error_types
        self.max_actions, self.deadline, self.seconds = max_actions, deadline, seconds
        self.cpu_seconds, self.cpu_spent, self.cpu_since = cpu_seconds, 0.0, None
        self.callable_cpu = 0.0  # the part of cpu_spent inside the provided callables (the world's, the LLM's)
        self.actions: list[dict] = []

    @contextmanager
    def spending(self):
        """Count the host's thread CPU inside the block as the plan's (nested blocks count once)."""
        if self.cpu_since is not None:
            yield
            return
        self.cpu_since = time.thread_time()
        try:
            yield
        finally:
            self.cpu_spent += time.thread_time() - self.cpu_since
            self.cpu_since = None

    def spent(self) -> float:
        """The host CPU spent on the plan so far, the running block included."""
        running = 0.0 if self.cpu_since is None else time.thread_time() - self.cpu_since
        return self.cpu_spent + running

    def check(self) -> None:
        """Raise HostBudgetExceeded when the deadline has passed or the host's CPU budget is spent."""
        if time.monotonic() > self.deadline:
            raise HostBudgetExceeded("TimeBudgetExceeded", f"the plan ran longer than {self.seconds} s")
        if self.spent() > self.cpu_seconds:
            raise HostBudgetExceeded("HostCpuBudgetExceeded", f"the host spent more than {self.cpu_seconds} s of "
                                     "CPU on the plan")

    def call(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        """One call: ("ret", value) | ("err", type name, message, "TypeError" | "Exception")
        | ("budget", kind, message). Its CPU is the plan's host CPU; the callable's own part of it is also
        counted in ``callable_cpu``."""
        with self.spending():
            return self._call(name, args, kwargs, line)

    def _call(self, name: str, args: list, kwargs: dict, line: int | None) -> tuple:
        function = self.callables.get(name)
        if function is None:
            return ("err", "NameError", _cut(f"name {name!r} is not provided"), "Exception")
        entry = None
        if name in self.action_names:
            if len(self.actions) >= self.max_actions:
                return ("budget", "ActionBudgetExceeded", f"the plan called more than {self.max_actions} actions")
            entry = {"call": name, "args": _logged(list(args)), "kwargs": _logged(kwargs), "line": line, "ok": True}
            self.actions.append(entry)
        started = time.thread_time()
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
        self.callable_cpu += time.thread_time() - started
        if entry is not None and reply[0] != "ret":
            entry["ok"] = False
        if reply[0] != "budget":
            try:
                self.check()
            except HostBudgetExceeded as exc:
                return ("budget", exc.kind, str(exc))
        return reply


def _logged(value: object) -> object:
    data = plain(value)
    size = json_bytes(data)
    if size <= LOGGED_ARGUMENT_BYTES:
        return data
    return f"<{size} bytes, not logged: {cut(repr(data), 80)}>"


def _cut(text: str) -> str:
    return cut(text, MESSAGE_BYTES)
