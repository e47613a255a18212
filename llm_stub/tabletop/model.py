"""The scripted tabletop LLM: a noisy code-writing expert and a reporter that read only their prompts.

`ScriptedTabletopLLM.complete(request)` answers DAHLIA's requests by purpose:
"code_plan" (a complete plan, or a repair plan when the prompt carries feedback),
"parse_obj_name" / "parse_position" / "parse_function" (Table II's LMPs), and
"report" / "parse_completion" (the reporter, `llm_stub.tabletop.reporter`).
Every random choice comes from a stream seeded by the request's key and seed, so
the same prompt gives the same answer and nothing else can influence it. The error
model and its prompt-dependent effects are in docs/llm-stub.md, tabletop card.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass

from llm_stub.tabletop import adapt
from llm_stub.tabletop import reporter as tabletop_reporter
from llm_stub.tabletop.plans import HELPERS, Slips, Writer, break_syntax
from llm_stub.tabletop.repair import repair_plan
from llm_stub.tabletop.tasks import AREAS, SKILL_CUES, TABLE, colour_of, family_of, kind_of
from reference.llm import LLMRequest, LLMResponse
from reference.rng import seeded_rng

# ---- the error model (calibrated once on CaP, original pool; docs/llm-stub.md, tabletop card) -----------------
# Per family: (concept, geometry) slip rates of a plan at the reference novelty and length below.
# The a-priori guesses the calibration scales (written before any run; `lhref bench dahlia-calibrate`).
CALIBRATION_PRIOR = {
    "stack_all": (0.02, 0.02), "stack_by_size": (0.30, 0.20), "stack_by_colour": (0.25, 0.15),
    "stack_selected": (0.30, 0.15), "stack_relative": (0.45, 0.40), "move_area": (0.15, 0.15),
    "move_size_area": (0.25, 0.20), "bowls_matching": (0.40, 0.20), "bowls_mismatching": (0.50, 0.25),
    "alternating": (0.40, 0.30),
}
# Seen families (A-J): a grid search of one multiplier per family on CaP over seeds 0-49, matching DAHLIA
# Table III's CaP row (docs/llm-stub.md, tabletop card, "Calibration"); nothing else was fitted.
CALIBRATED = {
    "alternating": (0.4, 0.3), "bowls_matching": (0.95, 0.5), "bowls_mismatching": (0.875, 0.438),
    "move_area": (0.375, 0.375), "move_size_area": (0.625, 0.5), "stack_all": (0.005, 0.005),
    "stack_by_colour": (0.25, 0.15), "stack_by_size": (0.225, 0.15), "stack_relative": (0.95, 0.95),
    "stack_selected": (0.45, 0.225),
}
# Unseen families (G1-G10): relative difficulties written down before any run, times the mean multiplier the
# seen families needed (SEEN_SCALE, computed); Table IV was never used to set them.
UNSEEN_PRIOR = {
    "pyramid": (0.60, 0.50), "cube": (0.45, 0.35), "circle_zone": (0.40, 0.35), "circle_ball": (0.40, 0.35),
    "concentric": (0.60, 0.45), "groups": (0.50, 0.40), "odd_counts": (0.45, 0.35), "majority": (0.35, 0.25),
    "bisector": (0.75, 0.60), "fixtures": (0.75, 0.55),
}
SEEN_SCALE = sum(CALIBRATED[f][0] / CALIBRATION_PRIOR[f][0] for f in CALIBRATED) / len(CALIBRATED)
BASE_RATES = {**CALIBRATED, **{f: (min(0.95, c * SEEN_SCALE), min(0.95, g * SEEN_SCALE))
                               for f, (c, g) in UNSEEN_PRIOR.items()}}


@dataclass(frozen=True)
class Mechanism:
    """How the prompt's examples shape the slips (llm_stub.tabletop.adapt; docs/llm-stub.md, tabletop card).

    concept/geometry = base rate x (novelty / NOVELTY_REF) ** novelty_power
                                 x (unexplained statements / LENGTH_REF) ** length_power x horizon.
    ``novelty_power`` is the main parameter: 0 makes the examples irrelevant, 1 is the calibrated model."""

    novelty_power: float = 1.0
    length_power: float = 1.0


NOVELTY_REF = 0.5  # normalisers only: the novelty and plan length at which a family's rates are its base rates
LENGTH_REF = 6
PARSE_RATE = 0.03  # wrong colour / wrong size word, each, where the family reads one
FORGET_RATE = 0.5  # no uncovering, scaled by the distance to the nearest example that uncovers (1 without one)
HELPER_RATE = 0.25  # the plan calls a helper it does not define (parse_function must supply it)
SYNTAX_RATE = 0.02
HELPER_FUNCTION_SLIP = 0.05  # parse_function writes a helper with an off-by-one
USES_COLOUR = frozenset({"stack_all", "stack_by_size", "stack_selected", "stack_relative", "alternating"})
USES_SIZE = frozenset({"stack_by_size", "stack_selected", "move_size_area"})

RULE = re.compile(r"^# -{10,}$", re.M)


def sections(text: str) -> dict[str, str]:
    """Appendix A's '# ----- / # Title / # -----' sections of a prompt, by title."""
    parts = RULE.split(text)
    found = {}
    for i in range(1, len(parts) - 1, 2):
        found[parts[i].strip().lstrip("# ").strip()] = parts[i + 1].strip("\n")
    return found


