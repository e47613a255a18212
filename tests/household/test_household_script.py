"""Script lines: VirtualHome's syntax, `(1.229)` instances, typed parse errors with line numbers."""

import pytest

from worlds.household import ScriptError, State, attempt, parse_line, parse_script
from worlds.household.execute import DISPATCH
from worlds.household.testing import tiny_scene
from worlds.household.vocabulary import ACTION_ARITY


def test_parses_one_and_two_argument_lines():
    line = parse_line("[PutIn] <plate> (12) <dishwasher> (7)")
    assert line.action == "PutIn" and line.args == (("plate", 12), ("dishwasher", 7))
    assert str(line) == "[PutIn] <plate> (12) <dishwasher> (7)"


def test_dotted_instances_and_upper_case_actions():
    line = parse_line("[WALK] <dining_room> (1.201)")
    assert line.action == "Walk" and line.args == (("dining_room", 201),)


def test_zero_argument_actions():
    assert parse_line("[StandUp]").args == ()
    assert parse_line("[LOOKAT_SHORT] <tv> (3)").action == "LookAt"


@pytest.mark.parametrize("text, code", [
    ("Walk kitchen", "bad-syntax"),
    ("[Walk] <kitchen>", "bad-syntax"),
    ("[Walk]", "wrong-arity"),
    ("[Walk] <kitchen> (abc)", "bad-syntax"),
    ("[Walk] <kitchen> (11) trailing", "bad-syntax"),
    ("[Fly] <kitchen> (11)", "unknown-action"),
    ("[PutIn] <plate> (12)", "wrong-arity"),
    ("[StandUp] <chair> (3)", "wrong-arity"),
])
def test_malformed_lines_raise_typed_errors(text, code):
    with pytest.raises(ScriptError) as error:
        parse_line(text, 7)
    assert error.value.code == code and error.value.line == 7
    assert "line 7" in str(error.value)


def test_parse_script_skips_titles_and_names_the_bad_line():
    text = "Drink\nI go and drink\n\n[Walk] <kitchen> (2)\n# a comment [x]\n[Grab] <cup>\n"
    with pytest.raises(ScriptError) as error:
        parse_script(text)
    assert error.value.line == 6
    assert [str(l) for l in parse_script(text.replace("[Grab] <cup>\n", ""))] == ["[Walk] <kitchen> (2)"]


def test_every_action_has_an_executor():
    assert set(DISPATCH) == set(ACTION_ARITY)
    assert len(ACTION_ARITY) == 42  # the 41 of issue 3 plus Greet, which VirtualHome also has


def test_attempt_with_bad_text_fails_without_changing_state():
    state = State.from_dict(tiny_scene())
    for text, code in [("nonsense", "bad-syntax"), ("[Fly] <a> (1)", "unknown-action"),
                       ("[Walk] <ghost> (999)", "unknown-object")]:
        ok, same, reason = attempt(state, text)
        assert not ok and same is state and reason.startswith(code)


def test_ids_bind_and_class_names_are_not_checked_as_in_virtualhome():
    state = State.from_dict(tiny_scene())
    ok, after, _ = attempt(state, "[Walk] <banana> (10)")
    assert ok and 10 in after.targets(after.char, "CLOSE")


def test_attempt_rejects_non_lines():
    state = State.from_dict(tiny_scene())
    ok, same, reason = attempt(state, 42)
    assert not ok and same is state and reason.startswith("bad-syntax")


def test_failure_reasons_are_typed_strings():
    state = State.from_dict(tiny_scene())
    ok, _, reason = attempt(state, "[Grab] <apple> (101)")
    assert not ok and reason.code == "not-close" and str(reason).startswith("not-close: ")
    assert reason.message in reason
