"""What crosses the pipe between a plan's child process and its parent (docs/sandbox.md, "Process layer").

Frames are a 4-byte big-endian length and that many bytes of strict JSON
(``allow_nan=False``, ASCII). Plan values travel tagged so that they come back
as they left: a tuple stays a tuple, a dict keeps its non-string keys, a float
may be infinite or NaN (the API then refuses it with its typed error), a set is
a `PlanSet`. Anything else (a plan function, a provided callable) travels as
`Opaque`, which keeps only its repr. Encoding is bounded: a value with more
than ``max_nodes`` parts or (at least) ``max_bytes`` bytes, deeper than ``MAX_DEPTH``
or containing itself is refused before a byte is written.

Decoding runs in the host, where no OS limit applies, on bytes a plan chose, so
its work is linear in the message by construction: it never evaluates anything,
counts nodes and depth as it goes (not after), calls a ``check`` (the deadline,
the host's CPU budget) every ``CHECK_EVERY`` nodes, and builds a dict or set only
from keys of which no more than ``MAX_EQUAL_HASHES`` share one hash value, so that
no insertion compares a key with more than that many others. An `Opaque` stand-in
is equal only to itself and hashes by identity: stand-ins never collide.
"""

from __future__ import annotations

import json
import math
import os
import struct

from reference.sandbox.errors import PlanError
from reference.sandbox.values import PlanSet

MAX_DEPTH = 64
HEADER = struct.Struct(">I")
CHECK_EVERY = 1024  # decoded nodes between two calls of the decoder's check (deadline, host CPU)
MAX_EQUAL_HASHES = 8  # keys of one dict or set that may share a hash value (-1 and -2 do in CPython)
OPAQUE_CHARS = 200  # the repr an opaque value keeps


class WireError(ValueError):
    """A value that cannot cross the pipe (too big, too deep, cyclic) or a frame that is not ours."""

    def __init__(self, message: str, too_big: bool = False) -> None:
        super().__init__(message)
        self.too_big = too_big


class Opaque:
    """A non-data value that crossed the pipe: only its (address-free) repr survives.

    Equal only to itself, hashed by identity: a set of stand-ins that print alike costs the host no comparisons."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


def encode(value: object, max_nodes: int, max_bytes: int | None = None) -> object:
    """A JSON-able tagged form of a plan value; WireError when it is too big, too deep or cyclic.

    ``max_bytes`` bounds the JSON text from below as the value is walked (a string counts its characters): a
    list holding one long string many times is refused here, before its JSON form is built in memory."""
    budget = [max_nodes, max_nodes, max_bytes if max_bytes is not None else -1]
    return _encode(value, budget, 0, set())


def _encode(value, budget: list, depth: int, active: set[int]):
    budget[0] -= 1
    if budget[0] < 0:
        raise WireError(f"a value of more than {budget[1]} parts", too_big=True)
    if budget[2] >= 0:
        budget[2] -= _least_bytes(value)
        if budget[2] < 0:
            raise WireError("a value larger than the message budget in bytes", too_big=True)
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else {"F": repr(value)}
    if not isinstance(value, (list, tuple, dict, PlanSet)):
        return {"O": repr(value)[:OPAQUE_CHARS]}
    if depth >= MAX_DEPTH:
        raise WireError(f"a value nested deeper than {MAX_DEPTH} levels")
    if id(value) in active:
        raise WireError("a value that contains itself")
    active.add(id(value))
    try:
        if isinstance(value, dict):
            pairs = [[_encode(k, budget, depth + 1, active), _encode(v, budget, depth + 1, active)]
                     for k, v in value.items()]
        else:
            items = [_encode(v, budget, depth + 1, active) for v in value]
        if isinstance(value, (dict, PlanSet)):  # after the parts are counted: a huge key is refused by its size
            few_equal_hashes(list(value))  # here, as the plan's error, before the host's decoder would refuse it
        if isinstance(value, dict):
            return {"D": pairs}
        return items if isinstance(value, list) else {"T" if isinstance(value, tuple) else "S": items}
    finally:
        active.discard(id(value))


def _least_bytes(value: object) -> int:
    """A lower bound of the bytes of one node's JSON form (its separator included)."""
    if isinstance(value, str):
        return len(value) + 3
    if isinstance(value, int) and not isinstance(value, bool):
        return value.bit_length() * 3 // 10 + 1
    return 2