def current_task(text: str) -> tuple[list[str], str]:
    """The objects line and the instruction of the current task (the last 'objects = [...]' of the prompt)."""
    match = None
    for match in re.finditer(r"^objects = (\[.*\])\n# (.+)$", text, flags=re.M):
        pass
    if match is None:
        return [], ""
    try:
        names = ast.literal_eval(match.group(1))
    except (ValueError, SyntaxError):
        names = []
    return [n for n in names if isinstance(n, str)], match.group(2).strip()


def examples_of(text: str) -> list[str]:
    """The example plans of the prompt, in prompt order (numbered '# i. title' blocks)."""
    body = sections(text).get("Task Examples")
    if body is None:  # the CaP layout has no section rules: the examples run up to the current task
        start = text.find("# 1. ")
        body = text[start:text.rfind("objects = ")] if start >= 0 else ""
    return [b for b in re.split(r"^# \d+\. .*$", body, flags=re.M) if b.strip()]


def shown_examples(text: str) -> list[adapt.ShownExample]:
    return [e for e in (adapt.read_example(b) for b in examples_of(text)) if e is not None]


def slip_rates(family: str, adaptation: adapt.Adaptation, plan_length: int, n_objects: int,
               mechanism: Mechanism = Mechanism(), rates: dict | None = None) -> dict[str, float]:
    """The probability of each slip for this prompt (docs/llm-stub.md, tabletop card, "Mechanism")."""
    concept, geometry = (rates or BASE_RATES)[family]
    unexplained = max(1, plan_length - adaptation.explained)
    horizon = max(0.6, 1.0 + 0.04 * (n_objects - 6))
    factor = ((adaptation.novelty / NOVELTY_REF) ** mechanism.novelty_power
              * (unexplained / LENGTH_REF) ** mechanism.length_power * horizon)
    return {"concept": min(0.95, concept * factor), "geometry": min(0.95, geometry * factor)}


def draw_slips(rng, family: str, rates: dict[str, float], forget: float) -> Slips:
    """One sample's mistakes."""
    return Slips(
        colour=family in USES_COLOUR and rng.random() < PARSE_RATE,
        size=family in USES_SIZE and rng.random() < PARSE_RATE,
        geometry=rng.random() < rates["geometry"],
        concept=rng.random() < rates["concept"],
        forget=rng.random() < forget,
        helper=rng.random() < HELPER_RATE,
        syntax=rng.random() < SYNTAX_RATE,
    )


def write_plan(text: str, rng, rates: dict | None = None, mechanism: Mechanism = Mechanism()) -> str:
    """A complete code plan for the current task: the family's skill, adapted from the nearest example, with
    slips whose odds the prompt sets; a repair plan when the prompt carries residuals."""
    names, instruction = current_task(text)
    found = family_of(instruction)
    if found is None:
        return "# I cannot map this instruction to a plan.\nprint('unsupported instruction')\n"
    family, slots = found
    feedback = sections(text).get("Feedback from the Previous Episodes", "")
    covers = any(kind_of(n) in ("cloth", "basket") for n in names)
    prefix = ""
    if feedback:
        kind, repaired = repair_plan(family, feedback, rng)
        if kind == "targeted":
            return f"```python\n{repaired}```\n"
        prefix = repaired  # "rebuild": clear the blocks first, then a fresh plan; "fresh": nothing to clear
    examples = shown_examples(text)
    objects_line = f"objects = {names!r}"
    adaptation = adapt.nearest(examples, instruction, objects_line, family)
    colours = sorted({colour_of(n) for n in names if kind_of(n) in ("block", "zone", "bowl")})
    use_lmps = adaptation.example is not None and adaptation.example.uses("parse_obj_name(")
    clean = getattr(Writer(slots, Slips(), colours, covers, use_lmps), family)()
    uncover = adapt.best_similarity(examples, instruction, objects_line, SKILL_CUES["cover"])
    forget = FORGET_RATE * (1.0 - uncover) if covers else 0.0
    rates_now = slip_rates(family, adaptation, adapt.statements(clean), len(names), mechanism, rates)
    slips = draw_slips(rng, family, rates_now, forget)
    code = prefix + getattr(Writer(slots, slips, colours, covers, use_lmps), family)()
    if slips.syntax:
        code = break_syntax(code)
    return f"```python\n{code}```\n"


