"""`run_plan`: check a plan, run it in its own process (or, as the fallback, in this one), and say what
happened as a `SandboxResult` (DAHLIA Sec. III-C; docs/sandbox.md)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field

from reference.sandbox import process
from reference.sandbox.budgets import Budgets
from reference.sandbox.checker import EXCEPTIONS, PlanRejected, check_plan, plan_builtins
from reference.sandbox.errors import MESSAGE_BYTES
from reference.sandbox.host import CallHost
from reference.sandbox.sizes import cut

STATUSES = ("ok", "rejected", "error", "budget_exceeded")
REASON_BYTES = 300


@dataclass
class SandboxResult:
    status: str  # "ok" | "rejected" | "error" | "budget_exceeded"
    error: dict | None  # {"type", "message", "line"}
    actions: list[dict] = field(default_factory=list)  # {"call", "args", "kwargs", "line", "ok"} per action call
    printed: str = ""
    steps: int = 0
    output: str = ""  # what the plan's process itself wrote to its stdout/stderr (capped; normally empty)
    isolation: str = "process"  # "process" (child under OS limits) or "in-process" (the fallback)
    host_cpu_seconds: float = 0.0  # host thread CPU spent on the plan outside the provided callables (the sandbox's)
    callable_cpu_seconds: float = 0.0  # host thread CPU inside the provided callables (the world's, the LLM's)
    # (both depend on the machine: not in as_dict)
    limits: dict = field(default_factory=dict)  # {"memory_bytes", "cpu_seconds"} in force where an inherited OS
    # limit was lower than the plan's budget; empty otherwise

    @property
    def reason(self) -> str:
        """One line: the status and, if any, the error or budget with its plan line."""
        if self.error is None:
            return self.status
        where = f" at line {self.error['line']}" if self.error.get("line") else ""
        text = f"{self.status}: {self.error['type']}{where}: {self.error['message']}"
        return cut(" ".join(text.split()), REASON_BYTES)

    def as_dict(self) -> dict:
        return {"status": self.status, "error": self.error, "actions": self.actions, "printed": self.printed,
                "steps": self.steps, "reason": self.reason, "limits": self.limits}


def run_plan(code: str, callables: Mapping[str, Callable], action_names: set[str] = frozenset(),
             budgets: Budgets = Budgets(), error_types: tuple[type[Exception], ...] = (),
             llm_meter=None, isolation: str = "process") -> SandboxResult:
    """Check and run a plan; ``callables`` are the API and LMP functions, ``action_names`` those that act.

    ``error_types`` are the exception types the callables raise on bad arguments
    (the API's typed errors): they become plan errors the plan may catch.
    ``llm_meter`` (a `PlanLLMMeter` the LMPs call through) is armed with
    the plan's LLM budget while it runs (if the caller armed it already, its
    count goes on). ``isolation`` is "process" (a child process under OS limits,
    where the platform has fork and AF_UNIX; otherwise the fallback) or
    "in-process" (the interpreter layer only).
    Whatever the plan does, this returns a SandboxResult; it never raises for the plan's sake.
    """
    builtins = plan_builtins()
    protected = set(callables) | set(builtins) | set(EXCEPTIONS)
    host = CallHost(callables, set(action_names), tuple(error_types), budgets.actions, float("inf"), budgets.seconds,
                    budgets.host_cpu_seconds)
    try:
        with host.spending():
            check_plan(code, protected, budgets)
    except PlanRejected as exc:
        return SandboxResult("rejected", {"type": "PlanRejected", "message": cut(str(exc), MESSAGE_BYTES),
                                          "line": exc.line}, isolation=isolation, host_cpu_seconds=host.cpu_spent)
    job = {"code": code, "budgets": asdict(budgets), "callables": sorted(callables), "actions": sorted(action_names)}
    arming = llm_meter is not None and not llm_meter.armed  # armed by the caller: its count goes on
    if arming:
        llm_meter.arm(budgets.llm_calls, budgets.llm_prompt_chars)
    try:
        outcome, isolation = process.run(job, host, budgets, isolation)
    finally:
        if arming:
            llm_meter.disarm()
    return SandboxResult(outcome["status"], outcome["error"], host.actions, outcome["printed"], outcome["steps"],
                         outcome.get("output", ""), isolation, host.cpu_spent - host.callable_cpu, host.callable_cpu,
                         outcome.get("limits", {}))
