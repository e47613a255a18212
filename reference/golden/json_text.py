"""JSON text of any nesting depth, read and written like Python's `json` module (docs/spec-notes.md V9).

The golden tools promise that an input nested 100,000 deep is in the domain where its shape allows it (a task
tree) and is answered, never refused for its depth. Python's `json` is recursive: it stops near a depth of
1,000. `loads` and `dumps` use it first (it is fast) and, when it runs out of recursion, do the same work with
an explicit stack: the same grammar (RFC 8259; no NaN or Infinity), the same values (an integer without
fraction or exponent is an int, any other number a float), the same text out (sorted keys, `,` and `:`
separators, UTF-8 as is, floats as `repr`).
"""

from __future__ import annotations

import json
import re
from json.decoder import scanstring

WHITE_SPACE = re.compile(r"[ \t\n\r]*")
NUMBER = re.compile(r"(-?(?:0|[1-9][0-9]*))(\.[0-9]+)?([eE][-+]?[0-9]+)?")  # ASCII digits only, as RFC 8259
LITERALS = (("true", True), ("false", False), ("null", None))
CONSTANTS = ("NaN", "Infinity", "-Infinity")


def loads(text: str) -> object:
    """Parse strict JSON (NaN and Infinity refused with ValueError) of any depth."""
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except RecursionError:
        return _loads_iteratively(text)


def dumps(value: object) -> str:
    """Compact canonical JSON (sorted keys, no spaces, UTF-8 as is, no NaN) of any depth."""
    try:
        return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    except RecursionError:
        return _dumps_iteratively(value)


def _refuse_constant(name: str) -> None:
    raise ValueError(f"{name} is not JSON")


class _Reader:
    def __init__(self, text: str) -> None:
        self.text, self.at = text, 0

    def skip(self) -> None:
        self.at = WHITE_SPACE.match(self.text, self.at).end()

    def peek(self) -> str:
        return self.text[self.at:self.at + 1]

    def fail(self, what: str) -> ValueError:
        return ValueError(f"{what} at character {self.at}")

    def scalar(self) -> object:
        """A string, number or literal at the reading position."""
        text, at = self.text, self.at
        if text.startswith('"', at):
            value, self.at = scanstring(text, at + 1, True)
            return value
        for word, value in LITERALS:
            if text.startswith(word, at):
                self.at = at + len(word)
                return value
        for word in CONSTANTS:
            if text.startswith(word, at):
                raise self.fail(f"{word} is not JSON")
        match = NUMBER.match(text, at)
        if not match:
            raise self.fail("expecting a value")
        self.at = match.end()
        integer, fraction, exponent = match.groups()
        if fraction is None and exponent is None:
            return int(integer)
        return float(integer + (fraction or "") + (exponent or ""))


def _loads_iteratively(text: str) -> object:
    reader = _Reader(text)
    if text.startswith("\ufeff"):
        raise reader.fail("unexpected UTF-8 BOM")
    stack: list[list] = []  # open containers: [container, pending key or None]
    while True:
        reader.skip()
        char = reader.peek()
        if char in ("{", "["):
            reader.at += 1
            stack.append([{} if char == "{" else [], None])
            reader.skip()
            closing = "}" if char == "{" else "]"
            if reader.peek() == closing:
                reader.at += 1
                value = stack.pop()[0]
            elif char == "{":
                stack[-1][1] = _key(reader)
                continue
            else:
                continue
        else:
            value = reader.scalar()
        while True:  # attach the finished value and close every container it completes
            if not stack:
                reader.skip()
                if reader.at != len(text):
                    raise reader.fail("extra data")
                return value
            container, key = stack[-1]
            if isinstance(container, dict):
                container[key] = value
            else:
                container.append(value)
            reader.skip()
            char = reader.peek()
            if char == ",":
                reader.at += 1
                if isinstance(container, dict):
                    reader.skip()
                    stack[-1][1] = _key(reader)
                break
            if char == ("}" if isinstance(container, dict) else "]"):
                reader.at += 1
                value = stack.pop()[0]
                continue
            raise reader.fail("expecting ',' or a closing bracket")


def _key(reader: _Reader) -> str:
    """An object key and its colon; the reading position is then at the value."""
    if reader.peek() != '"':
        raise reader.fail("expecting a property name in double quotes")
    key = reader.scalar()
    reader.skip()
    if reader.peek() != ":":
        raise reader.fail("expecting ':'")
    reader.at += 1
    return key


_SCALAR = json.JSONEncoder(ensure_ascii=False, allow_nan=False)


class _Literal(str):
    """Text written between values (a bracket, a comma, a key and its colon), never a value to encode."""


def _dumps_iteratively(value: object) -> str:
    parts: list[str] = []
    work: list[object] = [value]  # values still to write, and the _Literal text between them
    while work:
        item = work.pop()
        if isinstance(item, _Literal):
            parts.append(item)
        elif isinstance(item, dict):
            keys = sorted(item)
            work.append(_Literal("}"))
            for i, key in reversed(list(enumerate(keys))):
                if not isinstance(key, str):
                    raise TypeError(f"a key must be a string, got {type(key).__name__}")
                work.append(item[key])
                work.append(_Literal(("," if i else "") + _SCALAR.encode(key) + ":"))
            work.append(_Literal("{"))
        elif isinstance(item, list):
            work.append(_Literal("]"))
            for i, element in reversed(list(enumerate(item))):
                work.append(element)
                if i:
                    work.append(_Literal(","))
            work.append(_Literal("["))
        else:
            parts.append(_SCALAR.encode(item))
    return "".join(parts)
