"""DAHLIA's planner/reporter episodic loop (DAHLIA Sec. III-A, III-C, III-D; Appendix A).

Episode (Sec. III-A): prompt -> the LLM writes a complete code plan -> the plan runs
open loop in the sandbox against the manipulation API -> the reporter compares the
before/after observations with the instruction -> success, or structured feedback
that the next episode's prompt carries. Until the reporter confirms success or
`Config.max_episodes` is reached. The algorithm never sees ground truth: the outer
ring scores the final world state itself.

The world arrives through `DahliaWorld` (what a camera and a perception module
give) and `PlanInterface` (the API callables a plan may call, their action names
and typed errors); the LLM through `reference.llm.LLM`. The variants of Sec. IV
(full, planner-only, random, CaP) are `Variant` values; see `VARIANTS`.
"""

from __future__ import annotations

import ast
import builtins
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from reference import dahlia_prompts as prompts
from reference.dahlia_examples import CURRICULUM, POOL, Example
from reference.dahlia_report import Report, ReportError, parse_report, render_feedback
# The variants live apart so a command line can list them cheaply; they are part of this module's interface.
from reference.dahlia_variants import CAP, FULL, MAX_EPISODES, PLANNER_ONLY, RANDOM, VARIANTS, Variant  # noqa: F401
from reference.llm import LLM, LLMError, LLMRequest, Message, chat
from reference.quoting import view_json
from reference.rng import seeded_rng
from reference.sandbox import Budgets, parse_quietly, run_plan, undefined_names
from reference.sandbox.errors import MESSAGE_BYTES
from reference.sandbox.host import CallBudgetExceeded
from reference.sandbox.llm_meter import PlanLLMMeter
from reference.sandbox.sizes import cut


class DahliaWorld(Protocol):
    """What the loop may see of the world: the instruction, perception (names), the camera view."""

    @property
    def instruction(self) -> str: ...

    def object_names(self) -> list[str]: ...

    def observe(self) -> dict: ...  # what perception states in text: {"camera": str?, "objects": [...]}

    def images(self) -> tuple[str, ...]: ...  # the camera's snapshot as PNG data URLs (RGB, depth), or ()


@dataclass(frozen=True)
class PlanInterface:
    """The API a plan may call (DAHLIA Table I): callables by name, which of them act, their error types."""

    callables: Mapping[str, Callable]
    action_names: frozenset[str]
    error_types: tuple[type[Exception], ...] = ()
    frame_doc: str = ""  # workspace description for parse_position


@dataclass(frozen=True)
class Config:
    """Constants of the loop; the paper fixes none of them (docs/spec-notes.md, "DAHLIA loop")."""

    max_episodes: int = MAX_EPISODES
    function_depth: int = 2  # parse_function recursion limit for helpers that call missing helpers (CaP)
    seed: int = 0
    budgets: Budgets = Budgets()


class LMPError(ValueError):
    """An LMP could not answer (broken LLM output, backend failure): a plan error the reporter sees."""


class HelperBudgetExceeded(Exception):
    """A plan calls more undefined functions than `Budgets.helpers`: none is generated, the plan does not run."""


@dataclass
class EpisodeRecord:
    episode: int
    code: str
    helpers: list[str]
    status: str  # sandbox status, or "no_code" / "llm_error"
    error: dict | None
    actions: list[dict]
    printed: str
    report: dict | None
    feedback: list[str]

    def as_dict(self) -> dict:
        return {"episode": self.episode, "code": self.code, "helpers": self.helpers, "status": self.status,
                "error": self.error, "actions": self.actions, "printed": self.printed, "report": self.report,
                "feedback": self.feedback}


@dataclass
class DahliaResult:
    variant: str
    episodes: list[EpisodeRecord] = field(default_factory=list)
    reported_success: bool = False
    error: str | None = None  # the planner LLM failed: the run is an error, not a failed task


# --------------------------------------------------------------------------- prompt assembly


