"""The scripted household LLM against its model card: it knows only its own tables, and every
documented error rate is measured on a few thousand samples and compared with the card's figure."""

import ast
import math
import re
from pathlib import Path

import pytest

from llm_stub.household import ScriptedHouseholdLLM
from llm_stub.household import error_model as stub
from reference import prompts
from reference.llm import LLMRequest
from reference.parsing import parse_action, parse_plan

ROOT = Path(__file__).resolve().parents[1]
N = 4000

OBS = ("room: kitchen (2)\nholding: nothing\nclose to: nothing\n"
       "see: kitchen_table (12); plate (100) on kitchen_table (12); fridge (11) [CLOSED]\n"
       "rooms: kitchen (2); livingroom (3); bedroom (4)")
OBS_CLOSE = OBS.replace("close to: nothing", "close to: plate (100)")


def card_rates() -> dict[str, float]:
    """The model card's rate column (first percentage of the row), keyed by its constant."""
    text = (ROOT / "docs" / "llm-stub.md").read_text(encoding="utf-8")
    household = text.split("# Model card: the scripted tabletop LLM")[0]
    rates = {}
    for line in household.splitlines():
        m = re.match(r"^\|[^|]*\|\s*([0-9.]+)%[^|]*\|\s*`(P_[A-Z_]+)`", line)
        if m:
            rates[m.group(2)] = float(m.group(1)) / 100.0
    return rates


def near(measured: float, expected: float, n: int) -> bool:
    """Within four binomial standard deviations (plus a hair for p near 0)."""
    return abs(measured - expected) <= 4.0 * math.sqrt(max(expected * (1 - expected), 1e-4) / n) + 1e-3


def answers(messages, purpose: str, temperature: float, n: int = N, seed: int = 0, llm=None) -> tuple[str, ...]:
    return (llm or ScriptedHouseholdLLM()).complete(LLMRequest(messages, purpose, n, temperature, seed)).texts