def decode(data: object, max_nodes: int = 1 << 30, check=None) -> object:
    """The inverse of `encode`; WireError for anything `encode` cannot have produced, and for more than
    ``max_nodes`` nodes, depth beyond ``MAX_DEPTH`` or keys whose hashes collide. ``check()`` is called every
    `CHECK_EVERY` nodes and may raise to stop the decoding (its exception passes through)."""
    return _Decoder(max_nodes, check).value(data, 0)


class _Decoder:
    """One message's decoding, with its node count (linear work in the message by construction)."""

    def __init__(self, max_nodes: int, check) -> None:
        self.left, self.max_nodes, self.check = max_nodes, max_nodes, check

    def value(self, data: object, depth: int) -> object:
        self.left -= 1
        if self.left < 0:
            raise WireError(f"a value of more than {self.max_nodes} parts", too_big=True)
        if self.check is not None and self.left % CHECK_EVERY == 0:
            self.check()
        if data is None or isinstance(data, (bool, str, int, float)):
            return data
        if depth > MAX_DEPTH:
            raise WireError(f"a value nested deeper than {MAX_DEPTH} levels")
        if isinstance(data, list):
            return [self.value(v, depth + 1) for v in data]
        if isinstance(data, dict) and len(data) == 1:
            (tag, body), = data.items()
            if tag == "T" and isinstance(body, list):
                return tuple(self.value(v, depth + 1) for v in body)
            if tag == "S" and isinstance(body, list):
                return PlanSet(few_equal_hashes([self.value(v, depth + 1) for v in body]))
            if tag == "D" and isinstance(body, list) and all(isinstance(p, list) and len(p) == 2 for p in body):
                pairs = [(self.value(k, depth + 1), self.value(v, depth + 1)) for k, v in body]
                few_equal_hashes([k for k, _ in pairs])
                return dict(pairs)
            if tag == "F" and body in ("inf", "-inf", "nan"):
                return float(body)
            if tag == "O" and isinstance(body, str) and len(body) <= OPAQUE_CHARS:
                return Opaque(body)
        raise WireError("not a value of the sandbox wire format")


def few_equal_hashes(keys: list) -> list:
    """The keys of one dict or set, refused (WireError) when one is unhashable or more than `MAX_EQUAL_HASHES`
    share a hash value. Counting hash values costs one ``hash()`` per key (linear: an int's hash is itself)."""
    shared: dict[int, int] = {}
    for key in keys:
        try:
            digest = hash(key)
        except TypeError:
            raise WireError("a dict key or set item that is not hashable") from None
        shared[digest] = count = shared.get(digest, 0) + 1
        if count > MAX_EQUAL_HASHES:
            raise WireError(f"a dict or set with more than {MAX_EQUAL_HASHES} keys of one hash value")
    return keys


def plain(value: object, max_nodes: int = 10_000) -> object:
    """A JSON-safe copy for logs: lists for tuples and sets, str keys, repr for the rest and for NaN/inf."""
    try:
        return _plain(decode(encode(value, max_nodes)) if not isinstance(value, (str, int, bool)) else value)
    except WireError as exc:
        return f"<{exc}>"


def _plain(value: object) -> object:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, PlanSet)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, (str, int, float, bool, type(None))):
        return value
    return repr(value)


# --------------------------------------------------------------------------- frames