def arrange_examples(examples: Sequence[Example], variant: Variant, seed: int,
                     pool: Sequence[Example] = POOL) -> list[tuple[str, str]]:
    """Sec. III-B.4: the curriculum in order with CoT. Sec. IV: DAHLIA (random) and CaP get "randomly selected"
    / "randomly ordered" examples: as many as the curriculum has, drawn from the wider pool by one seeded
    stream that both share (so they see the same examples), reasoning comments removed."""
    if variant.ordered:
        chosen = sorted(examples, key=lambda e: e.complexity)
    else:
        candidates = sorted({e.title: e for e in (*pool, *examples)}.values(), key=lambda e: e.complexity)
        chosen = seeded_rng(seed, "dahlia.examples", "draw").sample(candidates, min(len(examples), len(candidates)))
    return [(e.title, e.render(cot=variant.cot)) for e in chosen]


def api_doc(interface: PlanInterface, lmps: Mapping[str, Callable]) -> str:
    """Appendix A "Existing Method Explanations": the API and the LMPs, from their docstrings."""
    return prompts.method_explanations({**interface.callables, **lmps})


def planner_request(variant: Variant, doc: str, examples: list[tuple[str, str]], names: Sequence[str],
                    instruction: str, feedback: Sequence[str], seed: int, previous_code: str = "") -> LLMRequest:
    """The planner's request; a closed-loop replanning prompt carries the previous plan and the feedback."""
    if variant.style == "cap":
        text = prompts.cap_prompt(doc, examples, names, instruction)
    else:
        text = prompts.planner_prompt(doc, examples, names, instruction, feedback, previous_code, cot=variant.cot)
    return LLMRequest(chat(PLANNER_SYSTEM, text), "code_plan", seed=seed)


PLANNER_SYSTEM = "You write complete Python code plans for a tabletop robot. Answer with code only."
REPORTER_SYSTEM = "You are the reporter of a tabletop robot: you judge task completion from observations."


def first_text(response) -> str:
    """The answer of a one-sample request; anything but a response with a string is an LLMError."""
    texts = getattr(response, "texts", None)
    if not isinstance(texts, (tuple, list)) or not texts or not isinstance(texts[0], str):
        raise LLMError("the LLM returned no text")
    return texts[0]


def extract_code(text: str) -> str:
    """The plan in an LLM answer: the ```python fenced blocks if any, else the whole text.

    A block whose closing fence never comes runs to the end of the answer: an answer cut at its token
    cap inside the block still holds the code written so far (docs/porting.md, "Code answers").
    """
    blocks = re.findall(r"```(?:python|py)?[ \t]*\n(.*?)(?:```|\Z)", text, flags=re.S)
    return ("\n".join(blocks) if blocks else text).strip("\n") + "\n" if (blocks or text.strip()) else ""


# --------------------------------------------------------------------------- LMPs (Table II)


