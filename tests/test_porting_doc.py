"""docs/porting.md states the prompt templates exactly: filling its placeholders gives the texts of reference.prompts
and reference.dahlia_prompts, and the DAHLIA templates alone rebuild the dahlia.prompt vectors and the requests of
the dahlia.episode runs."""

import hashlib
import inspect
import json
import random
import re
from pathlib import Path

import pytest

from reference import dahlia, dahlia_prompts, prompts
from reference.dahlia_report import Report, Residual, render_feedback
from reference.golden.suites import dahlia as dahlia_suites

DOC = (Path(__file__).resolve().parent.parent / "docs" / "porting.md").read_text(encoding="utf-8")
BLOCKS = dict(re.findall(r"<!-- prompt: (\S+) -->\n```text\n(.*?)\n```", DOC, flags=re.S))
CONSTANTS = {name: BLOCKS[name] for name in ("SUBTASK_VOCABULARY", "SCRIPT_PLAN_RULES", "PROGRAM_EXAMPLE")}


def fill(template: str, **values: str) -> str:
    values = {**CONSTANTS, **values}
    return re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], template)


def test_the_constants_are_the_code_s():
    assert BLOCKS["PLANNER_SYSTEM"] == prompts.PLANNER_SYSTEM and BLOCKS["ACTOR_SYSTEM"] == prompts.ACTOR_SYSTEM
    assert CONSTANTS == {"SUBTASK_VOCABULARY": prompts.SUBTASK_VOCABULARY,
                         "SCRIPT_PLAN_RULES": prompts.SCRIPT_PLAN_RULES, "PROGRAM_EXAMPLE": prompts.PROGRAM_EXAMPLE}
    for name, text in prompts.PLANNER_STYLES.items():
        assert f"- `{name}`: `{text}`" in DOC


HISTORIES = [[], ["[Walk] <kitchen> (11)"], ["[Walk] <kitchen> (11)", "[Open] <fridge> (45)"]]


@pytest.mark.parametrize("history", HISTORIES)
def test_every_template_filled_in_is_the_request_the_code_builds(history):
    block = "\n".join(history) if history else "(none)"
    obs = "kitchen: fridge (closed)\nrooms: kitchen (11)"
    cases = [
        ("plan", prompts.plan_prompt("Put the plate away.", obs, "thorough"), prompts.PLANNER_SYSTEM,
         dict(goal="Put the plate away.", observation=obs, style_text=prompts.PLANNER_STYLES["thorough"])),
        ("alternatives", prompts.alternatives_prompt("G", "Acquire(plate, fridge)", history, 2), prompts.PLANNER_SYSTEM,
         dict(goal="G", subtask="Acquire(plate, fridge)", count="2",
              rest="\n".join(history) if history else "(nothing: this is the last subtask)")),
        ("propose_actions", prompts.propose_actions_prompt("G", "S(x)", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", subtask="S(x)", observation=obs, history=block)),
        ("future", prompts.future_prompt("G", "S(x)", obs, history, "[Grab] <plate> (1)"), prompts.ACTOR_SYSTEM,
         dict(goal="G", subtask="S(x)", observation=obs, history=block, action="[Grab] <plate> (1)")),
        ("cot_plan", prompts.cot_plan_prompt("G", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block, failure_line="")),
        ("cot_plan", prompts.cot_plan_prompt("G", obs, history, "[Open] <fridge> (45)"), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block, failure_line="The previous plan failed at: [Open] <fridge> (45)\n")),
        ("program", prompts.program_prompt("G", obs, history), prompts.ACTOR_SYSTEM,
         dict(goal="G", observation=obs, history=block)),
        ("program_replan", prompts.program_replan_prompt("G", obs, history, ["# a", "[Walk] <a> (1)"], "[Walk] <b> (2)"),
         prompts.ACTOR_SYSTEM, dict(goal="G", observation=obs, history=block, remaining="# a\n[Walk] <a> (1)",
                                    failure="[Walk] <b> (2)")),
    ]
    for name, messages, system, values in cases:
        assert [m.role for m in messages] == ["system", "user"]
        assert messages[0].content == system, name
        assert messages[1].content == fill(BLOCKS[name], **values), name


# --------------------------------------------------------------------------- DAHLIA templates

GOLDEN = Path(__file__).resolve().parent.parent / "fixtures" / "golden"
D = {name[len("dahlia."):]: text for name, text in BLOCKS.items() if name.startswith("dahlia.")}
D_CONSTANTS = {name: D[name] for name in ("AXES", "REQUIREMENTS_RULES", "COT_GUIDANCE", "REPORTER_INTRO",
                                          "REPORTER_FEEDBACK", "REPORTER_SCHEMA", "CAP_HEADER")}
# The placeholders the doc says are right-stripped (a section's whole body); cap right-strips only api_doc.
BODIES = {"api_doc", "examples", "current_task", "previous_code", "feedback", "instruction", "code", "execution",
          "before", "after", "ctxt", "dsc", "frame_doc"}


def dfill(template: str, bodies=BODIES, **values: str) -> str:
    """A DAHLIA template filled as the doc says: bodies right-stripped, constants as they are, one pass."""
    values = {**D_CONSTANTS, **{k: v.rstrip() if k in bodies else v for k, v in values.items()}}
    return re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], template)