def frame(message: dict) -> bytes:
    body = json.dumps(message, allow_nan=False, separators=(",", ":")).encode("ascii")
    return HEADER.pack(len(body)) + body


def write_frame(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        written = os.write(fd, view)
        view = view[written:]


def read_frame(fd: int, max_bytes: int) -> dict:
    """Blocking read of one frame (the child's side); WireError on EOF, oversize or garbage."""
    header = _read_exactly(fd, HEADER.size)
    (length,) = HEADER.unpack(header)
    if length > max_bytes:
        raise WireError(f"a frame of {length} bytes; at most {max_bytes}", too_big=True)
    return parse(_read_exactly(fd, length))


def parse(body: bytes) -> dict:
    try:
        message = json.loads(body.decode("ascii"))
    except (UnicodeDecodeError, ValueError, RecursionError, MemoryError):
        raise WireError("a frame that is not strict ASCII JSON") from None
    if not isinstance(message, dict):
        raise WireError("a frame that is not a JSON object")
    return message


def _read_exactly(fd: int, n: int) -> bytes:
    chunks, left = [], n
    while left:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            raise WireError("the other side closed the pipe")
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


class FrameReader:
    """Incremental frames from a non-blocking reader (the parent's side), bounded in bytes per frame."""

    def __init__(self, max_bytes: int) -> None:
        self.max_bytes, self.buffer = max_bytes, bytearray()

    def feed(self, data: bytes) -> list[dict]:
        self.buffer += data
        messages = []
        while len(self.buffer) >= HEADER.size:
            (length,) = HEADER.unpack(self.buffer[:HEADER.size])
            if length > self.max_bytes:
                raise WireError(f"the child sent a frame of {length} bytes; at most {self.max_bytes}", too_big=True)
            if len(self.buffer) < HEADER.size + length:
                break
            body = bytes(self.buffer[HEADER.size:HEADER.size + length])
            del self.buffer[:HEADER.size + length]
            messages.append(parse(body))
        return messages


# --------------------------------------------------------------------------- messages


def encode_call(interpreter, budgets, name: str, args: list, kwargs: dict) -> object:
    """The tagged arguments of one call; a budget error when they are too big to send, a plan error if cyclic."""
    try:
        return encode([args, kwargs], budgets.sequence, budgets.result_bytes)
    except WireError as exc:
        if exc.too_big:
            raise interpreter.exhaust("SizeLimitExceeded", f"the arguments of {name}() are too big: {exc}") from None
        raise PlanError("ValueError", f"{name}(): an argument is {exc}", interpreter.line, ValueError) from None


def decode_call(payload: object, max_nodes: int = 1 << 30, check=None) -> tuple[list, dict]:
    """The arguments of one call from the plan's process (`decode`'s bounds and ``check``)."""
    call = decode(payload, max_nodes, check)
    if not (isinstance(call, list) and len(call) == 2 and isinstance(call[0], list) and isinstance(call[1], dict)
            and all(isinstance(k, str) for k in call[1])):
        raise WireError("not the arguments of a call")
    return call[0], call[1]


def encode_reply(reply: tuple) -> dict:
    if reply[0] == "ret":
        try:
            return {"t": "ret", "value": encode(reply[1], 1_000_000)}
        except WireError as exc:
            return {"t": "err", "error": ["ValueError", f"the callable's result cannot be passed on: {exc}",
                                          "Exception"]}
    return {"t": reply[0], "error": list(reply[1:])}


def decode_reply(message: dict) -> tuple:
    if message.get("t") == "ret":
        return ("ret", decode(message.get("value")))
    error = message.get("error")
    if message.get("t") == "budget" and isinstance(error, list) and len(error) == 2:
        return ("budget", str(error[0]), str(error[1]))
    if message.get("t") == "err" and isinstance(error, list) and len(error) == 3:
        return ("err", str(error[0]), str(error[1]), str(error[2]))
    raise WireError("not a reply of the sandbox protocol")
