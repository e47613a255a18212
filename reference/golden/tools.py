"""Tools for porters: random valid inputs (`generate`) and a language-neutral comparison of outputs (`compare`).

`generate(suite, n, seed)` draws ``n`` inputs from the suite's own generator, each from
``seeded_rng(f"{suite}/gen/{seed}/{i}")``, so the same arguments give the same lines in any
process. Suites whose inputs are recordings of a run (household and tabletop episodes) record a
fresh run of a randomly chosen task.

`compare` reads two JSON Lines streams of outputs and compares them as JSON values with the
suite's number rule: a number equals a number of the same value however it is written (``1``,
``1.0``, ``1e0``), within the suite's ``tolerance`` when it has one; booleans are not numbers;
two ``{"error": ...}`` objects agree whatever their messages.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from reference.golden.vectors import CaseError, Suite, compact_json, is_error, run_input
from reference.rng import seeded_rng


def generate(suite: Suite, n: int, seed: int) -> Iterator[dict]:
    if suite.generate is None:
        raise CaseError(f"suite {suite.name!r} has no input generator")
    if n < 0:
        raise CaseError(f"--n must be >= 0, got {n}")
    for i in range(n):
        yield suite.generate(seeded_rng(f"{suite.name}/gen/{seed}/{i}"))


def answer_line(suite: Suite, raw: bytes, number: int) -> dict:
    """What `lhref golden run` answers to one line of stdin: the expected object, or {"error": ...} naming the line."""
    try:
        data = json.loads(raw.decode("utf-8"), parse_constant=_refuse)
    except UnicodeDecodeError as exc:
        return {"error": f"stdin line {number}: not UTF-8 ({exc.reason} at byte {exc.start})"}
    except (ValueError, RecursionError) as exc:
        return {"error": f"stdin line {number}: not valid JSON: {exc}"}
    try:
        output = run_input(suite, data)
        compact_json(output)  # a result JSON cannot carry (an overflow to infinity) is out of the domain
    except CaseError as exc:
        return {"error": f"stdin line {number}: {exc}"}
    except RecursionError:
        return {"error": f"stdin line {number}: input: nested too deeply"}
    except ValueError as exc:
        if "JSON compliant" not in str(exc):
            raise
        return {"error": f"stdin line {number}: input: the result overflows ({exc})"}
    return output


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def value_difference(expected: object, actual: object, tolerance: dict | None, path: str = "") -> str | None:
    """Where two parsed JSON values differ under the number rule above (None when they agree)."""
    if is_error(expected) or is_error(actual):
        if is_error(expected) and is_error(actual):
            return None
        return f"{path or '.'}: expected {'an error' if is_error(expected) else 'a result'}, " \
               f"got {'an error' if is_error(actual) else 'a result'}"
    if _number(expected) and _number(actual):
        limit = tolerance["abs"] if tolerance else 0
        try:
            close = abs(expected - actual) <= limit  # NaN (inf - inf) compares False
        except OverflowError:  # a huge integer against a float
            close = False
        if close:
            return None
        return f"{path or '.'}: expected {expected!r}, got {actual!r}"
    if isinstance(expected, dict) and isinstance(actual, dict):
        for key in sorted(set(expected) | set(actual)):
            if key not in actual:
                return f"{path}.{key}: missing"
            if key not in expected:
                return f"{path}.{key}: unexpected"
            found = value_difference(expected[key], actual[key], tolerance, f"{path}.{key}")
            if found:
                return found
        return None
    if isinstance(expected, list) and isinstance(actual, list):
        for i, (e, a) in enumerate(zip(expected, actual)):
            found = value_difference(e, a, tolerance, f"{path}[{i}]")
            if found:
                return found
        if len(expected) != len(actual):
            return f"{path or '.'}: expected {len(expected)} items, got {len(actual)}"
        return None
    if type(expected) is not type(actual) or expected != actual:
        return f"{path or '.'}: expected {_short(expected)}, got {_short(actual)}"
    return None


def _short(value: object) -> str:
    text = json.dumps(value, ensure_ascii=False, sort_keys=True)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass
class Comparison:
    agree: int
    differences: list[tuple[int, str]]  # (1-based line, what differs)


def compare(suite: Suite, expected_lines: Iterable[bytes], actual_lines: Iterable[bytes]) -> Comparison:
    """Compare two output streams line by line (blank lines are skipped in both)."""
    expected = [line for line in expected_lines if line.strip()]
    actual = [line for line in actual_lines if line.strip()]
    differences, agree = [], 0
    for number, (e, a) in enumerate(zip(expected, actual), start=1):
        try:
            e_value, a_value = _parse(e, "expected"), _parse(a, "actual")
        except CaseError as exc:
            differences.append((number, str(exc)))
            continue
        found = value_difference(e_value, a_value, suite.tolerance)
        if found:
            differences.append((number, found))
        else:
            agree += 1
    if len(expected) != len(actual):
        differences.append((min(len(expected), len(actual)) + 1,
                            f"expected has {len(expected)} lines, actual has {len(actual)}"))
    return Comparison(agree, differences)


def _parse(line: bytes, which: str) -> object:
    try:
        return json.loads(line.decode("utf-8"), parse_constant=_refuse)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise CaseError(f"{which}: not a JSON value ({exc})") from None


def _refuse(name: str) -> None:
    raise ValueError(f"{name} is not JSON")