class LMPs:
    """The four LMPs of Table II, each an LLM call with its own prompt; callables a plan may use."""

    def __init__(self, llm: LLM, interface: PlanInterface, seed: int) -> None:
        self.llm, self.interface, self.seed = llm, interface, seed

    def callables(self, names: Sequence[str] = ("parse_obj_name", "parse_position", "parse_completion")
                  ) -> dict[str, Callable]:
        return {name: getattr(self, name) for name in names}

    def _ask(self, purpose: str, text: str) -> str:
        try:
            return first_text(self.llm.complete(LLMRequest(chat(prompts.LMP_SYSTEM, text), purpose, seed=self.seed)))
        except LLMError as exc:
            raise LMPError(f"{purpose}: {exc}") from None

    @staticmethod
    def _literal(purpose: str, text: str) -> object:
        try:
            return ast.literal_eval(extract_code(text).strip())
        except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
            raise LMPError(f"{purpose}: the answer is not a Python literal: {text[:80]!r}") from None

    def parse_obj_name(self, query, context):
        """parse_obj_name(query=str1, context=str2) -> list or str
        Usually return a list of str or just one str that is chosen out from str2 according to str1,
        which performs as description. Possible to demand for wanted return format in str1.
        """
        context = str(context)
        value = self._literal("parse_obj_name", self._ask("parse_obj_name",
                                                          prompts.parse_obj_name_prompt(str(query), context)))
        if not (isinstance(value, str) or (isinstance(value, list) and all(isinstance(v, str) for v in value))):
            raise LMPError(f"parse_obj_name: expected a str or a list of str, got {type(value).__name__}")
        for name in [value] if isinstance(value, str) else value:  # Table II: names "chosen out from str2" (E7)
            if not name or name not in context:
                raise LMPError(f"parse_obj_name: {name!r} is not in the context")
        return value

    def parse_position(self, query):
        """parse_position(query=str) -> list
        Convert a language description of a location into a position [x, y, z], a box
        [x_min, y_min, x_max, y_max], or a list of positions. State the wanted format in the query.
        """
        value = self._literal("parse_position", self._ask("parse_position", prompts.parse_position_prompt(
            str(query), self.interface.frame_doc)))
        if _numbers(value):
            return value
        raise LMPError("parse_position: expected a list of numbers or of lists of numbers")

    def parse_completion(self, query, context):
        """parse_completion(query=str, context=str) -> dict
        Judge whether the goal described in query holds in the context; returns
        {"success": bool, "residuals": [...]} as the reporter does.
        """
        text = self._ask("parse_completion", prompts.parse_completion_prompt(str(query), str(context)))
        try:
            return parse_report(text).as_dict()
        except ReportError as exc:
            raise LMPError(f"parse_completion: {exc}") from None

    def parse_function(self, code: str, known: set[str], doc: str, depth_limit: int,
                       max_helpers: int = Budgets.helpers) -> tuple[list[str], list[str]]:
        """Table II parse_function(dsc): generate the helpers a plan calls but does not define (as CaP does),
        recursively for helpers those call, up to ``depth_limit`` levels. Returns (helper sources, problems).

        At most ``max_helpers`` helpers are asked for (one request each); a plan that calls more undefined
        functions than that raises `HelperBudgetExceeded` before the first request."""
        helpers: list[str] = []
        problems: list[str] = []
        pending = [(name, code, 1) for name in _undefined(code, known)]
        if len(pending) > max_helpers:
            raise HelperBudgetExceeded(f"the plan calls {len(pending)} functions it does not define; at most "
                                       f"{max_helpers} helpers are generated for a plan")
        defined = set(known)
        asked = 0
        while pending:
            name, where, depth = pending.pop(0)
            if name in defined:
                continue
            defined.add(name)
            if depth > depth_limit:
                problems.append(f"helper {name!r} not generated: parse_function depth limit {depth_limit}")
                continue
            if asked >= max_helpers:
                problems.append(f"helper {name!r} not generated: at most {max_helpers} helpers for a plan")
                continue
            asked += 1
            usage = "\n".join(line for line in where.splitlines() if name + "(" in line)[:2000]
            try:
                source = extract_code(self._ask("parse_function", prompts.parse_function_prompt(name, usage, doc)))
            except LMPError as exc:
                problems.append(str(exc))
                continue
            if not _defines(source, name):
                problems.append(f"parse_function: the answer does not define {name!r}")
                continue
            helpers.append(source)
            pending.extend((sub, source, depth + 1) for sub in _undefined(source, defined | {name}))
        return helpers, problems


def _numbers(value: object) -> bool:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and len(value) > 0 and all(_numbers(v) for v in value)


def _undefined(code: str, known: set[str]) -> list[str]:
    try:
        return undefined_names(code, known)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return []  # the sandbox rejects the plan with its line


