"""Preconditions and effects of every action, as VirtualHome's evolving_graph has them.

Each case: setup lines (must all succeed), then one line, then the expected verdict: success or
the reason code of the first precondition that fails. A failed line must return the same state.
"""

import pytest

from worlds.household import State, attempt
from worlds.household.vocabulary import ACTION_ARITY
from worlds.household.testing import (APPLE, BOOK, BREAD, CHAIR, CHAR, FRIDGE, KITCHEN, KNIFE, LAMP, LIVINGROOM,
                                      MILK, MUG, PLATE, SHIRT, SOFA, TABLE, TV, tiny_scene)

WALK_FRIDGE = "[Walk] <fridge> (10)"
OPEN_FRIDGE = "[Open] <fridge> (10)"
GET_PLATE = [WALK_FRIDGE, OPEN_FRIDGE, "[Grab] <plate> (100)"]
GET_KNIFE = ["[Walk] <cutlery_knife> (104)", "[Grab] <cutlery_knife> (104)"]


def run(*lines):
    state = State.from_dict(tiny_scene())
    for line in lines:
        ok, state, reason = attempt(state, line)
        assert ok, f"{line}: {reason}"
    return state


# (setup, line, expected reason code or None for success)
CASES = [
    ([], "[Walk] <kitchen> (2)", None),
    (["[Walk] <sofa> (13)", "[Sit] <sofa> (13)"], "[Walk] <kitchen> (2)", "sitting"),
    ([], "[Run] <fridge> (10)", None),
    ([], "[Find] <plate> (100)", None),  # far: a walk
    (["[Walk] <bed> (16)", "[Lie] <bed> (16)"], "[Find] <plate> (100)", "sitting"),
    ([], "[Grab] <apple> (101)", "not-close"),
    ([WALK_FRIDGE], "[Grab] <plate> (100)", "inside-closed"),
    ([WALK_FRIDGE], "[Grab] <fridge> (10)", "not-grabbable"),
    (GET_PLATE, "[Grab] <plate> (100)", "already-held"),
    (GET_PLATE + ["[Grab] <milk> (107)", "[Walk] <apple> (101)"], "[Grab] <apple> (101)", "hands-full"),
    ([WALK_FRIDGE], OPEN_FRIDGE, None),
    ([WALK_FRIDGE, OPEN_FRIDGE], OPEN_FRIDGE, "already-open"),
    ([WALK_FRIDGE], "[Close] <fridge> (10)", "already-closed"),
    (["[Walk] <kitchen_table> (11)"], "[Open] <kitchen_table> (11)", "not-openable"),
    ([], OPEN_FRIDGE, "not-close"),
    ([WALK_FRIDGE, "[SwitchOn] <fridge> (10)"], OPEN_FRIDGE, "switched-on"),
    (GET_PLATE + ["[Grab] <milk> (107)", "[Close] <fridge> (10)"], OPEN_FRIDGE, "hands-full"),
    (GET_PLATE, "[PutIn] <plate> (100) <fridge> (10)", None),
    (GET_PLATE + ["[Close] <fridge> (10)"], "[PutIn] <plate> (100) <fridge> (10)", "already-closed"),
    (GET_PLATE, "[PutBack] <plate> (100) <sofa> (13)", "not-close"),
    (GET_PLATE + ["[Walk] <kitchen_table> (11)"], "[PutBack] <plate> (100) <kitchen_table> (11)", None),
    (["[Walk] <kitchen_table> (11)"], "[PutBack] <apple> (101) <kitchen_table> (11)", "not-holding"),
    (GET_PLATE, "[PutObjBack] <plate> (100)", None),
    ([WALK_FRIDGE], "[PutObjBack] <plate> (100)", "not-grabbed"),
    (["[Walk] <tv> (14)"], "[SwitchOn] <tv> (14)", None),
    (["[Walk] <tv> (14)"], "[SwitchOff] <tv> (14)", "already-off"),
    (["[Walk] <tv> (14)", "[SwitchOn] <tv> (14)"], "[SwitchOn] <tv> (14)", "already-on"),
    (["[Walk] <lamp> (15)"], "[SwitchOn] <lamp> (15)", "unplugged"),
    (["[Walk] <sofa> (13)"], "[SwitchOn] <sofa> (13)", "no-switch"),
    (GET_PLATE, "[Drop] <plate> (100)", None),
    (GET_PLATE, "[Release] <plate> (100)", None),
    ([], "[Drop] <plate> (100)", "not-holding"),
    (["[Walk] <sofa> (13)"], "[Sit] <sofa> (13)", None),
    (["[Walk] <sofa> (13)", "[Sit] <sofa> (13)"], "[Sit] <sofa> (13)", "already-sitting"),
    (["[Walk] <kitchen_table> (11)"], "[Sit] <kitchen_table> (11)", "not-sittable"),
    (["[Walk] <chair> (12)", "[Sit] <chair> (12)", "[StandUp]"], "[Sit] <chair> (12)", "occupied"),
    (["[Walk] <bed> (16)"], "[Lie] <bed> (16)", None),
    (["[Walk] <sofa> (13)"], "[Lie] <sofa> (13)", "occupied"),  # three things on it already
    (["[Walk] <chair> (12)"], "[Lie] <chair> (12)", "not-lieable"),
    (["[Walk] <sofa> (13)", "[Sit] <sofa> (13)"], "[StandUp]", None),
    ([], "[StandUp]", "not-sitting"),
    (["[Walk] <bed> (16)", "[Lie] <bed> (16)"], "[Sleep]", None),
    ([], "[WakeUp]", "not-sitting"),
    ([], "[TurnTo] <tv> (14)", None),
    (["[TurnTo] <tv> (14)"], "[LookAt] <tv> (14)", None),
    ([], "[PointAt] <tv> (14)", "not-facing"),
    (["[TurnTo] <tv> (14)"], "[Watch] <tv> (14)", None),
    (["[Walk] <kitchen> (2)", "[TurnTo] <tv> (14)"], "[Watch] <tv> (14)", "other-room"),
    (["[TurnTo] <sofa> (13)"], "[Watch] <sofa> (13)", "not-lookable"),
    (["[Walk] <mug> (102)", "[Grab] <mug> (102)"], "[Drink] <mug> (102)", None),
    (["[Walk] <mug> (102)"], "[Drink] <mug> (102)", "not-holding"),
    (["[Walk] <book> (103)"], "[Drink] <book> (103)", "not-drinkable"),
    (["[Walk] <book> (103)", "[Grab] <book> (103)"], "[Read] <book> (103)", None),
    (["[Walk] <mug> (102)", "[Grab] <mug> (102)"], "[Read] <mug> (102)", "not-readable"),
    (["[Walk] <apple> (101)"], "[Eat] <apple> (101)", None),
    (["[Walk] <book> (103)"], "[Eat] <book> (103)", "not-eatable"),
    (GET_KNIFE, "[Cut] <bread_slice> (106)", None),
    (["[Walk] <bread_slice> (106)"], "[Cut] <bread_slice> (106)", "no-knife"),
    (GET_KNIFE, "[Cut] <cutlery_knife> (104)", "not-eatable"),
    (GET_PLATE + ["[Grab] <milk> (107)"], "[Pour] <milk> (107) <plate> (100)", None),
    ([WALK_FRIDGE, OPEN_FRIDGE], "[Pour] <milk> (107) <plate> (100)", "not-holding"),
    (GET_PLATE + ["[Grab] <milk> (107)"], "[Pour] <milk> (107) <fridge> (10)", "not-recipient"),
    (GET_PLATE, "[Pour] <plate> (100) <milk> (107)", "not-pourable"),
    (["[Walk] <tv> (14)"], "[Type] <tv> (14)", None),
    (["[Walk] <sofa> (13)"], "[Type] <sofa> (13)", "not-typeable"),
    (["[Walk] <sofa> (13)"], "[Touch] <sofa> (13)", None),
    ([WALK_FRIDGE], "[Touch] <plate> (100)", "inside-closed"),
    (["[Walk] <book> (103)", "[Grab] <book> (103)"], "[Wipe] <mug> (102)", None),
    (["[Walk] <mug> (102)"], "[Wipe] <mug> (102)", "empty-hands"),
    (["[Walk] <mug> (102)"], "[Wash] <mug> (102)", None),
    (["[Walk] <mug> (102)"], "[Rinse] <mug> (102)", None),
    ([], "[Scrub] <mug> (102)", "not-close"),
    (["[Walk] <clothes_shirt> (105)"], "[Squeeze] <clothes_shirt> (105)", None),
    (["[Walk] <book> (103)"], "[Squeeze] <book> (103)", "not-squeezable"),
    (["[Walk] <lamp> (15)"], "[PlugIn] <lamp> (15)", None),
    (["[Walk] <lamp> (15)"], "[PlugOut] <lamp> (15)", "already-plugged-out"),
    (["[Walk] <sofa> (13)"], "[PlugIn] <sofa> (13)", "no-plug"),
    (["[Walk] <clothes_shirt> (105)", "[Grab] <clothes_shirt> (105)"], "[PutOn] <clothes_shirt> (105)", None),
    (["[Walk] <book> (103)", "[Grab] <book> (103)"], "[PutOn] <book> (103)", "not-clothes"),
    (["[Walk] <clothes_shirt> (105)", "[Grab] <clothes_shirt> (105)", "[PutOn] <clothes_shirt> (105)"],
     "[PutOff] <clothes_shirt> (105)", None),
    ([], "[PutOff] <clothes_shirt> (105)", "not-worn"),
    (["[Walk] <sofa> (13)"], "[Push] <sofa> (13)", None),
    (["[Walk] <tv> (14)"], "[Push] <tv> (14)", None),  # Push needs no MOVABLE in VirtualHome
    (["[Walk] <tv> (14)"], "[Pull] <tv> (14)", "not-movable"),
    (["[Walk] <chair> (12)"], "[Move] <chair> (12)", None),
    ([], "[Greet] <sofa> (13)", "not-person"),
    ([WALK_FRIDGE, OPEN_FRIDGE], "[Grab] <plate> (100)", None),
    ([WALK_FRIDGE, OPEN_FRIDGE], "[Close] <fridge> (10)", None),
    (["[Walk] <tv> (14)", "[SwitchOn] <tv> (14)"], "[SwitchOff] <tv> (14)", None),
    (["[TurnTo] <tv> (14)"], "[PointAt] <tv> (14)", None),
    (["[Walk] <mug> (102)"], "[Scrub] <mug> (102)", None),
    (["[Walk] <sofa> (13)"], "[Pull] <sofa> (13)", None),
    (["[Walk] <tv> (14)"], "[PlugOut] <tv> (14)", None),
    (["[Walk] <bed> (16)", "[Lie] <bed> (16)"], "[WakeUp]", None),
    (["[Walk] <bed> (16)"], "[Sleep]", "not-sitting"),
    ([], "[TurnTo] <ghost> (999)", "unknown-object"),
]


