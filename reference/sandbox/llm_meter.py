"""The per-plan LLM budget: how many LLM requests a plan's LMP calls may make, and how many prompt characters.

The LLM stays in the parent process (`reference.sandbox.host`); LMPs call it
through `PlanLLMMeter`, which `run_plan` arms for the length of one plan, unless
its caller armed it already: DAHLIA arms it before generating the plan's helpers
(parse_function), so that those requests are the plan's too. Outside a plan (the
planner, the reporter) the meter only passes through.
"""

from __future__ import annotations

from reference.sandbox.host import CallBudgetExceeded


class PlanLLMMeter:
    """Wraps an LLM; while armed, refuses a request beyond the plan's call or prompt-character budget."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.limits: tuple[int, int] | None = None
        self.calls = self.prompt_chars = 0

    def arm(self, max_calls: int, max_prompt_chars: int) -> None:
        self.limits, self.calls, self.prompt_chars = (max_calls, max_prompt_chars), 0, 0

    def disarm(self) -> None:
        self.limits = None

    @property
    def armed(self) -> bool:
        return self.limits is not None

    def complete(self, request):
        if self.limits is not None:
            max_calls, max_chars = self.limits
            chars = sum(len(m.content) for m in request.messages)
            if self.calls + 1 > max_calls:
                raise CallBudgetExceeded("LLMBudgetExceeded", f"the plan made more than {max_calls} LLM requests")
            if self.prompt_chars + chars > max_chars:
                raise CallBudgetExceeded("LLMBudgetExceeded", f"the plan's LLM requests exceed {max_chars} prompt "
                                                              "characters")
            self.calls += 1
            self.prompt_chars += chars
        return self.inner.complete(request)
