"""Golden suites dahlia.prompt, sandbox.verdict and dahlia.episode (DAHLIA Sec. III, Appendix A).

World and LLM are transcripts inside each case's input (`_dahlia_replay`), so a port
replays them without our stub or our tabletop; fixtures/golden/README.md, "DAHLIA suites" documents the fields.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import inspect

from reference import dahlia, dahlia_prompts as prompts
from reference.dahlia_examples import CURRICULUM
from reference.golden.domain import (BOOL, COUNT, INTEGER, NUMBER, POSITIVE, TEXT, Kind, ListOf, MapOf, Pair, check,
                                     one_of)
from reference.golden.vectors import DOMAIN_SPEC, Case, Suite
from reference.sandbox import Budgets, run_plan
from reference.golden.suites._dahlia_replay import (RecordingAPI, RecordingLLM, RecordingWorld, ReplayAPI,
                                                    ReplayLLM, ReplayWorld)

PROMPT_SPEC = ("DAHLIA Appendix A", "The planner prompt is basically structured as below")
VERDICT_SPEC = ("DAHLIA Sec. III-B.1", "A generated plan is considered valid only if it calls these APIs with "
                "correct argument types and returns code in the prescribed format.")
EPISODE_SPEC = ("DAHLIA Sec. III-A, III-D", "The overall planner-reporter interaction iterates until the reporter "
                "confirms task completion, forming a task-level episodic feedback loop")


class DahliaInputError(ValueError):
    pass


def _need(data: dict, *names: str) -> list:
    missing = [n for n in names if n not in data]
    if missing:
        raise DahliaInputError(f"missing field {missing[0]!r}")
    return [data[n] for n in names]


def _docs(data: dict, field: str = "api_docs") -> dict[str, str]:
    (docs,) = _need(data, field)
    if not isinstance(docs, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in docs.items()):
        raise DahliaInputError(f"{field}: expected an object of name -> docstring")
    return docs


# --------------------------------------------------------------------------- dahlia.prompt


NULL = Kind("null", lambda v: v is None)
VIEW_VALUE = one_of(TEXT, NUMBER, BOOL, NULL, ListOf(one_of(TEXT, NUMBER)))
VIEW = {"camera?": TEXT, "objects?": ListOf(MapOf(VIEW_VALUE))}  # fixtures/golden/README.md, "Shared pieces"
DOCS, EXAMPLES = MapOf(TEXT), ListOf(Pair(TEXT, TEXT))
PROMPT_KIND = Kind("a prompt kind", lambda v: isinstance(v, str))
PROMPT_INPUTS = {  # dahlia.prompt's domain, field by field, per kind
    "planner": {"kind": PROMPT_KIND, "api_docs": DOCS, "examples": EXAMPLES, "objects": ListOf(TEXT),
                "instruction": TEXT, "feedback?": ListOf(TEXT), "previous_code?": TEXT, "cot?": BOOL},
    "cap": {"kind": PROMPT_KIND, "api_docs": DOCS, "examples": EXAMPLES, "objects": ListOf(TEXT), "instruction": TEXT},
    "reporter": {"kind": PROMPT_KIND, "api_docs": DOCS, "examples": EXAMPLES, "instruction": TEXT, "code": TEXT,
                 "execution": TEXT, "before": VIEW, "after": VIEW, "cot?": BOOL},
    "parse_obj_name": {"kind": PROMPT_KIND, "dsc": TEXT, "ctxt": TEXT},
    "parse_position": {"kind": PROMPT_KIND, "dsc": TEXT, "frame_doc": TEXT},
    "parse_function": {"kind": PROMPT_KIND, "name": TEXT, "usage": TEXT, "api_docs": DOCS},
    "parse_completion": {"kind": PROMPT_KIND, "dsc": TEXT, "ctxt": TEXT},
}


def run_prompt(data: dict) -> dict:
    (kind,) = _need(data, "kind")
    if not isinstance(kind, str) or kind not in PROMPT_INPUTS:
        raise DahliaInputError(f"kind: unknown prompt kind {kind!r}")
    check(data, PROMPT_INPUTS[kind])
    if kind in ("planner", "cap"):
        doc = prompts.explain_all(data["api_docs"])
        pairs = [tuple(pair) for pair in data["examples"]]
        if kind == "cap":
            return {"text": prompts.cap_prompt(doc, pairs, data["objects"], data["instruction"])}
        return {"text": prompts.planner_prompt(doc, pairs, data["objects"], data["instruction"],
                                               data.get("feedback", []), data.get("previous_code", ""),
                                               data.get("cot", True))}
    if kind == "reporter":
        return {"text": prompts.reporter_prompt(prompts.explain_all(data["api_docs"]),
                                                [tuple(pair) for pair in data["examples"]], data["instruction"],
                                                data["code"], data["execution"], dahlia.observation_text(data["before"]),
                                                dahlia.observation_text(data["after"]), data.get("cot", True))}
    if kind == "parse_obj_name":
        return {"text": prompts.parse_obj_name_prompt(data["dsc"], data["ctxt"])}
    if kind == "parse_position":
        return {"text": prompts.parse_position_prompt(data["dsc"], data["frame_doc"])}
    if kind == "parse_function":
        return {"text": prompts.parse_function_prompt(data["name"], data["usage"],
                                                      prompts.explain_all(data["api_docs"]))}
    return {"text": prompts.parse_completion_prompt(data["dsc"], data["ctxt"])}


def _scene(task: str, seed: int):
    from reference.harness.tabletop import TabletopWorld, plan_interface, tabletop_env
    env = tabletop_env(task, seed)
    return env, TabletopWorld(env), plan_interface(env.api)


def _all_docs(interface) -> dict[str, str]:
    lmps = dahlia.LMPs(None, interface, 0).callables()
    return {name: inspect.getdoc(fn) or "" for name, fn in {**interface.callables, **lmps}.items()}


def prompt_cases() -> list[Case]:
    env, world, interface = _scene("A", 2)
    docs = _all_docs(interface)
    names, instruction = world.object_names(), world.instruction
    cases = []
    for variant in (dahlia.FULL, dahlia.RANDOM):
        examples = [list(p) for p in dahlia.arrange_examples(CURRICULUM, variant, 2)]
        cases.append(Case(f"planner-{variant.name}", f"planner prompt, {variant.name} examples", *PROMPT_SPEC,
                          {"kind": "planner", "api_docs": docs, "examples": examples, "objects": names,
                           "instruction": instruction, "feedback": [], "cot": variant.cot}))
    examples = [list(p) for p in dahlia.arrange_examples(CURRICULUM, dahlia.FULL, 2)]
    feedback = ["episode 1: the plan stopped (error) with NameError at line 3: name 'stack' is not defined",
                "episode 1: a small orange block with obj_id 5 at (0.498, -0.084, 0.020) is not yet stacked on "
                "orange zone with obj_id 1."]
    cases.append(Case("planner-with-feedback", "planner prompt carrying the reporter's feedback",
                      "DAHLIA Sec. III-D", "structured feedback is provided to guide the generation of a revised plan "
                      "in the next episode", {"kind": "planner", "api_docs": docs, "examples": examples,
                                              "objects": names, "instruction": instruction, "feedback": feedback,
                                              "previous_code": "stack(blocks, 'orange zone with obj_id 1')\n"}))
    cap_examples = [list(p) for p in dahlia.arrange_examples(CURRICULUM, dahlia.CAP, 2)]
    cases.append(Case("cap", "CaP-style prompt", "DAHLIA Sec. IV", "By introducing randomly ordered in-context "
                      "examples from the original task pool (Fig. 3 A-J) into CaP",
                      {"kind": "cap", "api_docs": docs, "examples": cap_examples, "objects": names,
                       "instruction": instruction}))
    view = world.observe()
    cases.append(Case("reporter", "reporter prompt with paired observations", "DAHLIA Sec. III-D, Appendix A",
                      "the reporter receives (i) the task instruction, (ii) the current execution task plan generated "
                      "by the planner, and (iii) paired RGB-D observations",
                      {"kind": "reporter", "api_docs": docs, "examples": examples, "instruction": instruction,
                       "code": "put_first_on_second('small red block with obj_id 3', 'orange zone with obj_id 1')\n",
                       "execution": "status ok; 1 actions", "before": view, "after": view}))
    ctxt = f"objects = {names}"
    lmp = ("DAHLIA Table II", "Each performs a narrowly scoped transformation")
    cases += [
        Case("lmp-parse-obj-name", "parse_obj_name prompt", *lmp,
             {"kind": "parse_obj_name", "dsc": "movable blocks, return result as list of object names", "ctxt": ctxt}),
        Case("lmp-parse-position", "parse_position prompt", *lmp,
             {"kind": "parse_position", "dsc": "the top left area as [x_min, y_min, x_max, y_max]",
              "frame_doc": interface.frame_doc}),
        Case("lmp-parse-function", "parse_function prompt", *lmp,
             {"kind": "parse_function", "name": "stack_blocks", "usage": "stack_blocks(blocks, zone)",
              "api_docs": docs}),
        Case("lmp-parse-completion", "parse_completion prompt", *lmp,
             {"kind": "parse_completion", "dsc": instruction, "ctxt": ctxt}),
    ]
    cases += replanning_cases(cases[2].input) + quoting_cases() + white_space_cases()
    planner = cases[0].input
    for name, description, data in [
            ("unknown-field", "a field the kind does not define", {**planner, "objects_seen": []}),
            ("cot-not-a-boolean", "cot is true or false, not 1", {**planner, "cot": 1}),
            ("objects-not-a-list", "objects is a list of names, not one text", {**planner, "objects": "a"}),
            ("dsc-not-a-text", "an LMP query is a text", {"kind": "parse_obj_name", "dsc": ["a"], "ctxt": "a"})]:
        cases.append(Case(f"error-{name}", f"out of domain: {description}", *DOMAIN_SPEC, data))
    return cases


def replanning_cases(replan: dict) -> list[Case]:
    """When the two replanning sections appear in a planner prompt: the code section when `previous_code` is
    not prompt white space only, the feedback section when `feedback` is not empty (docs/spec-notes.md P4)."""
    spec = ("DAHLIA Sec. III-D", "structured feedback is provided to guide the generation of a revised plan in the "
                                 "next episode")
    only_code = {**replan, "feedback": []}
    only_feedback = {k: v for k, v in replan.items() if k != "previous_code"}
    blank_code = {**replan, "previous_code": " \t\u3000\n"}
    return [Case("planner-previous-code-only", "a previous plan and no feedback: the code section alone", *spec,
                 only_code),
            Case("planner-feedback-only", "feedback and no previous plan: the feedback section alone", *spec,
                 only_feedback),
            Case("planner-previous-code-white-space-only", "a previous plan of prompt white space only has no "
                 "section", *spec, blank_code)]


def quoting_cases() -> list[Case]:
    """The objects line's quoted names and the reporter's view JSON for every class of code point
    (reference/quoting.py; docs/spec-notes.md P1, P2)."""
    spec = ("DAHLIA Appendix A", "Current Task")
    small = {"kind": "cap", "api_docs": {}, "examples": [], "instruction": "Stack the blocks."}
    names = {
        "ascii-quotes": ["it's", 'say "hi"', "both ' and \"", "back\\slash", ""],
        "controls": ["tab\there", "line\nend", "cr\r", "nul\x00", "unit\x1f", "escape\x1b", "delete\x7f"],
        "non-ascii": ["K\u00fcche", "next\x85line", "no\xa0break", "ideographic\u3000space", "line\u2028sep",
                      "bom\ufeff", "grin\U0001f600", "max\U0010ffff"],
    }
    cases = [Case(f"objects-quoting-{name}", f"the objects line quotes {name.replace('-', ' ')} names", *spec,
                  {**small, "objects": objects}) for name, objects in names.items()]
    view_spec = ("DAHLIA Sec. III-D", "paired RGB-D observations")
    report = {"kind": "reporter", "api_docs": {}, "examples": [], "instruction": "Stack the blocks.",
              "code": "", "execution": "status no_code; 0 actions", "after": {"objects": []}}
    escapes = {"name": "quote \" back \\ nl \n cr \r tab \t bs \b ff \f nul \x00 del \x7f K\u00fcche "
                       "\u2028 \U0001f600", "Zeta": "upper case sorts first", "_": None, "alpha": True, "beta": False,
               "\u00e9": "a key above U+007E sorts last"}
    numbers = {"integers": [0, -7, 9007199254740993],
               "floats": [0.25, 12.0, -0.0, 0.1, 0.0001, 1e-05, 123456789012345.6, 1e15, 1e16, 2.5e16, 5e-324,
                          1.7976931348623157e308, -1.5e-07]}
    return cases + [
        Case("view-json-key-order-and-escapes", "the view JSON: keys by code point, ASCII escapes, surrogate pairs",
             *view_spec, {**report, "before": {"camera": "top", "objects": [escapes]}}),
        Case("view-json-numbers", "the view JSON: integers in every digit, floats as shortest round-trip decimals",
             *view_spec, {**report, "before": {"objects": [numbers]}})]


# Prompt white space (docs/porting.md, "Ends of texts"), one case per class, and code points that are not it.
WHITE_SPACE_CLASSES = [
    ("ascii", " \t\n\v\f\r"), ("information-separators", "\x1c\x1d\x1e\x1f"), ("latin-1", "\x85\xa0"),
    ("unicode-spaces", "\u1680" + "".join(chr(c) for c in range(0x2000, 0x200B)) + "\u202f\u205f\u3000"),
    ("line-and-paragraph-separators", "\u2028\u2029")]
NOT_WHITE_SPACE = "\u200b\u180e\u2060\ufeff"  # zero-width and format characters: kept


def white_space_cases() -> list[Case]:
    spec = ("DAHLIA Table II", "Each performs a narrowly scoped transformation")
    cases = [Case(f"prompt-white-space-{name}", f"a body's trailing {name.replace('-', ' ')} white space is cut",
                  *spec, {"kind": "parse_obj_name", "dsc": "movable blocks" + chars, "ctxt": "objects" + chars})
             for name, chars in WHITE_SPACE_CLASSES]
    cases.append(Case("prompt-white-space-not-zero-width", "zero-width and format characters are not white space",
                      *spec, {"kind": "parse_obj_name", "dsc": "movable blocks" + NOT_WHITE_SPACE + " ",
                              "ctxt": "objects"}))
    line_ends = "f(x) -> int\nnl\r\ncrlf\rcr\vvt\fff\x1cfs\x1dgs\x1ers\x85nel\u2028ls\u2029ps\x1fus-kept\n"
    cases.append(Case("api-doc-line-ends", "a docstring is split at every docstring line end, U+001F is none",
                      *spec, {"kind": "parse_function", "name": "g", "usage": "g(1)", "api_docs": {"f": line_ends}}))
    usage = "\n".join(f"x{i:03d} = g(x{i - 1:03d})  # K\u00fcche" for i in range(1, 200))[:2001]
    cases += [Case(f"lmp-parse-function-usage-{len(u)}", f"a usage of {len(u)} characters is inserted whole (the "
                   "2,000-character cut is the episode's)", *spec,
                   {"kind": "parse_function", "name": "g", "usage": u, "api_docs": {}})
              for u in (usage[:1999], usage[:2000], usage)]
    return cases


# --------------------------------------------------------------------------- sandbox.verdict


def _budgets(data: dict) -> Budgets:
    raw = data.get("budgets", {})
    if not isinstance(raw, dict):
        raise DahliaInputError("budgets: expected an object")
    try:
        return Budgets(**{k: v for k, v in raw.items() if k != "seconds"})
    except TypeError as exc:
        raise DahliaInputError(f"budgets: {exc}") from None


def _verdict(outcome) -> dict:
    error = None if outcome.error is None else {"type": outcome.error["type"], "line": outcome.error["line"]}
    return {"status": outcome.status, "error": error, "actions": outcome.actions, "printed": outcome.printed}


def run_verdict(data: dict) -> dict:
    """{"code", "api": [names], "action_names", "transcript", "budgets"} -> status, error (type, line), actions."""
    code, names, actions, transcript = _need(data, "code", "api", "action_names", "transcript")
    if not isinstance(code, str) or not isinstance(transcript, list):
        raise DahliaInputError("code must be a string and transcript a list")
    api = ReplayAPI(list(names), {}, transcript)
    outcome = run_plan(code, api.callables(), set(actions), _budgets(data), api.error_types())
    return _verdict(outcome)


VERDICT_PLANS = [
    ("stack-two-blocks", "two puts build a stack",
     "put_first_on_second('small red block with obj_id 3', 'orange zone with obj_id 1')\n"
     "put_first_on_second('small orange block with obj_id 5', 'small red block with obj_id 3')\n"),
    ("effects-before-an-error-stay", "an error after moves keeps the moves in the log",
     "for n in ['small red block with obj_id 3', 'small orange block with obj_id 5']:\n"
     "    put_first_on_second(n, get_random_free_pos(targ=None))\nx = {}['missing']\n"),
    ("api-error-ghost", "an unknown object is a typed API error with its line",
     "names = get_obj_names()\npos = get_obj_pos('ghost block')\n"),
    ("api-error-caught", "a plan may catch the API's typed error and go on",
     "try:\n    get_obj_pos('ghost block')\nexcept Exception as e:\n    print(e)\n"
     "put_first_on_second('small red block with obj_id 3', 'orange zone with obj_id 1')\n"),
    ("hidden-object-unknown", "an object under a cloth is not visible to the API",
     "put_first_on_second('small yellow block with obj_id 4', 'orange zone with obj_id 1')\n"),
    ("uncover-then-use", "moving the cloth uncovers the block beneath",
     "put_first_on_second('gray cloth with obj_id 6', get_random_free_pos(targ=None))\n"
     "put_first_on_second('small yellow block with obj_id 4', 'orange zone with obj_id 1')\n"),
    ("rejected-import", "imports are rejected before running", "import os\nput_first_on_second('a', 'b')\n"),
    ("rejected-dunder", "dunder attributes are rejected", "x = ().__class__\n"),
    ("rejected-format", "str.format is rejected", "x = '{0}'.format(1)\n"),
    ("rejected-syntax", "a syntax error is rejected with its line", "for n in get_obj_names()\n    print(n)\n"),
    ("rejected-rebinding-api", "rebinding an API name is rejected", "put_first_on_second = print\n"),
    ("name-error-line", "an undefined name is a NameError with its line", "x = 1\ny = stack_blocks(x)\n"),
    ("step-budget", "an endless loop exceeds the step budget", "while True:\n    pass\n"),
    ("action-budget", "too many actions exceed the action budget",
     "for i in range(300):\n    put_first_on_second('small red block with obj_id 3', 'orange zone with obj_id 1')\n"),
]


def verdict_cases() -> list[Case]:
    cases = []
    for name, description, code in VERDICT_PLANS:
        env, world, interface = _scene("A", 2)
        recorder = RecordingAPI(dict(interface.callables))
        run_plan(code, recorder.callables(), set(interface.action_names), Budgets(), interface.error_types)
        cases.append(Case(name, description, *VERDICT_SPEC,
                          {"code": code, "api": sorted(interface.callables), "action_names": sorted(interface.action_names),
                           "transcript": recorder.transcript, "budgets": {"steps": Budgets().steps,
                                                                          "actions": Budgets().actions}}))
    return cases


# --------------------------------------------------------------------------- dahlia.episode


# The loop's settings, field by field: integers as written (`8`, `-0`; not `8.0` or `8e0`), booleans as booleans
# (docs/spec-notes.md P6).
VARIANT = {"name": TEXT, "closed_loop": BOOL, "ordered": BOOL, "cot": BOOL, "style": TEXT, "lmps?": ListOf(TEXT)}
CONFIG = {"max_episodes": POSITIVE, "function_depth": COUNT, "seed": INTEGER}


def _variant(data) -> dahlia.Variant:
    check(data, VARIANT, "variant")
    lmps = tuple(data.get("lmps", dahlia.Variant.lmps))
    return dahlia.Variant(data["name"], data["closed_loop"], data["ordered"], data["cot"], data["style"], lmps)


def run_episode(data: dict) -> dict:
    variant, config, examples, instruction, world, llm = _need(
        data, "variant", "config", "examples", "instruction", "world", "llm")
    docs = _docs(data)
    api = ReplayAPI(sorted(docs), docs, world["api"])
    interface = dahlia.PlanInterface(api.callables(), frozenset(_need(data, "action_names")[0]), api.error_types(),
                                     str(data.get("frame_doc", "")))
    replay_llm = ReplayLLM(llm)
    check(config, CONFIG, "config")
    cfg = dahlia.Config(max_episodes=config["max_episodes"], function_depth=config["function_depth"],
                        seed=config["seed"])
    result = dahlia.run_dahlia(ReplayWorld(instruction, world["object_names"], world["views"],
                                                       world.get("images", [])), interface, replay_llm,
                               _variant(variant), cfg, arranged=[(str(t), str(x)) for t, x in examples])
    episodes = []
    for e in result.episodes:
        episodes.append({"code": e.code, "helpers": e.helpers, "status": e.status,
                         "error": None if e.error is None else {"type": e.error["type"], "line": e.error["line"]},
                         "actions": e.actions, "report": e.report, "feedback": e.feedback})
    return {"episodes": episodes, "reported_success": result.reported_success, "requests": replay_llm.digests}


EPISODE_RUNS = [("A", 2, "full"), ("A", 2, "cap"), ("J", 0, "full"), ("E", 2, "random"), ("B", 0, "planner-only"),
                ("G3", 1, "full"), ("G6", 3, "full"), ("H", 0, "full")]


class _Scripted:
    """A fixed answer per purpose, in order; the scripted stub answers the rest (bad-LLM-output cases)."""

    def __init__(self, answers: dict[str, list[str]]) -> None:
        from llm_stub.tabletop import ScriptedTabletopLLM
        self.answers, self.stub = {k: list(v) for k, v in answers.items()}, ScriptedTabletopLLM()

    def complete(self, request):
        from reference.llm import LLMResponse
        queue = self.answers.get(request.purpose)
        return LLMResponse((queue.pop(0),)) if queue else self.stub.complete(request)


# Hand-written LLM output: a hostile plan, then a plan calling a missing helper; a reporter that rambles.
BAD_OUTPUT_RUNS = [
    ("hostile-plan-then-helper", "a hostile plan is a failed episode, the next needs parse_function", "A", 2,
     {"code_plan": ["getattr((), chr(95) * 2 + 'class' + chr(95) * 2)\n",
                    "```python\nstack_blocks([n for n in get_obj_names() if ' block ' in n], "
                    "'orange zone with obj_id 1')\n```"]}),
    ("unreadable-reporter", "an unreadable reporter answer means another episode", "H", 0,
     {"report": ["The blocks look fine, I think."]}),
    # a fenced block of prompt white space only is code "\u3000\n", which is no code (docs/porting.md, "Code answers")
    ("fenced-white-space-is-no-code", "a fenced block holding only prompt white space is no code", "A", 2,
     {"code_plan": ["```python\n\u3000\t\n```"]}),
    # parse_function's usage: the plan's lines that call the helper, cut to 2,000 code points (not bytes: `ü`)
    ("usage-cut-at-2000", "a helper called on lines of over 2,000 characters: the usage is cut", "A", 2,
     {"code_plan": ["".join(f"# stack_blocks(blocks, zone) {i:02d}: the K\u00fcche blocks go on the orange zone, "
                            "one by one, smallest first\n" for i in range(25))
                    + "stack_blocks([n for n in get_obj_names() if ' block ' in n], 'orange zone with obj_id 1')\n"]}),
]


def _record(task: str, seed: int, variant: dahlia.Variant, llm, config: dahlia.Config | None = None) -> dict:
    """A run of ``variant`` on a scene, recorded as a case input (``config``: its limits, the seed is ``seed``)."""
    env, world, interface = _scene(task, seed)
    recorder_api = RecordingAPI(dict(interface.callables))
    recording_world = RecordingWorld(world)
    recording_llm = RecordingLLM(llm)
    config = dataclasses.replace(config or dahlia.Config(), seed=seed)
    arranged = dahlia.arrange_examples(CURRICULUM, variant, seed)
    docs = {name: inspect.getdoc(fn) or "" for name, fn in interface.callables.items()}
    dahlia.run_dahlia(recording_world, dahlia.PlanInterface(recorder_api.callables(), interface.action_names,
                                                            interface.error_types, interface.frame_doc),
                      recording_llm, variant, config, arranged=arranged)
    return {"variant": {"name": variant.name, "closed_loop": variant.closed_loop, "ordered": variant.ordered,
                        "cot": variant.cot, "style": variant.style, "lmps": list(variant.lmps)},
            "config": {"max_episodes": config.max_episodes, "function_depth": config.function_depth, "seed": seed},
            "examples": [list(p) for p in arranged], "api_docs": docs, "action_names": sorted(interface.action_names),
            "frame_doc": interface.frame_doc, "instruction": world.instruction,
            "world": {"object_names": recording_world.names, "views": recording_world.views,
                      "images": recording_world.snapshots,
                      "api": recorder_api.transcript},
            "llm": recording_llm.transcript}


def episode_cases() -> list[Case]:
    from llm_stub.tabletop import ScriptedTabletopLLM
    cases = [Case(f"{task.lower()}-{seed}-{name}", f"task {task} seed {seed}, {name}", *EPISODE_SPEC,
                  _record(task, seed, dahlia.VARIANTS[name], ScriptedTabletopLLM()))
             for task, seed, name in EPISODE_RUNS]
    cases += [Case(case, description, "DAHLIA Sec. III-D", "such errors manifest as additional planning iterations "
                   "rather than unsafe control behavior", _record(task, seed, dahlia.FULL, _Scripted(answers)))
              for case, description, task, seed, answers in BAD_OUTPUT_RUNS]
    base = cases[0].input
    for name, description, field, value in [
            ("max-episodes-written-5.0", "an integer field is an integer as written, not 5.0", "config",
             {**base["config"], "max_episodes": 5.0}),
            ("max-episodes-zero", "a run has at least one episode", "config", {**base["config"], "max_episodes": 0}),
            ("function-depth-negative", "the helper depth is an integer >= 0", "config",
             {**base["config"], "function_depth": -1}),
            ("seed-a-text", "the seed is an integer", "config", {**base["config"], "seed": "0"}),
            ("closed-loop-not-a-boolean", "closed_loop is true or false, not 1", "variant",
             {**base["variant"], "closed_loop": 1})]:
        cases.append(Case(f"error-{name}", f"out of domain: {description}", *DOMAIN_SPEC, {**base, field: value}))
    return cases


# --------------------------------------------------------------------------- random valid inputs (lhref golden gen)

_WORDS = ["stack", "the", "red", "block", "on", "blue", "bowl", "zone", "put", "all", "Küche", "(0.5, 0.2)", "\n"]


def _words(rng, most: int) -> str:
    return " ".join(rng.choice(_WORDS) for _ in range(rng.randint(1, most)))


@functools.lru_cache(maxsize=1)
def _prompt_inputs() -> tuple[dict, ...]:
    """The inputs of the prompt cases in the domain, built once (each needs a scene); callers copy them."""
    return tuple(c.input for c in prompt_cases() if not c.case.startswith("error-"))


def generate_prompt(rng) -> dict:
    """A recorded prompt input of a random kind with its free texts replaced by random ones (any text is a valid
    field); a planner input also gets random object names, `cot`, feedback and a previous plan that is absent,
    empty, white space only or code, so every combination of the replanning sections occurs."""
    data = copy.deepcopy(rng.choice(_prompt_inputs()))
    for name in ("instruction", "dsc", "ctxt", "usage"):
        if name in data:
            data[name] = _words(rng, 12)
    if "objects" in data:
        data["objects"] = [_words(rng, 4) for _ in range(rng.randint(0, 5))]
    if data["kind"] == "planner":
        data["feedback"] = [] if rng.random() < 0.5 else [_words(rng, 20) for _ in range(rng.randint(1, 3))]
        data["cot"] = rng.random() < 0.5
        previous = rng.choice([None, "", " \u3000\n", "stack_blocks(blocks, 'orange zone with obj_id 1')\n"])
        data.pop("previous_code", None)
        if previous is not None:
            data["previous_code"] = previous
    return data


def _random_budgets(rng) -> Budgets:
    """The sandbox's defaults, or a step or action budget small enough to be spent by the recorded plans."""
    return rng.choice([Budgets(), Budgets(steps=rng.choice([20, 60, 200])), Budgets(actions=rng.randint(1, 2))])


