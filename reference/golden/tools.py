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

from reference.golden import json_text
from reference.golden.vectors import CaseError, Suite, compact_json, is_error, run_input
from reference.rng import seeded_rng


def generate(suite: Suite, n: int, seed: int) -> Iterator[dict]:
    if suite.generate is None:
        raise CaseError(f"suite {suite.name!r} has no input generator")
    if n < 0:
        raise CaseError(f"--n must be >= 0, got {n}")
    for i in range(n):
        yield suite.generate(seeded_rng(f"{suite.name}/gen/{seed}/{i}"))


INTERNAL_ERROR = "internal error of the reference"


def answer_line(suite: Suite, raw: bytes, number: int) -> dict:
    """What `lhref golden run` answers to one line of stdin: the expected object, or {"error": ...} naming the line.

    Whatever the line holds, the answer is one object that `answer_text` can write as strict UTF-8 JSON. An
    exception the suite does not name as outside its domain is a bug of the reference: it is still answered
    (with `INTERNAL_ERROR` in the message, so that tests can tell it from a refusal) instead of ending the run.
    """
    try:
        data = json_text.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        return {"error": f"stdin line {number}: not UTF-8 ({exc.reason} at byte {exc.start})"}
    except (ValueError, RecursionError) as exc:
        return {"error": f"stdin line {number}: not valid JSON: {exc}"}
    try:
        output = run_input(suite, data)
        compact_json(output).encode("utf-8")  # a result JSON or UTF-8 cannot carry (an overflow) is out of the domain
    except CaseError as exc:
        return {"error": f"stdin line {number}: {exc}"}
    except RecursionError:
        return {"error": f"stdin line {number}: input: nested too deeply"}
    except (ValueError, UnicodeEncodeError) as exc:
        if "JSON compliant" not in str(exc) and not isinstance(exc, UnicodeEncodeError):
            return _internal_error(number, exc)
        return {"error": f"stdin line {number}: input: the result cannot be written as JSON text ({exc})"}
    except Exception as exc:  # noqa: BLE001 - the tool's contract: every line gets one answer
        return _internal_error(number, exc)
    return output


def _internal_error(number: int, exc: Exception) -> dict:
    return {"error": f"stdin line {number}: {INTERNAL_ERROR} ({type(exc).__name__}: {str(exc)[:200]!r})"}


def answer_text(suite: Suite, raw: bytes, number: int) -> bytes:
    """`answer_line` as the bytes of one line of strict JSON in UTF-8, newline included."""
    text = compact_json(answer_line(suite, raw, number))
    return text.encode("utf-8", errors="replace") + b"\n"  # a surrogate could only come from a message: "?"


def _number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def value_difference(expected: object, actual: object, tolerance: dict | None, path: str = "") -> str | None:
    """Where two parsed JSON values differ under the number rule above (None when they agree).

    Iterative, depth first in key and index order, so that values of any depth compare; each pair's path is a
    link to its parent's, written out only for the difference found."""
    stack: list[tuple[object, object, tuple]] = [(expected, actual, (path,))]
    while stack:
        e, a, trail = stack.pop()
        found = _pair_difference(e, a, tolerance)
        if isinstance(found, str):
            where = _path_text(trail)
            return f"{where or ('' if found.startswith('.') else '.')}{found}"
        for step, e_item, a_item in reversed(found):
            stack.append((e_item, a_item, (trail, step)))
    return None


def _pair_difference(expected: object, actual: object, tolerance: dict | None):
    """A difference of this pair itself (``": ..."``, or ``".key: missing"`` for a key), else its sub-pairs."""
    if is_error(expected) or is_error(actual):
        if is_error(expected) and is_error(actual):
            return []
        return f": expected {'an error' if is_error(expected) else 'a result'}, " \
               f"got {'an error' if is_error(actual) else 'a result'}"
    if _number(expected) and _number(actual):
        limit = tolerance["abs"] if tolerance else 0
        try:
            close = abs(expected - actual) <= limit  # NaN (inf - inf) compares False
        except OverflowError:  # a huge integer against a float
            close = False
        return [] if close else f": expected {expected!r}, got {actual!r}"
    if isinstance(expected, dict) and isinstance(actual, dict):
        keys = sorted(set(expected) | set(actual))
        for key in keys:
            if key not in actual or key not in expected:
                return f".{key}: {'missing' if key not in actual else 'unexpected'}"
        return [(f".{key}", expected[key], actual[key]) for key in keys]
    if isinstance(expected, list) and isinstance(actual, list):
        pairs = [(f"[{i}]", e, a) for i, (e, a) in enumerate(zip(expected, actual))]
        if len(expected) != len(actual):  # the items both have are compared first, as before
            pairs.append(("", _LENGTHS, (len(expected), len(actual))))
        return pairs
    if expected is _LENGTHS:
        return f": expected {actual[0]} items, got {actual[1]}"
    if type(expected) is not type(actual) or expected != actual:
        return f": expected {_short(expected)}, got {_short(actual)}"
    return []


_LENGTHS = object()  # marks the check of two lists' lengths, made after their common items


def _path_text(trail: tuple) -> str:
    steps = []
    while len(trail) == 2:
        trail, step = trail
        steps.append(step)
    return trail[0] + "".join(reversed(steps))


def _short(value: object) -> str:
    text = json_text.dumps(value)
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