# The doc's filling rules, written from the doc alone (no reference helper), for the rebuild tests.

def doc_api_doc(docs: dict[str, str]) -> str:
    entries = []
    for name in sorted(docs):
        lines = docs[name].splitlines()
        head, rest = (lines[0], lines[1:]) if lines and lines[0].startswith(name + "(") else (name + "(...)", lines)
        entries.append("\n".join([head] + [("    # " + line).rstrip() for line in rest if line.strip()]))
    return "\n".join(entries)


def doc_examples(pairs) -> str:
    if not pairs:
        return "# (no examples)"
    return "\n\n".join(f"# {i}. {title}\n{text.rstrip()}" for i, (title, text) in enumerate(pairs, start=1))


def doc_current_task(names, instruction: str) -> str:
    # The doc's quoted list is what Python's ascii() writes for a list of str: no Unicode table decides it.
    return "objects = " + ascii(list(names)) + "\n# " + instruction


def doc_observation(view: dict) -> str:
    lines = ["camera: " + view["camera"]] if view.get("camera") else []
    lines += [json.dumps(o, sort_keys=True) for o in view.get("objects", [])]
    return "\n".join(lines) or "(nothing visible)"


def doc_cot(cot: bool) -> str:
    return " " + D["COT_GUIDANCE"] if cot else ""


def doc_planner(api_doc, examples, names, instruction, feedback=(), previous_code="", cot=True) -> str:
    replanning = ""
    if previous_code.strip():
        replanning += dfill(D["previous_code_section"], previous_code=previous_code) + "\n\n"
    if feedback:
        replanning += dfill(D["feedback_section"], feedback="\n".join("# " + line for line in feedback)) + "\n\n"
    return dfill(D["planner"], api_doc=api_doc, cot_guidance=doc_cot(cot), examples=doc_examples(examples),
                 replanning=replanning, current_task=doc_current_task(names, instruction)) + "\n"


def doc_cap(api_doc, examples, names, instruction) -> str:
    return dfill(D["cap"], {"api_doc"}, api_doc=api_doc, examples=doc_examples(examples),
                 current_task=doc_current_task(names, instruction)) + "\n"


def doc_reporter(api_doc, examples, instruction, code, execution, before, after, cot=True) -> str:
    return dfill(D["reporter"], api_doc=api_doc, cot_guidance=doc_cot(cot), examples=doc_examples(examples),
                 instruction=instruction, code=code or "(no code)", execution=execution, before=before,
                 after=after) + "\n"


def doc_parse_function(name, usage, api_doc) -> str:
    template = D["parse_function"]
    if not usage.rstrip():
        template = template.replace("\n{usage}", "")
    return dfill(template, api_doc=api_doc, name=name, usage=usage.rstrip()) + "\n"


def doc_lmp(kind: str, **values) -> str:
    return dfill(D[kind], **values) + "\n"


