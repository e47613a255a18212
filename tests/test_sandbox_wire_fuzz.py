"""Hostile messages from a plan's process: whatever bytes the child side of the pipe sends, the host's CPU and
memory for them stay within a bound linear in the message's bytes (docs/sandbox.md, "What the host spends").

The child is treated as fully compromised: messages are built directly, not through the interpreter, in the
shapes that once made decoding quadratic (keys whose hashes collide, opaque stand-ins that print alike) and in
shapes that stress a decoder otherwise (deep nesting, wide lists, huge numbers, many frames, garbage).
"""

import gc
import json
import os
import socket
import time
import tracemalloc

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference.sandbox import Budgets
from reference.sandbox.host import CallHost
from reference.sandbox.process import _Watch
from reference.sandbox.wire import HEADER

BUDGETS = Budgets(result_bytes=2_000_000)
CPU_FIXED, CPU_PER_BYTE = 0.1, 3e-6  # seconds: 100 ms plus 3 microseconds a byte (a 1 MB message: 3.1 s at most)
MEMORY_FIXED, MEMORY_PER_BYTE = 2 << 20, 400  # bytes


def _call(args) -> dict:
    return {"t": "call", "name": "move", "args": args, "line": 1, "printed": "", "steps": 1}


class Raw(bytes):
    """Bytes sent as they are, not as a frame."""


def _frame(message) -> bytes:
    """One frame of a message (a dict, or the bytes of a body JSON cannot build, such as very deep nesting)."""
    body = message if isinstance(message, bytes) else json.dumps(message, separators=(",", ":")).encode("ascii")
    return HEADER.pack(len(body)) + body


def _deep(opening: bytes, closing: bytes, n: int) -> bytes:
    return b'{"t":"call","name":"move","args":[[' + opening * n + closing * n + b'],{"D":[]}],"line":1}'


SHAPES = {
    "colliding ints in a set": lambda n: _call([[{"S": [k * (2**61 - 1) for k in range(1, n)]}], {"D": []}]),
    "colliding ints as dict keys": lambda n: _call([[{"D": [[k * (2**61 - 1), k] for k in range(1, n)]}], {"D": []}]),
    "colliding tuples as keys": lambda n: _call([[{"S": [{"T": [k * (2**61 - 1), -1]} for k in range(1, n)]}],
                                                 {"D": []}]),
    "look-alike opaque values in a set": lambda n: _call([[{"S": [{"O": f"ValueError({10**6 + k})"}
                                                                  for k in range(n)]}], {"D": []}]),
    "look-alike opaque dict keys": lambda n: _call([[{"D": [[{"O": f"<x {k:08d}>"}, k] for k in range(n)]}],
                                                    {"D": []}]),
    "deep nesting": lambda n: _deep(b"[", b"]", n),
    "deep tagged nesting": lambda n: _deep(b'{"T":[', b"]}", n),
    "wide list": lambda n: _call([[list(range(n))], {"D": []}]),
    "huge numbers": lambda n: _call([[10 ** min(n, 4000) for _ in range(20)], {"D": []}]),
    "many tiny calls": lambda n: [_call([[k], {"D": []}]) for k in range(min(n, 3000))],
    "garbage after a call": lambda n: [_call([[1], {"D": []}]), Raw(b"\xff" * n)],
    "not a call": lambda n: {"t": "call", "name": "move", "args": {"D": [[1, 2]] * n}},
    "unknown tag": lambda n: _call([[{"Q": list(range(n))}], {"D": []}]),
    "kwargs with unhashable keys": lambda n: _call([[], {"D": [[[1], 1]] * min(n, 10)}]),
}


class _Plug:
    """The host's end of a plan socket whose other end is closed: replies vanish, as to a dead child."""

    def __init__(self):
        self.ours, theirs = socket.socketpair()
        theirs.close()
        self.out_r, out_w = os.pipe()
        os.close(out_w)

    def close(self):
        self.ours.close()
        os.close(self.out_r)


def _host() -> CallHost:
    return CallHost({"move": lambda *args, **kwargs: None}, {"move"}, (), 10**9, time.monotonic() + 3600, 3600.0)