def _defines(source: str, name: str) -> bool:
    try:
        tree = parse_quietly(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return False
    return any(isinstance(n, ast.FunctionDef) and n.name == name for n in tree.body)


# --------------------------------------------------------------------------- the reporter (Sec. III-D)


def observation_text(view: dict) -> str:
    """An observation as the reporter reads it: the camera's description (its images come as image parts),
    then one JSON object per object that perception names, in obj_id order."""
    lines = [f"camera: {view['camera']}"] if view.get("camera") else []
    lines += [view_json(o) for o in view.get("objects", ())]  # reference/quoting.py: no Python defaults
    return "\n".join(lines) or "(nothing visible)"


def execution_text(status: str, error: dict | None, n_actions: int) -> str:
    if error is None:
        return f"status {status}; {n_actions} actions"
    return f"status {status}; {n_actions} actions; {error.get('type')} at line {error.get('line')}: {error.get('message')}"


def report(llm: LLM, doc: str, examples: Sequence[tuple[str, str]], instruction: str, code: str, execution: str,
           before: dict, after: dict, images: tuple[str, ...], seed: int, cot: bool = True) -> Report:
    """Sec. III-D: the reporter judges the outcome from the instruction, the plan, the execution result and
    paired observations (the camera's images; the text lists what perception names).

    An unreadable answer is a failed judgement with no residuals (redundant replanning, Sec. III-D)."""
    text = prompts.reporter_prompt(doc, examples, instruction, code, execution, observation_text(before),
                                   observation_text(after), cot=cot)
    request = LLMRequest((Message("system", REPORTER_SYSTEM), Message("user", text, images)), "report", seed=seed)
    try:
        return parse_report(first_text(llm.complete(request)))
    except (LLMError, ReportError) as exc:
        return Report(False, (), note=f"the reporter's answer could not be used: {exc}")


# --------------------------------------------------------------------------- the episodic loop (Sec. III-A)


def run_dahlia(world: DahliaWorld, interface: PlanInterface, llm: LLM, variant: Variant = FULL,
               config: Config = Config(), examples: Sequence[Example] = CURRICULUM,
               arranged: Sequence[tuple[str, str]] | None = None) -> DahliaResult:
    """DAHLIA Sec. III-A/C/D: plan, execute open loop, report; replan with feedback until success.

    Open-loop variants (planner-only, CaP) run one episode and still record the reporter's view.
    ``arranged`` gives the prompt's (title, text) examples directly (the golden vectors do).
    Whatever the LLM writes, this returns: a bad plan is a failed episode with feedback."""
    lmps = LMPs(PlanLLMMeter(llm), interface, config.seed)  # the plan's LLM budget is counted on this meter
    doc = api_doc(interface, lmps.callables(variant.lmps))
    arranged = list(arranged) if arranged is not None else arrange_examples(examples, variant, config.seed)
    callables = {**interface.callables, **lmps.callables(variant.lmps)}
    result = DahliaResult(variant.name)
    feedback: list[str] = []
    previous_code = ""
    episodes = config.max_episodes if variant.closed_loop else 1
    for number in range(1, episodes + 1):
        before = world.observe()
        images = tuple(world.images())
        request = planner_request(variant, doc, arranged, world.object_names(), world.instruction,
                                  feedback if variant.closed_loop else (), config.seed,
                                  previous_code if variant.closed_loop else "")
        try:
            code = extract_code(first_text(llm.complete(request)))
        except LLMError as exc:
            result.episodes.append(EpisodeRecord(number, "", [], "llm_error", {"type": "LLMError", "message": str(exc),
                                                                                "line": None}, [], "", None, []))
            result.error = f"the planner LLM failed in episode {number}: {exc}"
            break
        record = _execute(code, callables, interface, lmps, doc, config, number)
        after = world.observe()
        images += tuple(world.images())
        execution = execution_text(record.status, record.error, len(record.actions))
        verdict = report(llm, doc, arranged, world.instruction, code, execution, before, after, images, config.seed,
                         variant.cot)
        record.report = verdict.as_dict()
        record.feedback = render_feedback(number, record.status, record.error, verdict)
        result.episodes.append(record)
        if verdict.success:  # Sec. III-D: the reporter alone decides; the sandbox status is one of its inputs
            result.reported_success = True
            break
        feedback = feedback + record.feedback
        previous_code = code
    return result


def track_outcomes(callables: Mapping[str, Callable], action_names: frozenset[str]) -> tuple[dict, list[bool]]:
    """Wrap the action callables so that each call's outcome is kept: an action that returns False (a failed
    grasp: nothing moved) or raises is a failed action. One entry per call, in call order, as the action log."""
    outcomes: list[bool] = []

    def wrap(function: Callable) -> Callable:
        def action(*args, **kwargs):
            try:
                value = function(*args, **kwargs)
            except BaseException:
                outcomes.append(False)
                raise
            outcomes.append(value is not False)
            return value
        action.__doc__, action.__name__ = function.__doc__, getattr(function, "__name__", "action")
        return action

    return {name: wrap(f) if name in action_names else f for name, f in callables.items()}, outcomes


def mark_failed_actions(actions: list[dict], outcomes: Sequence[bool]) -> list[dict]:
    """The action log with ``ok: false`` on every action whose call failed (`track_outcomes`)."""
    return [{**a, "ok": bool(a.get("ok")) and ok} for a, ok in zip(actions, outcomes)] + actions[len(outcomes):]


def _execute(code: str, callables: dict, interface: PlanInterface, lmps: LMPs, doc: str, config: Config,
             number: int) -> EpisodeRecord:
    """Sec. III-C: supply missing helpers (parse_function), then run the whole plan in the sandbox."""
    if not code.strip():
        return EpisodeRecord(number, code, [], "no_code", {"type": "NoCode", "message": "the planner wrote no code",
                                                           "line": None}, [], "", None, [])
    # Python's builtin names are never helpers to generate: the sandbox allows some and rejects the rest.
    known = set(callables) | set(dir(builtins)) | {"math"}
    budgets = config.budgets
    helpers: list[str] = []
    lmps.llm.arm(budgets.llm_calls, budgets.llm_prompt_chars)  # helper requests are the plan's: one LLM budget
    try:
        try:
            helpers, problems = lmps.parse_function(code, known, doc, config.function_depth, budgets.helpers)
        except (HelperBudgetExceeded, CallBudgetExceeded) as exc:
            kind = exc.kind if isinstance(exc, CallBudgetExceeded) else type(exc).__name__
            error = {"type": kind, "message": cut(str(exc), MESSAGE_BYTES), "line": None}
            return EpisodeRecord(number, code, [], "budget_exceeded", error, [], "", None, [])
        program = "\n\n".join(helpers + [code])
        tracked, outcomes = track_outcomes(callables, interface.action_names)
        outcome = run_plan(program, tracked, set(interface.action_names), budgets,
                           tuple(interface.error_types) + (LMPError,), llm_meter=lmps.llm)
    except Exception as exc:  # a world callable broke outside its documented errors: still a failed episode
        return EpisodeRecord(number, code, helpers, "error", {"type": type(exc).__name__, "message": cut(str(exc),
                                                              MESSAGE_BYTES), "line": None}, [], "", None, [])
    finally:
        lmps.llm.disarm()
    error = outcome.error
    if error is not None and helpers and error.get("line"):
        offset = program.count("\n") - code.count("\n")  # the helpers come first
        if error["line"] > offset:
            error = {**error, "line": error["line"] - offset}  # plan lines, as the planner wrote them
        else:
            error = {**error, "line": None, "message": cut("in a generated helper: " + error["message"], MESSAGE_BYTES)}
    if problems and error is not None:
        error = {**error, "message": cut(error["message"] + "; " + "; ".join(problems), MESSAGE_BYTES)}
    return EpisodeRecord(number, code, helpers, outcome.status, error, mark_failed_actions(outcome.actions, outcomes),
                         outcome.printed, None, [])
