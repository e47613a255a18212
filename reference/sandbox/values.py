"""Plan values whose behaviour does not depend on the hash seed or on memory addresses (docs/sandbox.md).

Python's ``set`` iterates in hash order, so a plan's ``for n in set(names)``
would act in a different order under another PYTHONHASHSEED; and the default
``repr`` of an object prints its address. A plan therefore never sees either:
its ``set`` is `PlanSet` (insertion-ordered, like ``dict``), and the objects it
can reach that are not plain data have a repr that names them and nothing else.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable


class PlanSet:
    """A set that iterates (and prints) in insertion order; the ``set`` of a plan."""

    __slots__ = ("_items",)
    __hash__ = None  # unhashable, as Python's set

    def __init__(self, items: Iterable = ()) -> None:
        self._items: dict = dict.fromkeys(items)

    # -- the protocol a plan uses ------------------------------------------------
    def __iter__(self):
        return iter(list(self._items))  # a snapshot: growing the set while iterating is not an error here

    def __len__(self) -> int:
        return len(self._items)

    def __contains__(self, item: object) -> bool:
        return item in self._items

    def __repr__(self) -> str:
        return "{" + ", ".join(repr(i) for i in self._items) + "}" if self._items else "set()"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, PlanSet) and self._items.keys() == other._items.keys()

    def __le__(self, other: PlanSet) -> bool:
        return all(i in other for i in self._items)

    def __lt__(self, other: PlanSet) -> bool:
        return len(self) < len(other) and self <= other

    def __ge__(self, other: PlanSet) -> bool:
        return _as_set(other) <= self

    def __gt__(self, other: PlanSet) -> bool:
        return _as_set(other) < self

    def __sub__(self, other: object) -> PlanSet:
        return self.difference(_as_set(other))

    def __rsub__(self, other: object) -> PlanSet:
        return _as_set(other).difference(self)

    # -- the methods in sandbox.METHODS -----------------------------------------------
    def add(self, item: object) -> None:
        self._items[item] = None

    def discard(self, item: object) -> None:
        self._items.pop(item, None)

    def remove(self, item: object) -> None:
        del self._items[item]  # KeyError, as Python's set

    def union(self, *others: Iterable) -> PlanSet:
        result = PlanSet(self._items)
        for other in others:
            result._items.update(dict.fromkeys(other))
        return result

    def intersection(self, *others: Iterable) -> PlanSet:
        kept = [PlanSet(o) for o in others]
        return PlanSet(i for i in self._items if all(i in k for k in kept))

    def difference(self, *others: Iterable) -> PlanSet:
        dropped = [PlanSet(o) for o in others]
        return PlanSet(i for i in self._items if not any(i in d for d in dropped))

    def copy(self) -> PlanSet:
        return PlanSet(self._items)


PlanSet.__module__, PlanSet.__qualname__, PlanSet.__name__ = "builtins", "set", "set"  # repr(set) as in Python


def _as_set(value: object) -> PlanSet:
    if isinstance(value, PlanSet):
        return value
    if isinstance(value, (type({}.keys()), type({}.items()))):
        return PlanSet(value)  # dict views: their set operations would otherwise return hash-ordered sets
    raise TypeError(f"unsupported operand type for set operation: {type(value).__name__!r}")


class Method:
    """A bound method of plain data as a plan sees it: calls through, prints without an address."""

    def __init__(self, owner: object, name: str, function: Callable) -> None:
        self.__self__, self.__name__, self._function = owner, name, function

    def __call__(self, /, *args: object, **kwargs: object) -> object:
        return self._function(*args, **kwargs)

    def __repr__(self) -> str:
        return f"<built-in method {self.__name__} of {type(self.__self__).__name__} object>"


class PlanIterator:
    """An iterator a builtin returned (``reversed``, ``enumerate``, ``zip``) as a plan sees it: it iterates as the
    builtin's own and prints as ``<enumerate object>``, without the address Python's repr would show. Its class
    is named after the wrapped iterator's, so that error messages name the type as Python does."""

    __slots__ = ("_iterator",)

    def __init__(self, iterator) -> None:
        self._iterator = iterator

    def __iter__(self) -> PlanIterator:
        return self

    def __next__(self) -> object:
        return next(self._iterator)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} object>"


_ITERATOR_CLASSES: dict[str, type] = {}


def stable_iterator(iterator) -> PlanIterator:
    """The iterator wrapped in the `PlanIterator` class of its type's name (made once per name)."""
    name = type(iterator).__name__
    cls = _ITERATOR_CLASSES.get(name)
    if cls is None:
        cls = _ITERATOR_CLASSES[name] = type(name, (PlanIterator,), {"__slots__": (), "__module__": "builtins"})
    return cls(iterator)


class MathNamespace:
    """The ``math`` a plan sees: pure functions on numbers, nothing else."""

    members = {name: getattr(math, name) for name in ("sqrt", "sin", "cos", "tan", "atan2", "hypot", "radians",
                                                      "degrees", "floor", "ceil", "pi", "isclose", "dist")}

    def __repr__(self) -> str:
        return "<module 'math'>"
