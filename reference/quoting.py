"""Quoting of values inside DAHLIA prompt texts, by rules any language can follow (docs/spec-notes.md P1, P2).

A prompt must be rebuilt byte for byte by a port (a different prompt finds no recorded answer), so
the text a value becomes is defined here by code points alone, with no Unicode table (no "printable",
no categories, no white-space classes):

- `quote_name` / `quote_list` write the object names of a prompt's ``objects = [...]`` line
  (DAHLIA Appendix A, "Current Task"; the examples' object lines alike);
- `view_json` writes one object of a perception view as the reporter reads it (Sec. III-D).

For the texts the project's worlds produce (ASCII object names; views of names, integers and
floats) the results are those of Python's ``ascii(list)`` and ``json.dumps(o, sort_keys=True)``,
so recorded runs still replay; the rules, not those functions, are the contract.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from decimal import Decimal

_NAMED = {"\\": "\\\\", "\t": "\\t", "\n": "\\n", "\r": "\\r"}


def _escape(c: str) -> str:
    """A code point outside 0x20-0x7E as `\\xNN`, `\\uNNNN` or `\\UNNNNNNNN` (the fewest that hold it)."""
    n = ord(c)
    return f"\\x{n:02x}" if n <= 0xFF else f"\\u{n:04x}" if n <= 0xFFFF else f"\\U{n:08x}"


def quote_name(name: str) -> str:
    """A name in quotes: single quotes, or double quotes when it holds ``'`` and no ``"``. Inside: ``\\`` as
    ``\\\\``, the chosen quote as ``\\'`` (or ``\\"``), tab, LF, CR as ``\\t``, ``\\n``, ``\\r``, every other
    code point below 0x20 or above 0x7E as `_escape` writes it, every other (0x20-0x7E) as it is."""
    quote = '"' if "'" in name and '"' not in name else "'"
    out = []
    for c in name:
        if c in _NAMED:
            out.append(_NAMED[c])
        elif c == quote:
            out.append("\\" + c)
        elif " " <= c <= "~":
            out.append(c)
        else:
            out.append(_escape(c))
    return quote + "".join(out) + quote


def quote_list(names: Sequence[str]) -> str:
    """``[`` + the quoted names joined by ``", "`` + ``]``."""
    return "[" + ", ".join(quote_name(n) for n in names) + "]"


# --------------------------------------------------------------------------- view JSON

_JSON_NAMED = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\r": "\\r", "\t": "\\t", "\b": "\\b", "\f": "\\f"}


def json_string(text: str) -> str:
    """A JSON string of ASCII only: ``"`` and ``\\`` and the five named controls escaped by name, every other
    code point below 0x20 or above 0x7E as ``\\u`` + four lower-case hex digits, a code point above 0xFFFF as
    its UTF-16 surrogate pair (``\\ud83d\\ude00``)."""
    out = []
    for c in text:
        n = ord(c)
        if c in _JSON_NAMED:
            out.append(_JSON_NAMED[c])
        elif 0x20 <= n <= 0x7E:
            out.append(c)
        elif n > 0xFFFF:
            n -= 0x10000
            out.append(f"\\u{0xD800 + (n >> 10):04x}\\u{0xDC00 + (n & 0x3FF):04x}")
        else:
            out.append(f"\\u{n:04x}")
    return '"' + "".join(out) + '"'


def json_float(x: float) -> str:
    """The shortest decimal digits d1 d2 ... dk that read back as the same double (every language's
    round-trip formatting has them), with e the decimal exponent of d1.d2...dk x 10^e: positional when
    -4 <= e < 16 (an integral value keeps ``.0``: ``12.0``, ``0.0001``), else d1[.d2...dk] + ``e`` + the
    sign + at least two exponent digits (``1e-05``, ``2.5e+16``); ``-`` first for a negative value or
    negative zero. NaN and the infinities are not JSON and are refused."""
    if not math.isfinite(x):
        raise ValueError(f"{x} is not a JSON number")
    sign, digits, exponent = Decimal(repr(x)).as_tuple()  # repr: the shortest round-trip digits
    text = "".join(map(str, digits)).rstrip("0") or "0"
    e = exponent + len(digits) - 1 if any(digits) else 0
    lead = "-" if sign else ""
    if -4 <= e < 16:
        if e < 0:
            return f"{lead}0.{'0' * (-e - 1)}{text}"
        whole, frac = text[:e + 1].ljust(e + 1, "0"), text[e + 1:]
        return f"{lead}{whole}.{frac or '0'}"
    mantissa = text[0] + ("." + text[1:] if len(text) > 1 else "")
    return f"{lead}{mantissa}e{'-' if e < 0 else '+'}{abs(e):02d}"


def view_json(value: object) -> str:
    """One view value as JSON: an object as ``{`` + its fields in code-point order of their names, each
    name + ``": "`` + value, joined by ``", "`` + ``}``; a list as ``[`` + items joined by ``", "`` + ``]``;
    ``true``, ``false``, ``null``; an integer in decimal (every digit, ``-`` for a negative one); a float by
    `json_float`; a string by `json_string`."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return json_float(value)
    if isinstance(value, str):
        return json_string(value)
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json_string(k)}: {view_json(value[k])}" for k in sorted(value)) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(view_json(v) for v in value) + "]"
    raise TypeError(f"{type(value).__name__} is not a view value")
