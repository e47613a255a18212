"""Which LLM answers the project's parsers can read: per purpose, parsed or rejected with the reason.

`audit(records)` runs each recorded answer through the parser its purpose's caller uses (the same
function, not a copy) and says whether the caller got a usable value from it:

| purpose | parser | usable when |
| --- | --- | --- |
| plan | `parse_plan` | at least one subtask line |
| alternatives | `parse_alternatives` | at least one alternative plan |
| propose_actions | `parse_action` | a script line |
| future | `parse_future` | a count (script lines, or DONE) |
| cot_plan, program, program_replan | `parse_script_plan` | at least one action step |
| code_plan, parse_function | `extract_code` + `ast.parse` | code that compiles (and, for parse_function, defines a function) |
| parse_obj_name, parse_position | `extract_code` + `ast.literal_eval` | a Python literal |
| parse_completion, report | `parse_report` | a report that fits the schema |
| goal_conditions | `parse_conditions` | at least one condition |
| object_locations | `parse_belief` | at least one weighted place or an ``opens:`` line |

Rejected lines are counted too (the line-level figure the algorithms report as ``rejected_lines``).
An answer of an unknown purpose is "unknown", never a crash.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field

from reference.baselines.belief import parse_belief, parse_conditions
from reference.dahlia import extract_code
from reference.dahlia_report import ReportError, parse_report
from reference.parsing import parse_action, parse_alternatives, parse_future, parse_plan, parse_script_plan


@dataclass(frozen=True)
class Verdict:
    purpose: str
    ok: bool
    reason: str  # "" when ok
    rejected_lines: int = 0


def _lines(rejected) -> str:
    return f"{len(rejected)} line(s) not in the format" if rejected else "empty answer"


def _plan(text):
    parsed = parse_plan(text)
    return bool(parsed.items), "" if parsed.items else f"no subtask line ({_lines(parsed.rejected)})", len(parsed.rejected)


def _alternatives(text):
    parsed = parse_alternatives(text)
    return bool(parsed.items), "" if parsed.items else f"no alternative plan ({_lines(parsed.rejected)})", \
        len(parsed.rejected)


def _action(text):
    action, rejected = parse_action(text)
    return action is not None, "" if action else f"no script line ({_lines(rejected)})", len(rejected)


def _future(text):
    length, rejected = parse_future(text)
    return length is not None, "" if length is not None else f"no script line and no DONE ({_lines(rejected)})", \
        len(rejected)


def _script(text):
    steps = parse_script_plan(text)
    bad = sum(s.kind == "bad" for s in steps)
    ok = any(s.kind in ("action", "assert") for s in steps)
    return ok, "" if ok else f"no action step ({bad} unparseable line(s))", bad


def _conditions(text):
    ok = bool(parse_conditions(text))
    return ok, "" if ok else "no goal condition", 0


def _belief(text):
    belief = parse_belief(text)
    ok = bool(belief.places or belief.opens)
    return ok, "" if ok else "no weighted place", 0


def _code(text, must_define=False):
    code = extract_code(text)
    if not code.strip():
        return False, "empty answer", 0
    try:
        tree = ast.parse(code)
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        return False, f"not Python: {type(exc).__name__} {getattr(exc, 'msg', '')}".strip(), 0
    if must_define and not any(isinstance(n, ast.FunctionDef) for n in tree.body):
        return False, "defines no function", 0
    return True, "", 0


def _literal(text):
    try:
        ast.literal_eval(extract_code(text).strip())
    except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
        return False, "not a Python literal", 0
    return True, "", 0


def _report(text):
    try:
        parse_report(text)
    except ReportError as exc:
        return False, f"report: {exc}", 0
    return True, "", 0


PARSERS = {
    "plan": _plan, "alternatives": _alternatives, "propose_actions": _action, "future": _future,
    "cot_plan": _script, "program": _script, "program_replan": _script,
    "code_plan": _code, "parse_function": lambda t: _code(t, must_define=True),
    "parse_obj_name": _literal, "parse_position": _literal,
    "parse_completion": _report, "report": _report,
    "goal_conditions": _conditions, "object_locations": _belief,
}


def verdict(purpose: str, text: str) -> Verdict:
    parser = PARSERS.get(purpose)
    if parser is None:
        return Verdict(purpose, False, "unknown purpose")
    ok, reason, rejected = parser(text)
    return Verdict(purpose, ok, reason, rejected)


@dataclass
class PurposeRate:
    answers: int = 0
    parsed: int = 0
    rejected_lines: int = 0
    reasons: dict[str, int] = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"answers": self.answers, "parsed": self.parsed,
                "rate": round(self.parsed / self.answers, 4) if self.answers else None,
                "rejected_lines": self.rejected_lines, "reasons": dict(sorted(self.reasons.items()))}


def audit(records) -> tuple[dict[str, PurposeRate], list[dict]]:
    """Per-purpose parse rates over ``(request, response)`` pairs, and the log of every unusable answer."""
    rates: dict[str, PurposeRate] = {}
    log = []
    for number, (request, response) in enumerate(records, start=1):
        rate = rates.setdefault(request.purpose, PurposeRate())
        for sample, text in enumerate(response.texts):
            v = verdict(request.purpose, text)
            rate.answers += 1
            rate.parsed += v.ok
            rate.rejected_lines += v.rejected_lines
            if not v.ok:
                reason = v.reason.split(" (")[0]
                rate.reasons[reason] = rate.reasons.get(reason, 0) + 1
                log.append({"call": number, "sample": sample, "purpose": request.purpose, "reason": v.reason,
                            "answer": text[:300]})
    return dict(sorted(rates.items())), log
