"""Hostile inputs of a suite: the lines a careless port gets wrong, answered by the reference like any other.

`hostile_inputs(bases)` derives them from a few of the suite's golden inputs (`choose_bases`: `BASES` in its
domain, spread from the smallest to the largest, ties by case name), so every line is deterministic and near a
real input. Per base:

- every top-level field missing, and replaced by a value of each other JSON type (out-of-domain fields);
- each of the first `LEAVES` string leaves with its white space, line ends, digits and letters swapped for
  look-alikes the grammar does not accept (docs/porting.md, "The grammar of LLM text": no-break space,
  vertical tab, CR LF, U+2028, U+0085, a lone CR, full-width and Arabic-Indic digits, the long s and the
  Kelvin sign that Unicode case folding maps to ``s`` and ``k``), with a NUL, an astral character, and a
  lone surrogate (valid JSON syntax, no Unicode text: out of every domain, spec-notes V1); a text with no line
  end gets the line end between two copies of itself, and a variant that changes nothing is left out;
- each of the first `LEAVES` number leaves replaced by huge and odd numbers (``1e400``, a 400-digit
  integer, ``-1``, ``1e-400``, ``-0.0``, the largest double, ``true``);
- once per suite: the first string leaf of the first base grown past 1 MB (a long line), the first list
  nested 10,000 levels deep, and lines that are no input at all (not UTF-8, not JSON, NaN, not an object).

A line is named ``base:path:variant`` so a report says what it was. Lines repeating an earlier one are dropped.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from dataclasses import dataclass

BASES = 4
LEAVES = 6
LONG_LINE = 1 << 20
DEEP = 10_000

def _line_end(end: str):
    """Every line end of a text replaced by ``end``; a text with none gets one, between two copies of itself."""
    return lambda s: s.replace("\n", end) if "\n" in s else f"{s}{end}{s}"


STRING_VARIANTS = (
    ("no-break-space", lambda s: s.replace(" ", "\u00a0")),
    ("vertical-tab", lambda s: s.replace(" ", "\x0b")),
    ("crlf", _line_end("\r\n")),
    ("line-separator", _line_end("\u2028")),
    ("next-line", _line_end("\x85")),
    ("lone-cr", _line_end("\r")),
    ("fullwidth-digits", lambda s: s.translate({ord("0") + d: 0xFF10 + d for d in range(10)})),
    ("arabic-indic-digits", lambda s: s.translate({ord("0") + d: 0x0660 + d for d in range(10)})),
    ("unicode-case-folding", lambda s: s.replace("s", "\u017f").replace("k", "\u212a")),
    ("surrounding-white-space", lambda s: f" \t{s}\t "),
    ("nul", lambda s: s + "\x00"),
    ("astral", lambda s: s + "\U0001F600"),
    ("lone-surrogate", lambda s: s + "\ud800"),
)
NUMBER_VARIANTS = (("1e400", "1e400"), ("400-digit-integer", "9" * 400), ("minus-one", "-1"),
                   ("1e-400", "1e-400"), ("minus-zero", "-0.0"), ("largest-double", "1.7976931348623157e308"),
                   ("true", "true"))
TYPE_VARIANTS = (("null", None), ("boolean", True), ("string", "x"), ("list", []), ("object", {}), ("number", 0))
NO_INPUT = (("not-utf8", b'{"text": "\xff\xfe"}'), ("not-json", b'{"plans": [['), ("nan", b'{"x": NaN}'),
            ("list", b"[]"), ("null", b"null"), ("string", b'"input"'), ("number", b"5"))
_LONE_SURROGATE = re.compile("[\ud800-\udfff]")  # in a Python str every surrogate is a lone one
_HOLE = "\x00lhref-hostile-hole\x00"  # stands for raw JSON text a Python value cannot be dumped as


@dataclass(frozen=True)
class HostileInput:
    name: str
    line: bytes


def hostile_inputs(bases: list[tuple[str, dict]]) -> list[HostileInput]:
    """The hostile lines derived from ``bases`` ((case name, input) pairs, already chosen by `choose_bases`)."""
    found: list[HostileInput] = []
    for number, (case, data) in enumerate(bases):
        found += _field_variants(case, data)
        strings = [path for path, leaf in _leaves(data) if isinstance(leaf, str)][:LEAVES]
        for path in strings:
            leaf = _get(data, path)
            found += [HostileInput(f"{case}:{_name(path)}:{variant}", json_line(_put(data, path, change(leaf))))
                      for variant, change in STRING_VARIANTS if change(leaf) != leaf]  # "" has no digits to swap
        numbers = [path for path, leaf in _leaves(data) if _is_number(leaf)][:LEAVES]
        for path in numbers:
            found += [HostileInput(f"{case}:{_name(path)}:{variant}", json_line(_put(data, path, _HOLE), raw))
                      for variant, raw in NUMBER_VARIANTS]
        if number == 0:
            found += _once(case, data, strings)
    found += [HostileInput(f"no-input:{name}", line) for name, line in NO_INPUT]
    unique, seen = [], set()
    for item in found:
        if item.line not in seen:
            seen.add(item.line)
            unique.append(item)
    return unique


def choose_bases(cases: list[tuple[str, dict, dict]]) -> list[tuple[str, dict]]:
    """`BASES` (case, input) of the (case, input, expected) golden cases whose expected is a result, spread by size."""
    results = [(len(json_line(data)), case, data) for case, data, expected in cases
               if not (isinstance(expected, dict) and set(expected) == {"error"})]
    ranked = sorted(results, key=lambda r: r[:2])
    if len(ranked) > BASES:  # spread over the sizes: the smallest, the largest and between
        ranked = [ranked[round(i * (len(ranked) - 1) / (BASES - 1))] for i in range(BASES)]
    return [(case, data) for _, case, data in ranked]


def _field_variants(case: str, data: dict) -> list[HostileInput]:
    found = []
    for key in sorted(data):
        found.append(HostileInput(f"{case}:{key}:missing", json_line({k: v for k, v in data.items() if k != key})))
        found += [HostileInput(f"{case}:{key}:{variant}", json_line({**data, key: value}))
                  for variant, value in TYPE_VARIANTS if type(value) is not type(data[key])]
    return found


def _once(case: str, data: dict, strings: list[tuple]) -> list[HostileInput]:
    found = []
    if strings:
        leaf = _get(data, strings[0]) or "a"
        found.append(HostileInput(f"{case}:{_name(strings[0])}:long-line",
                                  json_line(_put(data, strings[0], leaf * (LONG_LINE // len(leaf) + 1)))))
    lists = [path for path, leaf in _leaves(data, lists=True) if isinstance(leaf, list)]
    if lists:
        deep = "[" * DEEP + "]" * DEEP
        found.append(HostileInput(f"{case}:{_name(lists[0])}:nested-{DEEP}-deep",
                                  json_line(_put(data, lists[0], _HOLE), deep)))
    return found


def _leaves(value: object, path: tuple = (), lists: bool = False) -> Iterator[tuple[tuple, object]]:
    """(path, value) of every leaf (and, with ``lists``, every list) in key order, depth first."""
    if isinstance(value, dict):
        for key in sorted(value):
            yield from _leaves(value[key], (*path, key), lists)
    elif isinstance(value, list):
        if lists:
            yield path, value
        for i, item in enumerate(value):
            yield from _leaves(item, (*path, i), lists)
    else:
        yield path, value


def _get(value: object, path: tuple) -> object:
    for step in path:
        value = value[step]
    return value


def _put(value: object, path: tuple, new: object) -> object:
    """A copy of ``value`` with the leaf at ``path`` replaced by ``new``."""
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(value, dict):
        return {**value, head: _put(value[head], rest, new)}
    return [*value[:head], _put(value[head], rest, new), *value[head + 1:]]


def _name(path: tuple) -> str:
    return "".join(f"[{step}]" if isinstance(step, int) else f".{step}" for step in path).lstrip(".") or "."


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def json_line(value: object, hole: str | None = None) -> bytes:
    """Compact JSON of ``value`` as UTF-8, lone surrogates as escapes; ``hole`` is the raw text put where _HOLE is."""
    text = json.dumps(value, sort_keys=True, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    if hole is not None:
        text = text.replace(json.dumps(_HOLE), hole)
    return _LONE_SURROGATE.sub(lambda m: f"\\u{ord(m.group()):04x}", text).encode("utf-8")
