"""reference/quoting.py: the prompt's quoted names and view JSON follow their stated rules, and on every input
they equal Python's ascii() and json.dumps(sort_keys=True), which recorded runs were built with."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, strategies as st

from reference.quoting import json_float, quote_list, quote_name, view_json

TEXTS = st.text(st.characters(blacklist_categories=("Cs",)), max_size=12)  # a lone surrogate is no JSON text (V1)
FLOATS = st.floats(allow_nan=False, allow_infinity=False)
VALUES = st.one_of(TEXTS, st.integers(), FLOATS, st.booleans(), st.none(), st.lists(st.one_of(TEXTS, FLOATS)))


@pytest.mark.parametrize("name, quoted", [
    ("block", "'block'"), ("it's", "\"it's\""), ("'\"", "'\\'\"'"), ("a\\b", "'a\\\\b'"), ("\t\n\r", "'\\t\\n\\r'"),
    ("\x00\x1f\x7f", "'\\x00\\x1f\\x7f'"), ("K\u00fcche", "'K\\xfcche'"), ("\u3000", "'\\u3000'"),
    ("\U0001f600", "'\\U0001f600'"), ("", "''")])
def test_a_name_is_quoted_by_code_point(name, quoted):
    assert quote_name(name) == quoted


@given(st.lists(TEXTS, max_size=4))
def test_the_quoted_list_is_python_s_ascii_of_the_list(names):
    assert quote_list(names) == ascii(names)


@pytest.mark.parametrize("x, text", [
    (0.25, "0.25"), (12.0, "12.0"), (-0.0, "-0.0"), (0.0001, "0.0001"), (1e-05, "1e-05"), (1e15, "1000000000000000.0"),
    (1e16, "1e+16"), (2.5e16, "2.5e+16"), (5e-324, "5e-324"), (1.7976931348623157e308, "1.7976931348623157e+308"),
    (0.1, "0.1"), (123456789012345.6, "123456789012345.6")])
def test_a_float_is_its_shortest_round_trip_digits_in_the_stated_layout(x, text):
    assert json_float(x) == text


def test_a_float_that_is_no_json_number_is_refused():
    for x in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(ValueError):
            json_float(x)


@given(st.dictionaries(TEXTS, VALUES, max_size=5))
def test_the_view_json_is_json_dumps_with_sorted_keys(obj):
    assert view_json(obj) == json.dumps(obj, sort_keys=True)


def test_the_view_json_escapes_by_code_point_and_sorts_keys_by_code_point():
    assert view_json({"\u00e9": 1, "Z": "\x7f\U0001f600", "a": [True, None]}) == (
        '{"Z": "\\u007f\\ud83d\\ude00", "a": [true, null], "\\u00e9": 1}')