@pytest.mark.parametrize("setup, line, expected", CASES, ids=[f"{i}:{c[1]}" for i, c in enumerate(CASES)])
def test_action_verdicts(setup, line, expected):
    state = run(*setup)
    before = state.to_dict()
    ok, after, reason = attempt(state, line)
    if expected is None:
        assert ok, reason
        assert reason is None
    else:
        assert not ok and reason.split(":")[0] == expected, reason
        assert after is state and state.to_dict() == before


def test_every_action_has_a_success_case_and_a_failure_case():
    def name(line):
        return line[1:line.index("]")]
    succeeding = {name(c[1]) for c in CASES if c[2] is None}
    failing = {name(c[1]) for c in CASES if c[2] is not None}
    missing_success = set(ACTION_ARITY) - succeeding - {"Greet"}  # tiny_scene has no person
    assert not missing_success
    assert len(failing) >= 30


def test_walk_moves_the_character_and_what_it_holds():
    state = run(*GET_PLATE, "[Walk] <sofa> (13)")
    assert state.room_of(CHAR) == LIVINGROOM
    assert state.targets(PLATE, "INSIDE") == (LIVINGROOM,)
    assert SOFA in state.targets(CHAR, "CLOSE") and CHAR in state.targets(SOFA, "CLOSE")
    assert FRIDGE not in state.targets(CHAR, "CLOSE") and CHAR not in state.sources(FRIDGE, "CLOSE")


