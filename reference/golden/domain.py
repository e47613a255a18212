"""A suite's input domain written field by field, checked before the suite runs (docs/spec-notes.md V7).

A *shape* is one of:

- a `Kind` (``TEXT``, ``BOOL``, ``NUMBER``, ``COUNT``, ``POSITIVE``, ...): one JSON value of that kind;
- ``{"name": shape, "name?": shape}``: an object with exactly these fields (a ``?`` marks an optional one;
  every other field is refused, in every suite alike);
- ``ListOf(shape)``, ``MapOf(shape)`` (an object whose keys are any texts), ``Pair(shape, shape)``;
- ``OneOf(shape, ...)``, ``Nullable(shape)``.

`check` raises `DomainError` naming the first field outside its shape. Numbers follow porting.md,
"Numbers and JSON": a count is a JSON integer as written (``8.0`` is not a count), a number is an
integer or a float but never a boolean. Shapes are finite, so the check's recursion is bounded by the
shape's depth, not the input's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


class DomainError(ValueError):
    """An input outside the suite's domain; the message names the field."""


@dataclass(frozen=True)
class Kind:
    name: str  # what the error message calls it
    test: Callable[[object], bool]


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_integer(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


TEXT = Kind("a string", lambda v: isinstance(v, str))
BOOL = Kind("true or false", lambda v: isinstance(v, bool))
NUMBER = Kind("a number", _is_number)
INTEGER = Kind("an integer", _is_integer)
COUNT = Kind("an integer >= 0", lambda v: _is_integer(v) and v >= 0)
POSITIVE = Kind("an integer >= 1", lambda v: _is_integer(v) and v >= 1)
NONNEGATIVE = Kind("a number >= 0", lambda v: _is_number(v) and v >= 0)
ANY = Kind("any JSON value", lambda v: True)


@dataclass(frozen=True)
class ListOf:
    item: object


@dataclass(frozen=True)
class MapOf:
    value: object


@dataclass(frozen=True)
class Pair:
    first: object
    second: object


@dataclass(frozen=True)
class OneOf:
    shapes: tuple


def one_of(*shapes) -> OneOf:
    return OneOf(shapes)


def nullable(shape) -> OneOf:
    return OneOf((Kind("null", lambda v: v is None), shape))


def check(value: object, shape, where: str = "") -> None:
    """Raise DomainError unless ``value`` has ``shape``; ``where`` is the value's path in the input."""
    if isinstance(shape, Kind):
        if not shape.test(value):
            raise _refused(where, f"expected {shape.name}, got {_describe(value)}")
    elif isinstance(shape, dict):
        _check_object(value, shape, where)
    elif isinstance(shape, ListOf):
        if not isinstance(value, list):
            raise _refused(where, f"expected a list, got {_describe(value)}")
        for i, item in enumerate(value):
            check(item, shape.item, f"{where}[{i}]")
    elif isinstance(shape, MapOf):
        if not isinstance(value, dict):
            raise _refused(where, f"expected an object, got {_describe(value)}")
        for key, item in value.items():
            check(item, shape.value, f"{where}[{key!r}]")
    elif isinstance(shape, Pair):
        if not (isinstance(value, list) and len(value) == 2):
            raise _refused(where, f"expected a list of two, got {_describe(value)}")
        check(value[0], shape.first, f"{where}[0]")
        check(value[1], shape.second, f"{where}[1]")
    elif isinstance(shape, OneOf):
        for option in shape.shapes:
            try:
                check(value, option, where)
                return
            except DomainError:
                continue
        raise _refused(where, f"{_describe(value)} has none of the allowed shapes")
    else:
        raise TypeError(f"not a shape: {shape!r}")


def _check_object(value: object, shape: dict, where: str) -> None:
    if not isinstance(value, dict):
        raise _refused(where, f"expected an object, got {_describe(value)}")
    fields = {name.rstrip("?"): (sub, name.endswith("?")) for name, sub in shape.items()}
    for name in value:
        if name not in fields:
            raise _refused(where, f"unexpected field {name!r}")
    for name, (sub, optional) in fields.items():
        if name in value:
            check(value[name], sub, f"{where}.{name}" if where else name)
        elif not optional:
            raise _refused(where, f"missing field {name!r}")


def _refused(where: str, what: str) -> DomainError:
    return DomainError(f"{where}: {what}" if where else what)


def _describe(value: object) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if _is_number(value):
        return f"the number {value}" if isinstance(value, int) and abs(value) < 10 ** 20 else "a number"
    if isinstance(value, str):
        return "a string"
    return "a list" if isinstance(value, list) else "an object"