def generate_verdict(rng) -> dict:
    """One to three recorded plans run one after the other (or, in a quarter of the inputs, random lines of them,
    mostly rejected), under a random step or action budget, run against a fresh scene and recorded: every
    status (ok, error, rejected, budget_exceeded) occurs."""
    if rng.random() < 0.25:
        lines = [line for _, _, code in VERDICT_PLANS for line in code.splitlines() if line.strip()]
        code = "\n".join(rng.choice(lines) for _ in range(rng.randint(1, 6))) + "\n"
    else:
        code = "".join(rng.choice(VERDICT_PLANS)[2] for _ in range(rng.randint(1, 3)))
    budgets = _random_budgets(rng)
    env, world, interface = _scene("A", 2)
    recorder = RecordingAPI(dict(interface.callables))
    run_plan(code, recorder.callables(), set(interface.action_names), budgets, interface.error_types)
    return {"code": code, "api": sorted(interface.callables), "action_names": sorted(interface.action_names),
            "transcript": recorder.transcript, "budgets": {"steps": budgets.steps, "actions": budgets.actions}}


class _Unreliable:
    """The scripted LLM, but each planner answer is, with probability 1/3, one of `BAD_PLANS` and each reporter
    answer, with probability 1/4, prose: random runs then hold every episode status and unreadable reports."""

    BAD_PLANS = ("", "import os\n", "x = {}['missing']\n", "I would stack the blocks.", "while True:\n    pass\n",
                 "stack_blocks([n for n in get_obj_names() if ' block ' in n], 'orange zone with obj_id 1')\n")

    def __init__(self, inner, rng) -> None:
        self.inner, self.rng = inner, rng

    def complete(self, request):
        from reference.llm import LLMResponse

        if request.purpose == "code_plan" and self.rng.random() < 1 / 3:
            return LLMResponse((self.rng.choice(self.BAD_PLANS),))
        if request.purpose == "report" and self.rng.random() < 1 / 4:
            return LLMResponse(("The blocks look fine, I think.",))
        return self.inner.complete(request)