# ---- the LMPs (DAHLIA Table II) ------------------------------------------------------------------------


def answer_parse_obj_name(text: str) -> str:
    """Filter the context's names by the colour, size and kind words of the query."""
    found = sections(text)
    query, context = found.get("Query", ""), found.get("Context", "")
    names = re.findall(r"'([^']+ with obj_id \d+)'", context)
    words = set(re.findall(r"[a-z]+", query.lower()))
    wanted = [n for n in names if kind_of(n) and (kind_of(n) in words or kind_of(n) + "s" in words)]
    colours = {w for w in words if w in {colour_of(n) for n in names}}
    if colours:
        wanted = [n for n in wanted if colour_of(n) in colours]
    for size in ("big", "small"):
        if size in words:
            wanted = [n for n in wanted if n.startswith(size + " ")]
    one = "one object name" in query or re.search(r"\bthe \w+ (zone|bowl|ball)\b", query) and "list" not in query
    return repr(wanted[0] if wanted else "") if one else repr(wanted)


def answer_parse_position(text: str) -> str:
    query = sections(text).get("Query", "").lower()
    for name in sorted(AREAS, key=len, reverse=True):
        if name in query:
            return repr(AREAS[name])
    if "centre" in query or "center" in query:
        return repr([0.5, 0.0, 0.0])
    return repr(TABLE)


def answer_parse_function(text: str, rng) -> str:
    """Helpers the stub knows by name (its skill library); others get a definition that raises."""
    match = re.search(r"^([A-Za-z]\w*): used as$", sections(text).get("Function To Write", ""), flags=re.M)
    name = match.group(1) if match else "helper"
    if name in HELPERS:
        source = HELPERS[name]
        if name == "stack_blocks" and rng.random() < HELPER_FUNCTION_SLIP:
            source = source.replace("for obj in objs:", "for obj in objs[:-1]:")
        return f"```python\n{source}```\n"
    return f"```python\ndef {name}(a=None, b=None, c=None):\n    raise ValueError('{name} is not a known skill')\n```\n"


class ScriptedTabletopLLM:
    """The scripted code-writing LLM and reporter of the tabletop (docs/llm-stub.md, tabletop card)."""

    name = "scripted-tabletop-v1"

    def __init__(self, rates: dict | None = None, mechanism: Mechanism = Mechanism(),
                 reporter_tolerance: float | None = None) -> None:
        self.rates = rates  # per-family (concept, geometry) rates; None: BASE_RATES (only calibration passes others)
        self.mechanism = mechanism  # the calibrated model unless a sweep varies its parameters
        self.reporter_tolerance = reporter_tolerance  # None: tabletop_reporter.TOLERANCE (only its calibration varies it)

    def complete(self, request: LLMRequest) -> LLMResponse:
        text = "\n".join(m.content for m in request.messages if m.role != "assistant")
        images = tuple(i for m in request.messages if m.role != "assistant" for i in m.images)
        texts = []
        for i in range(request.n):
            rng = seeded_rng(request.key(), request.seed, i, "scripted-tabletop")
            texts.append(self._answer(request.purpose, text, rng, images))
        return LLMResponse(tuple(texts))

    def _answer(self, purpose: str, text: str, rng, images: tuple[str, ...] = ()) -> str:
        kitchen = _kitchen_answer(purpose, text, rng, images)  # the kitchen subtasks of DAHLIA Table V
        if kitchen is not None:
            return kitchen
        if purpose == "code_plan":
            return write_plan(text, rng, self.rates, self.mechanism)
        if purpose == "parse_obj_name":
            return answer_parse_obj_name(text)
        if purpose == "parse_position":
            return answer_parse_position(text)
        if purpose == "parse_function":
            return answer_parse_function(text, rng)
        if purpose in ("report", "parse_completion"):
            return tabletop_reporter.judge(text, sections(text), images, self.reporter_tolerance)
        return ""


# ---- dispatch hook: the kitchen subtasks (DAHLIA Table V) live in llm_stub.tabletop.kitchen ----------------------
def _kitchen_answer(purpose: str, text: str, rng, images: tuple[str, ...] = ()) -> str | None:
    """A kitchen instruction gets the kitchen skills and reporter; None leaves every other request unchanged."""
    from llm_stub.tabletop import kitchen, kitchen_reporter
    if purpose == "code_plan":
        names, instruction = current_task(text)
        if kitchen.read(instruction) is None:
            return None
        feedback = sections(text).get("Feedback from the Previous Episodes", "")
        return kitchen.write_plan(names, instruction, feedback, rng)
    if purpose in ("report", "parse_completion"):
        found = sections(text)
        if kitchen.read(found.get("Task Instruction", found.get("Goal", "")).strip()) is None:
            return None
        return kitchen_reporter.judge(found, images)
    return None
