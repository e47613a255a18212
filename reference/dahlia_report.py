"""The reporter's structured output and its sentence form (DAHLIA Sec. III-D).

"The reporter output consists of two components: (i) a binary success flag ... and
(ii) a structured description of the residual task state ... the relevant object,
its current location, the intended target, and the missing or incorrect action",
e.g. "a red block [object] at (x,y,z) [location] is not yet stacked [action] on the
target block [target]." Schema:

    {"success": bool, "residuals": [{"object": str, "location": [x, y, z], "action": str, "target": str}]}
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass

# The action verbs of the schema and the preposition each takes before its target.
PREPOSITIONS = {"stacked": "on", "put": "into", "moved": "to", "placed": "at", "uncovered": "from"}


class ReportError(ValueError):
    """The reporter's answer is not a report of the schema."""


@dataclass(frozen=True)
class Residual:
    object: str
    location: tuple[float, float, float]
    action: str
    target: str

    def as_dict(self) -> dict:
        return {"object": self.object, "location": list(self.location), "action": self.action, "target": self.target}

    def sentence(self) -> str:
        """Sec. III-D's form: 'a red block at (x, y, z) is not yet stacked on the target block.'"""
        x, y, z = (f"{v:.3f}" for v in self.location)
        article = "an" if self.object[:1].lower() in "aeiou" else "a"
        prep = PREPOSITIONS.get(self.action, "to")
        return f"{article} {self.object} at ({x}, {y}, {z}) is not yet {self.action} {prep} {self.target}."


@dataclass(frozen=True)
class Report:
    success: bool
    residuals: tuple[Residual, ...]
    note: str = ""  # why a judgement could not be made (an unreadable answer)

    def as_dict(self) -> dict:
        data = {"success": self.success, "residuals": [r.as_dict() for r in self.residuals]}
        if self.note:
            data["note"] = self.note
        return data


def parse_report(text: str) -> Report:
    """Read the answer's text from its first ``{`` to its last ``}`` (a fenced block or bare) as one strict JSON
    object and check it against the schema (docs/spec-notes.md, DAHLIA loop 22): two objects are unreadable."""
    if not isinstance(text, str):
        raise ReportError("the answer is not text")
    match = re.search(r"\{.*\}", text, flags=re.S)
    if not match:
        raise ReportError("no JSON object in the answer")
    try:
        data = json.loads(match.group(0), parse_constant=_refuse_constant)  # strict JSON: no NaN, Infinity
    except (ValueError, RecursionError) as exc:
        raise ReportError(f"not valid JSON: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("success"), bool):
        raise ReportError("field 'success' must be true or false")
    raw = data.get("residuals", [])
    if not isinstance(raw, list):
        raise ReportError("field 'residuals' must be a list")
    residuals = []
    for i, item in enumerate(raw):
        where = f"residuals[{i}]"
        if not isinstance(item, dict):
            raise ReportError(f"{where} must be an object")
        obj, action, target, loc = item.get("object"), item.get("action"), item.get("target"), item.get("location")
        if not all(isinstance(v, str) and v for v in (obj, action)):
            raise ReportError(f"{where}: 'object' and 'action' must be non-empty strings")
        if isinstance(target, list) and _point(target):
            target = "(" + ", ".join(f"{float(v):.3f}" for v in target) + ")"
        if not isinstance(target, str) or not target:
            raise ReportError(f"{where}: 'target' must be a name or [x, y, z]")
        if not _point(loc):
            raise ReportError(f"{where}: 'location' must be [x, y, z]")
        residuals.append(Residual(obj, tuple(float(v) for v in loc), action, target))
    return Report(data["success"], tuple(residuals))


def _refuse_constant(name: str) -> None:
    raise ValueError(f"{name} is not JSON")


def _point(value: object) -> bool:
    """Three finite numbers that fit a double (a 400-digit integer does not: it has no float to print)."""
    return isinstance(value, list) and len(value) == 3 and all(_coordinate(v) for v in value)


def _coordinate(value: object) -> bool:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def render_feedback(episode: int, status: str, error: dict | None, verdict: Report) -> list[str]:
    """The feedback lines the next planner prompt carries (Sec. III-D): the execution error, then residuals."""
    lines = []
    if error is not None:
        where = f" at line {error['line']}" if error.get("line") else ""
        lines.append(f"episode {episode}: the plan stopped ({status}) with {error.get('type')}{where}: "
                     f"{error.get('message')}")
    if verdict.note:
        lines.append(f"episode {episode}: {verdict.note}")
    lines.extend(f"episode {episode}: {r.sentence()}" for r in verdict.residuals)
    if not lines and not verdict.success:
        lines.append(f"episode {episode}: the task is not complete yet.")
    return lines