def generate_episode(rng) -> dict:
    """A fresh recorded run: a task and seed of the recorded runs, any variant, a random episode limit (1-5) and
    helper depth (0-3), and in half the runs an unreliable LLM (`_Unreliable`)."""
    from llm_stub.tabletop import ScriptedTabletopLLM

    task = rng.choice(sorted({task for task, _, _ in EPISODE_RUNS}))
    llm = ScriptedTabletopLLM() if rng.random() < 0.5 else _Unreliable(ScriptedTabletopLLM(), rng)
    config = dahlia.Config(max_episodes=rng.randint(1, 5), function_depth=rng.randint(0, 3))
    return _record(task, rng.randint(0, 4), dahlia.VARIANTS[rng.choice(sorted(dahlia.VARIANTS))], llm, config)


ERRORS = (DahliaInputError, KeyError, TypeError, ValueError, AttributeError)  # AttributeError: a non-text read as text
SUITES = [
    Suite("dahlia.prompt", run_prompt, prompt_cases, ERRORS, generate=generate_prompt),
    Suite("sandbox.verdict", run_verdict, verdict_cases, ERRORS, generate=generate_verdict,
          fields=("action_names", "api", "budgets", "code", "transcript")),
    Suite("dahlia.episode", run_episode, episode_cases, ERRORS, generate=generate_episode,
          fields=("action_names", "api_docs", "config", "examples", "frame_doc", "instruction", "llm", "variant",
                  "world")),
]
