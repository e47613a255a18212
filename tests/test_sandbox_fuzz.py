"""Random programs from the plan grammar (docs/sandbox.md, "What a plan can use") always end in a result within the limits."""

import json
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference.sandbox import STATUSES, Budgets, SandboxResult, run_plan

NAMES = ("a", "b", "xs", "d", "s")
BUDGETS = Budgets(steps=20_000, seconds=2.0, memory_bytes=512 << 20, printed=2_000)


class Shelf:
    def __init__(self):
        self.items = {"cup": 1, "pen": 2}

    def names(self):
        return sorted(self.items)

    def move(self, thing, to):
        if not isinstance(thing, str) or thing not in self.items:
            raise LookupError(f"nothing called {str(thing)[:40]!r}")
        self.items[thing] = to if isinstance(to, (int, float)) else 0


atoms = st.one_of(
    st.integers(-3, 12).map(str),
    st.sampled_from(["10**30", "2**64", "-7", "0.5", "1e308", "float('inf')", "float('nan')", "True", "None"]),
    st.text("abc xy'\\\"{}\n\x00é", max_size=6).map(repr),
    st.sampled_from(NAMES),
    st.sampled_from(["names()", "[1, 2, 3]", "'cup'", "{'k': 1}", "{1, 2}", "(1, 'x')", "math.pi", "range(5)"]),
)


def _compound(expr):
    pair = st.tuples(expr, expr)
    return st.one_of(
        st.tuples(expr, st.sampled_from(["+", "-", "*", "/", "//", "%", "**", "==", "<", "in", "and", "or", "is"]),
                  expr).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        expr.map(lambda e: f"(-{e})"), expr.map(lambda e: f"(not {e})"),
        pair.map(lambda p: f"[{p[0]}, {p[1]}]"), pair.map(lambda p: f"({p[0]}, {p[1]})"),
        pair.map(lambda p: f"{{{p[0]}: {p[1]}}}"), pair.map(lambda p: f"{{{p[0]}, {p[1]}}}"),
        pair.map(lambda p: f"{p[0]}[{p[1]}]"), pair.map(lambda p: f"{p[0]}[{p[1]}:]"),
        st.tuples(st.sampled_from(["len", "sorted", "str", "set", "max", "min", "list", "sum", "abs", "int", "round",
                                   "tuple", "dict", "any", "enumerate", "print", "math.sqrt"]), expr)
        .map(lambda t: f"{t[0]}({t[1]})"),
        st.tuples(expr, expr, expr).map(lambda t: f"({t[0]} if {t[1]} else {t[2]})"),
        pair.map(lambda p: f"[x for x in {p[0]} if {p[1]}]"),
        pair.map(lambda p: f"(lambda x: {p[0]})({p[1]})"),
        st.tuples(st.sampled_from(NAMES), st.sampled_from(["", "!r", ":>8", ":.3f", "!r:^9"]))
        .map(lambda t: "f'<{" + t[0] + t[1] + "}>'"),
        pair.map(lambda p: f"move({p[0]}, {p[1]})"),
        st.tuples(expr, st.sampled_from(["append", "pop", "split", "join", "get", "keys", "add", "sort", "upper"]),
                  expr).map(lambda t: f"({t[0]}).{t[1]}({t[2]})"),
        expr.map(lambda e: f"sorted({e}, key=print)"),
    )


expressions = st.recursive(atoms, _compound, max_leaves=6)


def _indent(lines):
    return ["    " + line for line in lines]


def _statements(depth):
    simple = st.one_of(
        st.tuples(st.sampled_from(NAMES), expressions).map(lambda t: [f"{t[0]} = {t[1]}"]),
        st.tuples(st.sampled_from(NAMES), st.sampled_from(["+=", "*=", "-="]), expressions)
        .map(lambda t: [f"{t[0]} {t[1]} {t[2]}"]),
        expressions.map(lambda e: [e]),
        expressions.map(lambda e: [f"print({e})"]),
        st.sampled_from([["break"], ["continue"], ["pass"], ["raise ValueError('no')"], ["assert a, b"]]),
    )
    if depth == 0:
        return simple
    body = st.lists(_statements(depth - 1), min_size=1, max_size=3).map(lambda blocks: sum(blocks, []))
    return st.one_of(
        simple,
        st.tuples(expressions, body).map(lambda t: [f"if {t[0]}:"] + _indent(t[1])),
        st.tuples(expressions, body).map(lambda t: [f"while {t[0]}:"] + _indent(t[1])),
        st.tuples(expressions, body).map(lambda t: [f"for a in {t[0]}:"] + _indent(t[1])),
        st.tuples(body, body, body).map(lambda t: ["try:"] + _indent(t[0]) + ["except Exception as err:"] +
                                        _indent(t[1]) + ["finally:"] + _indent(t[2])),
        st.tuples(expressions, body, expressions).map(lambda t: [f"def f(a, b={t[0]}):"] + _indent(t[1]) +
                                                      _indent([f"return {t[2]}"]) + ["b = f(a)"]),
    )


programs = st.lists(_statements(2), min_size=1, max_size=6).map(
    lambda blocks: "a = 1\nb = 'cup'\nxs = [3, 1, 2]\nd = {'k': 'v'}\ns = {1}\n" + "\n".join(sum(blocks, [])) + "\n")


@settings(max_examples=120, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(programs)
def test_every_random_plan_ends_in_a_result_within_the_limits(code):
    shelf = Shelf()
    start = time.monotonic()
    result = run_plan(code, {"names": shelf.names, "move": shelf.move}, {"move"}, BUDGETS, (LookupError,))
    elapsed = time.monotonic() - start
    assert isinstance(result, SandboxResult) and result.status in STATUSES, code
    assert elapsed < BUDGETS.seconds + 3.0, code
    assert "\n" not in result.reason
    assert len(result.printed) <= BUDGETS.printed and result.steps <= BUDGETS.steps + 1
    assert len(result.actions) <= BUDGETS.actions
    json.dumps(result.as_dict(), allow_nan=False)
    if result.status == "ok":
        assert result.error is None
    else:
        assert set(result.error) == {"type", "message", "line"} and result.error["type"]
