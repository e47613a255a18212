"""What crosses the pipe between a plan's child process and its parent (docs/sandbox.md, "Process layer").

Frames are a 4-byte big-endian length and that many bytes of strict JSON
(``allow_nan=False``, ASCII). Plan values travel tagged so that they come back
as they left: a tuple stays a tuple, a dict keeps its non-string keys, a float
may be infinite or NaN (the API then refuses it with its typed error), a set is
a `PlanSet`. Anything else (a plan function, a provided callable) travels as
`Opaque`, which keeps only its repr. Encoding is bounded: a value with more
than ``max_nodes`` parts, deeper than ``MAX_DEPTH`` or containing itself is
refused before a byte is written; decoding never evaluates anything.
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


class WireError(ValueError):
    """A value that cannot cross the pipe (too big, too deep, cyclic) or a frame that is not ours."""

    def __init__(self, message: str, too_big: bool = False) -> None:
        super().__init__(message)
        self.too_big = too_big


class Opaque:
    """A non-data value that crossed the pipe: only its (address-free) repr survives."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Opaque) and other.text == self.text

    def __hash__(self) -> int:
        return len(self.text)


def encode(value: object, max_nodes: int) -> object:
    """A JSON-able tagged form of a plan value; WireError when it is too big, too deep or cyclic."""
    budget = [max_nodes, max_nodes]
    return _encode(value, budget, 0, set())


def _encode(value, budget: list[int], depth: int, active: set[int]):
    budget[0] -= 1
    if budget[0] < 0:
        raise WireError(f"a value of more than {budget[1]} parts", too_big=True)
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else {"F": repr(value)}
    if not isinstance(value, (list, tuple, dict, PlanSet)):
        return {"O": repr(value)[:200]}
    if depth >= MAX_DEPTH:
        raise WireError(f"a value nested deeper than {MAX_DEPTH} levels")
    if id(value) in active:
        raise WireError("a value that contains itself")
    active.add(id(value))
    try:
        if isinstance(value, dict):
            return {"D": [[_encode(k, budget, depth + 1, active), _encode(v, budget, depth + 1, active)]
                          for k, v in value.items()]}
        items = [_encode(v, budget, depth + 1, active) for v in value]
        return items if isinstance(value, list) else {"T" if isinstance(value, tuple) else "S": items}
    finally:
        active.discard(id(value))


def decode(data: object) -> object:
    """The inverse of `encode`; WireError for anything `encode` cannot have produced."""
    if data is None or isinstance(data, (bool, str, int, float)):
        return data
    if isinstance(data, list):
        return [decode(v) for v in data]
    if isinstance(data, dict) and len(data) == 1:
        (tag, body), = data.items()
        if tag == "T" and isinstance(body, list):
            return tuple(decode(v) for v in body)
        if tag == "S" and isinstance(body, list):
            return PlanSet(decode(v) for v in body)
        if tag == "D" and isinstance(body, list) and all(isinstance(p, list) and len(p) == 2 for p in body):
            return {decode(k): decode(v) for k, v in body}
        if tag == "F" and body in ("inf", "-inf", "nan"):
            return float(body)
        if tag == "O" and isinstance(body, str):
            return Opaque(body)
    raise WireError("not a value of the sandbox wire format")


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
        return encode([args, kwargs], budgets.sequence)
    except WireError as exc:
        if exc.too_big:
            raise interpreter.exhaust("SizeLimitExceeded", f"the arguments of {name}() are too big: {exc}") from None
        raise PlanError("ValueError", f"{name}(): an argument is {exc}", interpreter.line, ValueError) from None


def decode_call(payload: object) -> tuple[list, dict]:
    args, kwargs = decode(payload)
    return list(args), dict(kwargs)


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
