"""What ends or unwinds a plan: its own errors, which it may catch, and budget errors, which it cannot."""

from __future__ import annotations

from reference.sandbox.sizes import cut

MESSAGE_BYTES = 500  # every error message is cut to this many bytes (a KeyError of a huge key stays one short line)


class BudgetExceeded(BaseException):
    """A budget ran out. Derives from BaseException so no handler of the interpreter's own can swallow it."""

    def __init__(self, kind: str, message: str, line: int | None) -> None:
        super().__init__(message)
        self.kind, self.line = kind, line


class PlanError(Exception):
    """An error of the plan: what Python would have raised, as (type name, message, line)."""

    def __init__(self, type_name: str, message: str, line: int | None, exception_type: type | None = None) -> None:
        message = cut(message, MESSAGE_BYTES)
        super().__init__(message)
        self.type_name, self.message, self.line = type_name, message, line
        self.exception_type = exception_type or Exception


# The plan's own control flow, as exceptions inside the interpreter; a plan never sees them.

class Break(Exception):
    """``break``: caught by the innermost loop."""


class Continue(Exception):
    """``continue``: caught by the innermost loop."""


class Return(Exception):
    """``return value``: caught by the call of the plan function."""

    def __init__(self, value: object) -> None:
        self.value = value