def test_llm_stub_imports_nothing_from_worlds():
    for path in sorted((ROOT / "llm_stub").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            for name in names:
                assert name != "worlds" and not name.startswith("worlds."), f"{path.name} imports {name}"
            if isinstance(node, ast.Call) and getattr(node.func, "id", "") in ("__import__", "import_module"):
                raise AssertionError(f"{path.name} imports dynamically")


def test_card_lists_every_rate_at_the_codes_value():
    card = card_rates()
    for name in ("P_FORGET_GOAL", "P_WRONG_OBJECT", "P_GENERAL_MISREAD", "P_JUNK_LINE", "P_ALTERNATIVE_ODD",
                 "P_SKIP_STEP", "P_WRONG_ID", "P_UNPARSEABLE", "P_FUTURE_OFF", "P_FUTURE_WILD"):
        assert name in card, f"{name} missing from the card"
        assert card[name] == pytest.approx(getattr(stub, name)), name


def _proposal_rates(obs: str, subtask: str, history=(), llm=None) -> dict[str, float]:
    texts = answers(prompts.propose_actions_prompt("Put the plate in the dishwasher.", subtask, obs, list(history)),
                    "propose_actions", 0.0, llm=llm)
    counts = {"prose": 0, "skip": 0, "wrong_id": 0, "best": 0}
    for t in texts:
        action, _ = parse_action(t)
        if action is None:
            counts["prose"] += 1
        elif action.startswith("[Grab] <plate> (100)") and obs == OBS:
            counts["skip"] += 1
        elif "(100)" not in action:
            counts["wrong_id"] += 1
        else:
            counts["best"] += 1
    return {k: v / len(texts) for k, v in counts.items()}


def test_proposal_errors_match_the_card_at_temperature_zero():
    card = card_rates()
    walk = _proposal_rates(OBS, "Acquire(plate, kitchen_table)")  # best action: a walk with a grab after it
    assert near(walk["prose"], card["P_UNPARSEABLE"], N)
    assert near(walk["skip"], (1 - card["P_UNPARSEABLE"]) * card["P_SKIP_STEP"], N)
    assert near(walk["wrong_id"], (1 - card["P_UNPARSEABLE"]) * card["P_WRONG_ID"], N)
    grab = _proposal_rates(OBS_CLOSE, "Acquire(plate, kitchen_table)")  # best action: a grab (no walk to skip)
    assert near(grab["wrong_id"], (1 - card["P_UNPARSEABLE"]) * card["P_WRONG_ID"], N)  # not P_SKIP + P_WRONG_ID


def test_the_horizon_factor_applies_to_a_proposal_after_a_history():
    g = 0.5
    llm = ScriptedHouseholdLLM(horizon_growth=g)
    history = ["[Walk] <kitchen> (2)", "[Walk] <kitchen_table> (12)"]
    rates = _proposal_rates(OBS, "Acquire(plate, kitchen_table)", history, llm)
    h = 1 + g * len(history)
    assert near(rates["prose"], min(1.0, stub.P_UNPARSEABLE * h), N)
    assert near(rates["wrong_id"], (1 - stub.P_UNPARSEABLE * h) * stub.P_WRONG_ID * h, N)


def _plans(goal: str, llm=None, seed: int = 0) -> list[list[str]]:
    texts = answers(prompts.plan_prompt(goal, OBS, "direct"), "plan", 0.7, seed=seed, llm=llm)
    return [parse_plan(t).items for t in texts]


def test_goal_reading_errors_match_the_card():
    card = card_rates()
    plans = _plans("Put the plate in the dishwasher.")
    forgot = sum(not any(s.startswith("Place(") for s in p) for p in plans) / N
    wrong = sum(any(s.startswith("Place(") and not s.startswith("Place(plate,") for s in p) for p in plans) / N
    assert near(forgot, card["P_FORGET_GOAL"], N)
    assert near(wrong, (1 - card["P_FORGET_GOAL"]) * card["P_WRONG_OBJECT"], N)
    texts = answers(prompts.plan_prompt("Put the plate in the dishwasher.", OBS, "direct"), "plan", 0.7)
    assert near(sum("check that everything" in t for t in texts) / N, card["P_JUNK_LINE"], N)


def test_a_novel_object_is_misnamed_at_the_card_rate():
    card = card_rates()
    plans = _plans("Put the water glass in the dishwasher.")
    wrong = sum(any(s.startswith("Place(") and not s.startswith("Place(water_glass,") for s in p) for p in plans) / N
    assert near(wrong, (1 - card["P_FORGET_GOAL"]) * card["P_WRONG_OBJECT"], N)


def test_an_unfamiliar_phrasing_is_misread_at_the_card_rate():
    card = card_rates()
    plans = _plans("Put the clothes shirt in the washing machine.")
    placed = [s for p in plans for s in p if s.startswith("Place(")]
    misread = sum(not s.endswith(", washing_machine)") for s in placed) / N
    kept = 1 - card["P_FORGET_GOAL"]
    assert near(misread, kept * card["P_GENERAL_MISREAD"], N)
    familiar = [s for p in _plans("Put the clothes shirt in the closet.") for s in p if s.startswith("Place(")]
    assert all(s.endswith(", closet)") for s in familiar)


def test_alternatives_carry_only_subtask_lines_and_odd_places_at_the_card_rate():
    card = card_rates()
    messages = prompts.alternatives_prompt("Put the plate in the dishwasher.", "Acquire(plate, kitchen_cabinet)",
                                           ["Place(plate, dishwasher)"], 1)
    texts = answers(messages, "alternatives", 0.7)
    for t in texts:
        lines = t.splitlines()
        assert len(lines) == 2 and lines[1] == "Place(plate, dishwasher)", t
    odd = sum(t.split(", ")[1].split(")")[0] in ("sofa", "desk", "shelf", "nightstand") for t in texts) / N
    assert near(odd, card["P_ALTERNATIVE_ODD"] * 4 / 6, N)


def test_future_lengths_err_at_the_card_rates():
    card = card_rates()
    messages = prompts.future_prompt("Put the plate in the dishwasher.", "Acquire(plate, kitchen_table)", OBS, [],
                                     "[Walk] <plate> (100)")
    lengths = [0 if t == "DONE" else len(t.splitlines()) for t in answers(messages, "future", 0.8)]
    typical = max(set(lengths), key=lengths.count)
    off = sum(abs(n - typical) == 1 for n in lengths) / N
    other = sum(n != typical for n in lengths) / N
    wild_hits_typical = 1 / 10
    assert near(other, card["P_FUTURE_OFF"] + card["P_FUTURE_WILD"] * (1 - wild_hits_typical), N)
    assert off >= card["P_FUTURE_OFF"] - 0.03


def test_goal_reading_correlation():
    goal = "Put the plate in the dishwasher, put the mug on the kitchen table and put the salmon in the fridge."
    episode = ScriptedHouseholdLLM(goal_correlation="episode", horizon_growth=0.0)
    a = [tuple(p) for p in _plans(goal, episode, seed=5)]
    cot = answers(prompts.cot_plan_prompt(goal, OBS, []), "cot_plan", 0.0, n=1, seed=5, llm=episode)[0]
    needs = cot.splitlines()[0]
    placed = {s.split("(")[1].split(",")[0] + "/" + s.split(", ")[1].rstrip(")") for s in a[0] if s.startswith("Place(")}
    assert all(f"{o.split('/')[0]} " in needs for o in placed)  # the CoT plan reads the goal as the planner did
    assert len({frozenset(s for s in p if s.startswith("Place(")) for p in a}) == 1  # one reading per episode
    # over episode seeds, the persistent reading forgets a clause at the same per-clause rate
    forgot = 0
    for seed in range(1000):
        text = answers(prompts.plan_prompt("Put the plate in the dishwasher.", OBS, "direct"), "plan", 0.7, n=1,
                       seed=seed, llm=episode)[0]
        forgot += "Place(" not in text
    assert near(forgot / 1000, stub.P_FORGET_GOAL, 1000)
    independent = ScriptedHouseholdLLM(goal_correlation="independent", horizon_growth=0.0)
    b = _plans(goal, independent, seed=5)
    assert len({frozenset(s for s in p if s.startswith("Place(")) for p in b}) > 1


def test_unknown_assumptions_are_refused():
    with pytest.raises(ValueError):
        ScriptedHouseholdLLM(goal_correlation="sometimes")
    with pytest.raises(ValueError):
        ScriptedHouseholdLLM(horizon_growth=float("nan"))