def test_walking_to_an_openable_makes_its_content_close():
    state = run(WALK_FRIDGE)
    assert {PLATE, MILK} <= set(state.targets(CHAR, "CLOSE"))


def test_grab_takes_the_object_off_its_support_into_the_right_hand_first():
    state = run(*GET_PLATE)
    assert state.targets(CHAR, "HOLDS_RH") == (PLATE,)
    assert state.targets(PLATE, "INSIDE") == (KITCHEN,)
    assert state.grab_origin(PLATE) == (FRIDGE, "INSIDE")
    state = run(*GET_PLATE, "[Grab] <milk> (107)")
    assert state.targets(CHAR, "HOLDS_LH") == (MILK,)


def test_put_in_and_put_back_place_the_object():
    inside = run(*GET_PLATE, "[PutIn] <plate> (100) <fridge> (10)")
    assert FRIDGE in inside.targets(PLATE, "INSIDE") and not inside.held()
    on = run(*GET_PLATE, "[Walk] <kitchen_table> (11)", "[PutBack] <plate> (100) <kitchen_table> (11)")
    assert TABLE in on.targets(PLATE, "ON")
    back = run(*GET_PLATE, "[PutObjBack] <plate> (100)")
    assert FRIDGE in back.targets(PLATE, "INSIDE") and back.grab_origin(PLATE) is None


