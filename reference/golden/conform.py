"""`lhref golden conform`: one command that checks a port, suite by suite (docs/porting.md, first section).

For each suite the port (`reference.golden.port`) is given, in one stream, (1) every golden case's input,
(2) ``n`` inputs of `golden gen` with ``seed``, and (3) with ``hostile``, the inputs of
`reference.golden.hostile`. Each answer is compared with the reference's (the case's ``expected`` for a
golden case, `golden run`'s answer otherwise) under `golden compare`'s rules: numbers by value within the
suite's tolerance, any error equal to any error. A line the port did not answer properly (a crash, a hang,
too few lines, invalid JSON) is a disagreement, never a pass. Independently, the papers' invariants
(`reference.golden.invariants`) are checked on every answer of the port that is a result to an input in the
domain. The first disagreements and violations of each suite are shrunk (`reference.golden.shrink`) to a small
input that still fails the same way, through the port itself, until `SHOWN` distinct ones of each are found.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from reference.golden import hostile as hostile_inputs
from reference.golden import invariants as paper_invariants
from reference.golden.port import Answer, Session, parse_answer, run_port
from reference.golden.shrink import measure, shrink
from reference.golden.tools import answer_line, generate, value_difference
from reference.golden.vectors import DEFAULT_DIR, Suite, is_error

SHOWN = 3  # findings per suite and kind that are shrunk and shown
SHRINK_BUDGET = 1000  # candidates tried per shrunk finding
PHASES = ("golden", "generated", "hostile")


@dataclass(frozen=True)
class Line:
    phase: str  # one of PHASES
    name: str  # the case, "#i" of the generated inputs, or the hostile input's name
    raw: bytes  # the line sent
    reference: dict  # the reference's answer


@dataclass
class Finding:
    kind: str  # "disagreement" or "invariant"
    phase: str
    name: str
    what: str  # the first difference, the port's problem, or the violated property and how
    input: object = None  # the (shrunk) input, when the line is JSON
    raw: str | None = None  # the line as text, when it is no JSON value (not UTF-8, NaN, too deep)
    reference: object = None
    port: object = None
    invariant: str | None = None
    sizes: tuple[int, int] | None = None  # bytes of the input before and after shrinking
    tried: int = 0  # candidates the shrinking tried


@dataclass
class SuiteReport:
    suite: str
    counts: dict[str, list[int]] = field(default_factory=dict)  # phase -> [agreeing, total]
    properties: list[str] = field(default_factory=list)
    answers_checked: int = 0  # answers the invariants were checked on
    violated: dict[str, int] = field(default_factory=dict)  # property -> answers violating it
    disagreements: int = 0
    findings: list[Finding] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # problems of the port that belong to no line

    @property
    def ok(self) -> bool:
        return not self.disagreements and not self.violated and not self.notes


def conform(argv: list[str], suites: list[Suite], n: int, seed: int, hostile: bool, timeout: float,
            progress=None) -> list[SuiteReport]:
    reports = []
    for suite in suites:
        if progress:
            progress(suite.name)
        reports.append(conform_suite(argv, suite, n, seed, hostile, timeout))
    return reports


def conform_suite(argv: list[str], suite: Suite, n: int, seed: int, hostile: bool, timeout: float) -> SuiteReport:
    lines = _lines(suite, n, seed, hostile)
    run = run_port(argv, suite.name, [line.raw for line in lines], timeout)
    report = SuiteReport(suite.name, {phase: [0, 0] for phase in PHASES if phase != "hostile" or hostile},
                         [i.name for i in paper_invariants.for_suite(suite.name)], notes=run.notes)
    disagreements, violations = [], []
    for line, answer in zip(lines, run.answers):
        count = report.counts[line.phase]
        count[1] += 1
        difference = _difference(suite, line.reference, answer)
        if difference is None:
            count[0] += 1
        else:
            report.disagreements += 1
            disagreements.append((line, answer, difference))
        data = _parsed(line.raw)
        if answer.problem is None and _result(line.reference) and _result(answer.value) and isinstance(data, dict):
            report.answers_checked += 1
            for invariant, problem in paper_invariants.violations(suite.name, data, answer.value):
                report.violated[invariant.name] = report.violated.get(invariant.name, 0) + 1
                violations.append((line, answer, invariant, problem))
    ask = _Asker(Session(argv, suite.name, timeout), suite)  # one for every shrinking: their candidates overlap
    try:
        report.findings += _distinct(lambda d: _shrunk_disagreement(ask, suite, *d), disagreements)
        report.findings += _distinct(lambda v: _shrunk_violation(ask, suite, *v), violations)
    finally:
        ask.session.close()
    return report


def _distinct(shrunk, failures: list) -> list[Finding]:
    """Up to `SHOWN` findings with different shrunk inputs, from the first `SHOWN` + 2 failures (many hostile
    lines shrink to one input; each shrinking costs up to `SHRINK_BUDGET` candidates)."""
    found, seen = [], set()
    for failure in failures[:SHOWN + 2]:
        finding = shrunk(failure)
        key = finding.raw if finding.input is None else measure(finding.input)[1]
        if (finding.invariant, key) not in seen:
            seen.add((finding.invariant, key))
            found.append(finding)
        if len(found) == SHOWN:
            break
    return found


def _lines(suite: Suite, n: int, seed: int, hostile: bool) -> list[Line]:
    cases = [json.loads(path.read_text(encoding="utf-8")) for path in sorted((DEFAULT_DIR / suite.name).glob("*.json"))]
    lines = [Line("golden", c["case"], hostile_inputs.json_line(c["input"]), c["expected"]) for c in cases]
    for i, data in enumerate(generate(suite, n, seed)):
        raw = hostile_inputs.json_line(data)
        lines.append(Line("generated", f"#{i}", raw, answer_line(suite, raw, len(lines) + 1)))
    if hostile:
        bases = hostile_inputs.choose_bases([(c["case"], c["input"], c["expected"]) for c in cases])
        for item in hostile_inputs.hostile_inputs(bases):
            lines.append(Line("hostile", item.name, item.line, answer_line(suite, item.line, len(lines) + 1)))
    return lines


def _difference(suite: Suite, reference: dict, answer: Answer) -> str | None:
    if answer.problem is not None:
        return answer.problem
    try:
        return value_difference(reference, answer.value, suite.tolerance)
    except RecursionError:
        return "the answer is nested too deeply to compare"


def _result(value: object) -> bool:
    return isinstance(value, dict) and not is_error(value)


def _parsed(raw: bytes) -> object:
    """The line as a JSON value, or None when it is none (then it cannot be shrunk)."""
    parsed = parse_answer(raw)  # strict JSON, the same reading as the port's answers get
    try:
        hostile_inputs.json_line(parsed.value)  # a value that cannot be written back (1e400 read as inf) stays text
    except ValueError:
        return None
    return None if parsed.problem else parsed.value


def _kind(reference: dict, answer: Answer, difference: str | None) -> str | None:
    """How a line fails, so that shrinking keeps the failure it started from."""
    if answer.problem is not None:
        return "problem: " + answer.problem.split(":")[0]
    if difference is None:
        return None
    if is_error(reference) != is_error(answer.value):
        return "accepts out-of-domain input" if is_error(reference) else "refuses an input in the domain"
    return "differs"


class _Asker:
    """Candidates through the reference and the port (one running program), each distinct line asked once."""

    def __init__(self, session: Session, suite: Suite) -> None:
        self.session, self.suite = session, suite
        self.known: dict[bytes, tuple[dict, Answer]] = {}

    def __call__(self, candidates: list[object]) -> list[tuple[dict, Answer]]:
        raws = [hostile_inputs.json_line(c) for c in candidates]
        new = list(dict.fromkeys(raw for raw in raws if raw not in self.known))
        if new:
            answers = self.session.ask(new)
            for raw, answer in zip(new, answers):
                self.known[raw] = (answer_line(self.suite, raw, 1), answer)
        return [self.known[raw] for raw in raws]


def _shrunk_disagreement(ask: _Asker, suite: Suite, line: Line, answer: Answer, difference: str) -> Finding:
    data, kind = _parsed(line.raw), _kind(line.reference, answer, difference)
    finding = Finding("disagreement", line.phase, line.name, difference, reference=line.reference,
                      port=answer.value if answer.problem is None else None)
    if data is None or kind == "problem: hung":  # a hang costs the timeout per candidate: it is shown as found
        return _as_found(finding, line, data)

    def fails(candidates: list[object]) -> list[bool]:
        return [_kind(ref, got, _difference(suite, ref, got)) == kind
                for ref, got in ask(candidates)]

    if not fails([data])[0]:  # it failed only after the lines before it (a dropped line shifts the answers)
        finding.what += " (the input alone does not fail: the lines before it matter)"
        return _as_found(finding, line, data)
    small, finding.tried = shrink(data, fails, SHRINK_BUDGET)
    (reference, got), = ask([small])
    finding.input, finding.reference = small, reference
    finding.port = got.value if got.problem is None else None
    finding.what = _difference(suite, reference, got) or difference
    finding.sizes = (len(line.raw), measure(small)[0])
    return finding


def _shrunk_violation(ask: _Asker, suite: Suite, line: Line, answer: Answer, invariant, problem: str) -> Finding:
    data = _parsed(line.raw)
    finding = Finding("invariant", line.phase, line.name, problem, reference=line.reference, port=answer.value,
                      invariant=invariant.name)

    def violated(reference: dict, got: Answer, candidate: object) -> str | None:
        if got.problem is not None or not (_result(reference) and _result(got.value)):
            return None
        return next((p for i, p in paper_invariants.violations(suite.name, candidate, got.value)
                     if i.name == invariant.name), None)

    def fails(candidates: list[object]) -> list[bool]:
        return [isinstance(c, dict) and violated(ref, got, c) is not None
                for c, (ref, got) in zip(candidates, ask(candidates))]

    if not fails([data])[0]:
        finding.what += " (the input alone does not break it: the lines before it matter)"
        return _as_found(finding, line, data)
    small, finding.tried = shrink(data, fails, SHRINK_BUDGET)
    (reference, got), = ask([small])
    finding.input, finding.reference, finding.port = small, reference, got.value
    finding.what = violated(reference, got, small) or problem
    finding.sizes = (len(line.raw), measure(small)[0])
    return finding


def _as_found(finding: Finding, line: Line, data: object) -> Finding:
    if data is None:
        finding.raw = line.raw.decode("utf-8", "backslashreplace")
    else:
        finding.input = data
    return finding


# --------------------------------------------------------------------------- the report


def ok(reports: list[SuiteReport]) -> bool:
    return all(report.ok for report in reports)


def to_json(command: list[str], reports: list[SuiteReport]) -> dict:
    """The report as data (`--json`): the same content as `render`."""
    return {"port": command, "ok": ok(reports), "suites": [{
        "suite": r.suite, "ok": r.ok,
        **{phase: {"agree": agree, "total": total} for phase, (agree, total) in r.counts.items()},
        "invariants": {"properties": r.properties, "answers": r.answers_checked,
                       "checked": r.answers_checked * len(r.properties),
                       "held": r.answers_checked * len(r.properties) - sum(r.violated.values()),
                       "violated": r.violated},
        "disagreements": r.disagreements, "notes": r.notes,
        "findings": [_finding_json(f) for f in r.findings]} for r in reports]}


def _finding_json(f: Finding) -> dict:
    out = {"kind": f.kind, "phase": f.phase, "name": f.name, "what": f.what, "reference": f.reference,
           "port": f.port}
    if f.raw is not None:
        out["raw_input"] = f.raw
    else:
        out["input"] = f.input
    if f.invariant:
        out["invariant"] = f.invariant
    if f.sizes:
        out["shrunk"] = {"from_bytes": f.sizes[0], "to_bytes": f.sizes[1], "tried": f.tried}
    return out


def render(command: str, reports: list[SuiteReport]) -> str:
    """One line per suite, then each failing suite's findings; the last line is the verdict."""
    header = ("suite", "golden", "generated", "hostile", "invariants", "")
    rows = [header] + [(r.suite, *(_fraction(r.counts.get(p)) for p in PHASES), _invariant_cell(r),
                        "ok" if r.ok else "FAIL") for r in reports]
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]
    out = [f"port: {command}"] + ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    for r in reports:
        if r.ok:
            continue
        out.append("")
        out.append(f"{r.suite}: {r.disagreements} disagreements, {sum(r.violated.values())} invariant violations"
                   + "".join(f"; {note}" for note in r.notes))
        out += [line for f in r.findings for line in _finding_lines(f)]
    failing = [r.suite for r in reports if not r.ok]
    out.append("")
    out.append(f"conform: all {len(reports)} suites hold" if not failing
               else f"conform: {len(failing)} of {len(reports)} suites fail: {', '.join(failing)}")
    return "\n".join(out) + "\n"


def _fraction(count: list[int] | None) -> str:
    return "-" if count is None else f"{count[0]}/{count[1]}"


def _invariant_cell(r: SuiteReport) -> str:
    if not r.properties:
        return "-"
    checked = r.answers_checked * len(r.properties)
    return f"{checked - sum(r.violated.values())}/{checked}"


def _finding_lines(f: Finding) -> list[str]:
    label = f"invariant {f.invariant}" if f.kind == "invariant" else "disagreement"
    lines = [f"  {label} ({f.phase} {f.name}): {f.what}"]
    if f.raw is not None:
        lines.append(f"    input (not JSON): {_clip(repr(f.raw))}")
    else:
        how = f", shrunk from {f.sizes[0]} to {f.sizes[1]} bytes in {f.tried} tries" if f.sizes else ""
        lines.append(f"    input{how}: {_clip(_compact(f.input))}")
    lines.append(f"    reference: {_clip(_compact(f.reference))}")
    lines.append(f"    port:      {_clip(_compact(f.port)) if f.port is not None else '(no answer)'}")
    return lines


def _compact(value: object) -> str:
    return hostile_inputs.json_line(value).decode("utf-8")


def _clip(text: str, limit: int = 400) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."