def test_the_dahlia_constants_and_lmp_docstrings_are_the_code_s():
    for name, text in D_CONSTANTS.items():
        assert text == getattr(dahlia_prompts, name), name
    assert dahlia_prompts.GENERAL_REQUIREMENTS == D["REQUIREMENTS_RULES"] + doc_cot(True)
    assert (D["PLANNER_SYSTEM"], D["REPORTER_SYSTEM"], D["LMP_SYSTEM"]) == (
        dahlia.PLANNER_SYSTEM, dahlia.REPORTER_SYSTEM, dahlia_prompts.LMP_SYSTEM)
    for lmp in ("parse_obj_name", "parse_position", "parse_completion"):
        assert D["doc." + lmp] == inspect.getdoc(getattr(dahlia.LMPs, lmp)), lmp
    assert set(dahlia.FULL.lmps) == set(dahlia.PLANNER_ONLY.lmps) == set(dahlia.RANDOM.lmps) == {
        "parse_obj_name", "parse_position", "parse_completion"}
    assert set(dahlia.CAP.lmps) == {"parse_obj_name", "parse_position"}


API = "get_obj_names() -> list\n    # Return the names.\nput_first_on_second(a, b) -> bool\n    # Move a onto b.  \n"
EXAMPLES = [("example one", "objects = ['a']\n# Do a.\nput_first_on_second('a', 'b')\n"),
            ("example two", "objects = ['b', \"it's\"]\n# Do b.\nx = 1")]
NAMES = ["small red block with obj_id 1", "it's a zone with obj_id 2"]


@pytest.mark.parametrize("examples", [EXAMPLES, []])
@pytest.mark.parametrize("cot", [True, False])
@pytest.mark.parametrize("feedback, previous_code", [
    ((), ""), (("episode 1: a", "episode 2: b"), "stack(x)\n\n"), (("episode 1: a",), "  \n"), ((), "x = 1\n")])
def test_the_planner_template_filled_in_is_the_code_s_prompt(examples, cot, feedback, previous_code):
    code = dahlia_prompts.planner_prompt(API, examples, NAMES, "Stack them.  \n", feedback, previous_code, cot=cot)
    assert code == doc_planner(API, examples, NAMES, "Stack them.  \n", feedback, previous_code, cot)


@pytest.mark.parametrize("instruction", ["Stack them.", "Stack them. \n"])
def test_the_cap_and_reporter_templates_filled_in_are_the_code_s_prompts(instruction):
    assert dahlia_prompts.cap_prompt(API, EXAMPLES, NAMES, instruction) == doc_cap(API, EXAMPLES, NAMES, instruction)
    for code, cot in (("put_first_on_second('a', 'b')\n", True), ("", False)):
        text = dahlia_prompts.reporter_prompt(API, EXAMPLES, instruction, code, "status ok; 1 actions",
                                              "camera: top\n{\"name\": \"a\"}\n", "(nothing visible)", cot=cot)
        assert text == doc_reporter(API, EXAMPLES, instruction, code, "status ok; 1 actions",
                                    "camera: top\n{\"name\": \"a\"}\n", "(nothing visible)", cot), (code, cot)


@pytest.mark.parametrize("usage", ["stack(a, b)\nx = stack(c, d)  \n", "", "  \n"])
def test_the_lmp_templates_filled_in_are_the_code_s_prompts(usage):
    dsc, ctxt, frame = "movable blocks \n", "objects = ['a']\n", "workspace x in [0.25, 0.75]\n"
    assert dahlia_prompts.parse_obj_name_prompt(dsc, ctxt) == doc_lmp("parse_obj_name", dsc=dsc, ctxt=ctxt)
    assert dahlia_prompts.parse_position_prompt(dsc, frame) == doc_lmp("parse_position", dsc=dsc, frame_doc=frame)
    assert dahlia_prompts.parse_completion_prompt(dsc, ctxt) == doc_lmp("parse_completion", dsc=dsc, ctxt=ctxt)
    assert dahlia_prompts.parse_function_prompt("stack", usage, API) == doc_parse_function("stack", usage, API)


def test_the_doc_s_entry_rule_is_the_code_s_on_awkward_docstrings():
    docs = {"b": "b(x) -> int\n\n  Indented.   \n\tTabbed\rafter a CR\x85after NEL", "a": "No signature line.\nSecond.",
            "c": ""}
    assert dahlia_prompts.explain_all(docs) == doc_api_doc(docs)