def test_put_obj_back_out_of_reach_is_a_no_op_success_as_in_virtualhome():
    state = run(*GET_PLATE, "[Walk] <sofa> (13)")
    ok, after, _ = attempt(state, "[PutObjBack] <plate> (100)")
    assert ok and after is state


def test_state_changing_actions():
    opened = run(WALK_FRIDGE, OPEN_FRIDGE)
    assert opened.has_state(FRIDGE, "OPEN") and not opened.has_state(FRIDGE, "CLOSED")
    assert run(WALK_FRIDGE, OPEN_FRIDGE, "[Close] <fridge> (10)").has_state(FRIDGE, "CLOSED")
    assert run("[Walk] <tv> (14)", "[SwitchOn] <tv> (14)").has_state(TV, "ON")
    assert run("[Walk] <lamp> (15)", "[PlugIn] <lamp> (15)").has_state(LAMP, "PLUGGED_IN")
    washed = run("[Walk] <mug> (102)", "[Wash] <mug> (102)")
    assert washed.has_state(MUG, "CLEAN") and not washed.has_state(MUG, "DIRTY")
    seated = run("[Walk] <chair> (12)", "[Sit] <chair> (12)")
    assert seated.has_state(CHAR, "SITTING") and CHAIR in seated.targets(CHAR, "ON")
    assert TABLE in seated.targets(CHAR, "FACING")  # sitting faces what the chair faces
    assert not run("[Walk] <chair> (12)", "[Sit] <chair> (12)", "[StandUp]").has_state(CHAR, "SITTING")
    worn = run("[Walk] <clothes_shirt> (105)", "[Grab] <clothes_shirt> (105)", "[PutOn] <clothes_shirt> (105)")
    assert CHAR in worn.targets(SHIRT, "ON") and not worn.held()
    dropped = run(*GET_PLATE, "[Drop] <plate> (100)")
    assert dropped.targets(PLATE, "INSIDE") == (KITCHEN,) and not dropped.held()
    poured = run(*GET_PLATE, "[Grab] <milk> (107)", "[Pour] <milk> (107) <plate> (100)")
    assert PLATE in poured.targets(MILK, "INSIDE")


def test_checks_only_actions_leave_the_state_as_is():
    state = run("[Walk] <book> (103)", "[Grab] <book> (103)")
    for line in ("[Read] <book> (103)", "[Touch] <sofa> (13)", "[Push] <sofa> (13)"):
        ok, after, _ = attempt(state, line)
        assert ok and after.to_dict() == state.to_dict()


def test_find_when_close_only_turns():
    state = run("[Walk] <kitchen_table> (11)", "[TurnTo] <chair> (12)")
    _, after, _ = attempt(state, "[Find] <apple> (101)")
    assert APPLE in after.targets(CHAR, "CLOSE") and not after.targets(CHAR, "FACING")
    assert after.room_of(CHAR) == KITCHEN


def test_knife_and_bread_ids_are_what_the_cases_use():
    state = State.from_dict(tiny_scene())
    assert state.node(KNIFE).class_name == "cutlery_knife" and state.node(BREAD).class_name == "bread_slice"
    assert state.node(BOOK).class_name == "book"