def _feed_once(data: bytes, traced: bool) -> tuple[float, int, _Watch]:
    plug = _Plug()
    worker = type("Worker", (), {"plan": plug.ours, "out_r": plug.out_r})()
    watch = _Watch(None, worker, _host(), BUDGETS)
    # A collection of the test process's own heap (large after thousands of tests) is not the message's
    # cost, so none runs inside the window; cycles the host makes are few and freed after it.
    collecting = gc.isenabled()
    gc.disable()
    if traced:
        tracemalloc.start()
    start = time.thread_time()
    try:
        for offset in range(0, len(data), 65536):  # as _receive gets it: at most 64 KiB a read
            if watch.verdict is not None or watch.final is not None:
                break
            watch._messages(data[offset:offset + 65536])
        cpu = time.thread_time() - start
        peak = tracemalloc.get_traced_memory()[1] if traced else 0
    finally:
        if traced:
            tracemalloc.stop()
        if collecting:
            gc.enable()
        plug.close()
    return cpu, peak, watch


def _feed(data: bytes) -> tuple[float, int, _Watch]:
    """The host's thread CPU and peak traced memory for `data`, and the watch that read it.

    CPU is taken from a run without tracemalloc, which multiplies the host's CPU five- to sevenfold
    (and so would make the bound measure the tracer); memory from a second, traced run."""
    cpu, _, watch = _feed_once(data, traced=False)
    _, peak, _ = _feed_once(data, traced=True)
    return cpu, peak, watch


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.sampled_from(sorted(SHAPES)), st.integers(1, 40_000))
def test_the_host_spends_time_and_memory_linear_in_a_hostile_messages_bytes(shape, n):
    built = SHAPES[shape](n)
    parts = built if isinstance(built, list) else [built]
    data = b"".join(p if isinstance(p, Raw) else _frame(p) for p in parts)
    cpu, peak, watch = _feed(data)
    assert cpu <= CPU_FIXED + CPU_PER_BYTE * len(data), (shape, n, len(data), cpu)
    assert peak <= MEMORY_FIXED + MEMORY_PER_BYTE * len(data), (shape, n, len(data), peak)
    if watch.verdict is not None:  # refused: a clean outcome the plan's result reports
        assert watch.verdict["status"] in ("error", "budget_exceeded") and watch.verdict["error"]["type"]


@given(st.binary(max_size=4096))
def test_random_bytes_from_the_child_are_an_outcome_never_an_exception(data):
    cpu, _, watch = _feed(data)
    assert cpu <= CPU_FIXED + CPU_PER_BYTE * len(data)
    assert watch.verdict is None or watch.verdict["status"] in ("error", "budget_exceeded")


def test_colliding_keys_and_look_alike_stand_ins_are_refused_or_cheap():
    """The two shapes that once cost the host minutes, at the size of a 1 MB message."""
    for shape in ("colliding ints in a set", "look-alike opaque values in a set"):
        data = _frame(SHAPES[shape](40_000))
        cpu, _, watch = _feed(data)
        assert cpu < 1.0, (shape, cpu)
    assert "hash value" in _feed(_frame(SHAPES["colliding ints in a set"](40_000)))[2].verdict["error"]["message"]


def test_printed_text_riding_on_many_messages_is_kept_only_up_to_the_printed_budget():
    """A compromised child may attach printed text to every call; the host keeps no more than the budget."""
    message = {**_call([[1], {"D": []}]), "printed": "p" * 50_000}
    _, peak, watch = _feed(_frame(message) * 40)
    assert watch.printed_chars == BUDGETS.printed and sum(map(len, watch.printed)) == BUDGETS.printed
    assert peak < 8 << 20


def test_a_deadline_passed_while_decoding_stops_the_host_within_one_batch_of_nodes():
    import pytest

    from reference.sandbox.host import HostBudgetExceeded
    plug = _Plug()
    host = _host()
    host.deadline = time.monotonic() - 1
    watch = _Watch(None, type("Worker", (), {"plan": plug.ours, "out_r": plug.out_r})(), host, BUDGETS)
    try:
        with pytest.raises(HostBudgetExceeded) as caught:
            watch._messages(_frame(_call([[list(range(50_000))], {"D": []}])))
    finally:
        plug.close()
    assert caught.value.kind == "TimeBudgetExceeded" and not host.actions  # the call never ran