def test_the_doc_s_observation_and_examples_rules_are_the_code_s():
    view = {"camera": "top", "objects": [{"name": "Küche block", "level": 0, "color": "red"}]}
    assert dahlia.observation_text(view) == doc_observation(view)
    assert dahlia.observation_text({"objects": []}) == doc_observation({"objects": []}) == "(nothing visible)"
    assert dahlia_prompts.examples_block([]) == doc_examples([])


def golden(suite: str) -> list[dict]:
    return [json.loads(p.read_text(encoding="utf-8")) for p in sorted((GOLDEN / suite).glob("*.json"))]


def doc_prompt(data: dict) -> str:
    """A dahlia.prompt input's prompt, built from the doc's templates and rules alone."""
    kind = data["kind"]
    if kind == "planner":
        return doc_planner(doc_api_doc(data["api_docs"]), data["examples"], data["objects"], data["instruction"],
                           data.get("feedback", []), data.get("previous_code", ""), data.get("cot", True))
    if kind == "cap":
        return doc_cap(doc_api_doc(data["api_docs"]), data["examples"], data["objects"], data["instruction"])
    if kind == "reporter":
        return doc_reporter(doc_api_doc(data["api_docs"]), data["examples"], data["instruction"], data["code"],
                            data["execution"], doc_observation(data["before"]), doc_observation(data["after"]),
                            data.get("cot", True))
    if kind == "parse_function":
        return doc_parse_function(data["name"], data["usage"], doc_api_doc(data["api_docs"]))
    if kind == "parse_position":
        return doc_lmp(kind, dsc=data["dsc"], frame_doc=data["frame_doc"])
    return doc_lmp(kind, dsc=data["dsc"], ctxt=data["ctxt"])


@pytest.mark.parametrize("case", [c for c in golden("dahlia.prompt") if "text" in c["expected"]], ids=lambda c: c["case"])
def test_every_dahlia_prompt_vector_is_rebuilt_from_the_doc_alone(case):
    assert doc_prompt(case["input"]) == case["expected"]["text"]


def test_random_dahlia_prompt_inputs_are_rebuilt_from_the_doc_alone():
    """`lhref golden gen dahlia.prompt` inputs: free texts of random words, with line ends and non-ASCII."""
    rng = random.Random(16)
    inputs = [dahlia_suites.generate_prompt(rng) for _ in range(200)]
    assert {d["kind"] for d in inputs} == {"planner", "cap", "reporter", "parse_obj_name", "parse_position",
                                           "parse_function", "parse_completion"}
    assert any(d.get("instruction", d.get("dsc", "")).endswith("\n") for d in inputs)
    for data in inputs:
        assert doc_prompt(data) == dahlia_suites.run_prompt(data)["text"], data["kind"]


PREPOSITIONS = {"stacked": "on", "put": "into", "moved": "to", "placed": "at", "uncovered": "from"}


def doc_feedback(n: int, episode: dict, error: dict | None = None) -> list[str]:
    """The doc's feedback lines of an episode (``error``: its execution error with message, if any)."""
    report, lines = episode["report"], []
    if error is not None:
        where = f" at line {error['line']}" if error["line"] else ""
        lines.append(f"episode {n}: the plan stopped ({episode['status']}) with {error['type']}{where}: "
                     f"{error['message']}")
    if report.get("note"):
        lines.append(f"episode {n}: {report['note']}")
    for r in report["residuals"]:
        x, y, z = (f"{v:.3f}" for v in r["location"])
        article = "an" if r["object"][:1] in "aeiouAEIOU" else "a"
        lines.append(f"episode {n}: {article} {r['object']} at ({x}, {y}, {z}) is not yet {r['action']} "
                     f"{PREPOSITIONS.get(r['action'], 'to')} {r['target']}.")
    if not lines and not report["success"]:
        lines.append(f"episode {n}: the task is not complete yet.")
    return lines


@pytest.mark.parametrize("line", [3, None])
def test_the_doc_s_feedback_lines_are_the_code_s(line):
    error = {"type": "NameError", "line": line, "message": "name 'stack' is not defined"}
    residuals = (Residual("orange block", (0.5, -0.0004, 0.02), "put", "blue bowl"),
                 Residual("Urn", (1.0, 2.0, 3.0), "wobbled", "(0.500, 0.250, 0.000)"),
                 Residual("red block", (0.0, 0.0, 0.0), "uncovered", "gray cloth"))
    for report in (Report(False, residuals), Report(False, (), note="the reporter's answer could not be used: x"),
                   Report(False, ()), Report(True, ())):
        for err in (error, None):
            episode = {"status": "error" if err else "ok", "report": report.as_dict()}
            assert render_feedback(2, episode["status"], err, report) == doc_feedback(2, episode, err)


def digest(system: str, user: str) -> str:
    return hashlib.sha256((system + "\n" + user).encode("utf-8")).hexdigest()


# The runs whose every request is a planner, parse_function or reporter call and whose plans raised no
# error: their requests depend only on the case's input and the recorded code plans and helpers, so the doc
# alone rebuilds them (an LMP called by a running plan, or an error message, would need the reference's run).
PLAIN_RUNS = [c for c in golden("dahlia.episode") if "error" not in c["expected"]
              if {r["purpose"] for r in c["expected"]["requests"]} <= {"code_plan", "parse_function", "report"}
              and all(e["error"] is None for e in c["expected"]["episodes"])]


def helper_requests(code: str, helpers: list[str], api_doc: str) -> list[dict]:
    """The parse_function requests of an episode: one per generated helper, its usage taken from the plan (or
    from an earlier helper for a helper of a helper) as the doc says."""
    requests = []
    for i, source in enumerate(helpers):
        name = re.search(r"^def (\w+)\(", source, flags=re.M).group(1)
        caller = next(text for text in [code, *helpers[:i]] if name + "(" in text)
        usage = "\n".join(line for line in caller.splitlines() if name + "(" in line)[:2000]
        requests.append({"purpose": "parse_function",
                         "sha256": digest(D["LMP_SYSTEM"], doc_parse_function(name, usage, api_doc))})
    return requests


def test_the_plain_runs_cover_several_variants_and_replanning():
    assert len(PLAIN_RUNS) >= 4
    assert {c["input"]["variant"]["name"] for c in PLAIN_RUNS} >= {"full", "planner-only", "cap"}
    assert any(e["helpers"] for c in PLAIN_RUNS for e in c["expected"]["episodes"])
    assert any(len(c["expected"]["episodes"]) >= 3 for c in PLAIN_RUNS)
    assert any(e["report"].get("note") for c in PLAIN_RUNS for e in c["expected"]["episodes"])


@pytest.mark.parametrize("case", PLAIN_RUNS, ids=lambda c: c["case"])
def test_the_requests_of_a_dahlia_episode_run_are_rebuilt_from_the_doc_alone(case):
    data, expected = case["input"], case["expected"]
    variant, world = data["variant"], data["world"]
    docs = {**data["api_docs"], **{lmp: D["doc." + lmp] for lmp in variant["lmps"]}}
    api_doc, examples, cot = doc_api_doc(docs), data["examples"], variant["cot"]
    requests, feedback, previous_code = [], [], ""
    for i, episode in enumerate(expected["episodes"]):
        names, before, after = world["object_names"][i], world["views"][2 * i], world["views"][2 * i + 1]
        if variant["style"] == "cap":
            plan = doc_cap(api_doc, examples, names, data["instruction"])
        else:
            plan = doc_planner(api_doc, examples, names, data["instruction"], feedback, previous_code, cot)
        execution = f"status {episode['status']}; {len(episode['actions'])} actions"
        report = doc_reporter(api_doc, examples, data["instruction"], episode["code"], execution,
                              doc_observation(before), doc_observation(after), cot)
        requests += [{"purpose": "code_plan", "sha256": digest(D["PLANNER_SYSTEM"], plan)},
                     *helper_requests(episode["code"], episode["helpers"], api_doc),
                     {"purpose": "report", "sha256": digest(D["REPORTER_SYSTEM"], report)}]
        assert episode["feedback"] == doc_feedback(i + 1, episode)
        if variant["closed_loop"]:
            feedback, previous_code = feedback + episode["feedback"], episode["code"]
    assert requests == expected["requests"]
