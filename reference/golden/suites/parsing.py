"""Golden suites parse.*: the grammar of LLM text (docs/porting.md, "The grammar of LLM text").

One suite per parser; every input is ``{"text": string}`` and every string is in the domain (a
parser never fails on model text, it rejects lines). The cases walk through each rule of the
grammar and its edges: list markers, trailing text, line ends, white space and digits outside
ASCII, case, three arguments, DONE variants.
"""

from __future__ import annotations

from reference.dahlia_report import ReportError, parse_report
from reference.golden.vectors import Case, Suite, with_domain_errors
from reference.parsing import parse_action, parse_alternatives, parse_future, parse_plan, parse_script_plan

PLAN = ("TTA* Sec. III-A", "These planners generate high-level task sequences using a standard format, such as "
                           "Navigate(place).")
ALTERNATIVES = ("TTA* Alg. 2 l.5", "alt_plan_list <- LLM.Generate(target_node)")
ACTION = ("TTA* Sec. III-B", "Given the current observation and action history, the LLM proposes a set of candidate "
                             "actions.")
FUTURE = ("TTA* Eq. 7", "C_action uses one LLM query to sample m future action sequences.")
SCRIPT_PLAN = ("TTA* Sec. IV-B", "We compare TTA* with CoT, ProgPrompt and LLM-MCTS.")
REPORT = ("DAHLIA Sec. III-D", "The reporter output consists of two components: (i) a binary success flag ... and "
                               "(ii) a structured description of the residual task state")


class ParseInputError(ValueError):
    pass


def _text(data: dict) -> str:
    extra = sorted(set(data) - {"text"})
    if extra:
        raise ParseInputError(f"unexpected field {extra[0]!r}")
    if "text" not in data:
        raise ParseInputError("missing field 'text'")
    if not isinstance(data["text"], str):
        raise ParseInputError(f"field 'text': expected a string, got {type(data['text']).__name__}")
    return data["text"]


def run_plan(data: dict) -> dict:
    parsed = parse_plan(_text(data))
    return {"items": parsed.items, "rejected": parsed.rejected}


def run_alternatives(data: dict) -> dict:
    parsed = parse_alternatives(_text(data))
    return {"plans": parsed.items, "rejected": parsed.rejected}


def run_action(data: dict) -> dict:
    action, rejected = parse_action(_text(data))
    return {"action": action, "rejected": rejected}


def run_future(data: dict) -> dict:
    length, rejected = parse_future(_text(data))
    return {"length": length, "rejected": rejected}


def run_script_plan(data: dict) -> dict:
    return {"steps": [{"kind": s.kind, "text": s.text, "recovery": s.recovery} for s in parse_script_plan(_text(data))]}


def run_report(data: dict) -> dict:
    try:
        return {"report": parse_report(_text(data)).as_dict()}
    except ReportError:
        return {"report": None}  # unreadable; the message is not part of the contract


def _cases(spec: tuple[str, str], rows: list[tuple[str, str, str]]) -> list[Case]:
    return [Case(name, desc, *spec, {"text": text}) for name, desc, text in rows]


def plan_cases() -> list[Case]:
    return _cases(PLAN, [
        ("bare-lines", "one subtask per line", "Navigate(kitchen)\nAcquire(plate, fridge)"),
        ("list-markers", "each list marker: -, *, N., N), and none",
         "- Navigate(kitchen)\n* Open(fridge)\n1. Acquire(plate, fridge)\n2) Close(fridge)\n10.Place(plate, table)"),
        ("other-markers-rejected", "a letter marker, '+', a bullet and a fullwidth digit are not markers",
         "a. Navigate(kitchen)\n+ Open(fridge)\n\u2022 Close(fridge)\n\uff11. Place(plate, table)"),
        ("argument-normalisation", "arguments are stripped, empty ones dropped, joined with ', '",
         "Acquire( plate ,fridge )\nAcquire(plate,,fridge)\nOpen(\tfridge\t)\nClose()"),
        ("trailing-period", "one trailing '.' is allowed, two are not", "Navigate(kitchen).\nOpen(fridge)..\nClose(fridge) ."),
        ("trailing-text", "text after the closing parenthesis rejects the line",
         "Navigate(kitchen) then open the fridge\nOpen(fridge) # the big one"),
        ("name-case", "names start with an upper-case letter and contain only letters",
         "navigate(kitchen)\nSwitch_On(tv)\nNav2(kitchen)\nSwitchOn(tv)"),
        ("nested-parentheses", "parentheses inside the arguments reject the line", "Acquire(plate (12), fridge)"),
        ("crlf", "\\r\\n line ends are accepted", "Navigate(kitchen)\r\nOpen(fridge)\r\n"),
        ("lone-cr-is-not-a-line-end", "a lone \\r does not split lines", "Navigate(kitchen)\rOpen(fridge)"),
        ("unicode-line-separators", "\\v, \\f, \\x85 and \\u2028 do not split lines",
         "Navigate(kitchen)\vOpen(fridge)\nClose(fridge)\fOpen(fridge)\nA(x)\x85B(y)\nC(x)\u2028D(y)"),
        ("ascii-white-space-only", "tabs are white space; a no-break space is not",
         "\tNavigate(kitchen)\t\n\u00a0Open(fridge)\n \t \nClose(fridge)"),
        ("chatter-rejected", "every non-blank line that is not a subtask is rejected, in order",
         "Plan:\n1. Navigate(kitchen)\n\nThat should do it!"),
        ("non-ascii-arguments", "arguments may hold any text but parentheses", "Navigate(küche)\nAcquire(Teller, Kühlschrank)"),
        ("empty-text", "the empty text has no items and no rejected lines", ""),
    ])


def alternatives_cases() -> list[Case]:
    return _cases(ALTERNATIVES, [
        ("two-blocks", "blocks separated by a blank line",
         "Acquire(plate, cabinet)\nPlace(plate, sink)\n\nAcquire(plate, table)\nPlace(plate, sink)"),
        ("blank-line-with-white-space", "a line of spaces and tabs separates blocks", "Acquire(plate, cabinet)\n \t\nAcquire(plate, table)"),
        ("several-blank-lines", "any number of blank lines is one separator", "A(x)\n\n\n\nB(y)\n\n"),
        ("junk-block-dropped", "a block with no subtask is dropped, its lines rejected",
         "Here are two ideas:\n\nAcquire(plate, cabinet)\n\n???"),
        ("mixed-block", "a block keeps its subtasks and rejects the rest", "Option 1:\nAcquire(plate, cabinet)\nPlace(plate, sink)"),
        ("crlf-blocks", "\\r\\n line ends, blank \\r\\n lines separate", "A(x)\r\nB(y)\r\n\r\nC(z)\r\n"),
        ("no-blank-line", "without a blank line everything is one plan", "A(x)\nB(y)\nC(z)"),
        ("one-cr-dropped", "a line ending in two CRs loses one: the other is a character of a rejected line",
         "A(x)\r\r\n\r\r"),
        ("empty-text", "nothing, no plans", ""),
    ])


def action_cases() -> list[Case]:
    return _cases(ACTION, [
        ("two-arguments", "a verb and two arguments, white space normalised",
         "[PutIn]  <plate> (12)   <dishwasher>(7)"),
        ("no-arguments", "a verb alone is a script line", "[StandUp]"),
        ("three-arguments", "three arguments reject the line", "[PutIn] <plate> (1) <dishwasher> (2) <sink> (3)"),
        ("decimal-id", "an id may be written 1.12 as VirtualHome does", "[Walk] <kitchen> (1.11)"),
        ("bad-ids", "ids are ASCII digits with at most one inner '.'",
         "[Walk] <kitchen> (12.)\n[Walk] <kitchen> (-1)\n[Walk] <kitchen> (\uff11\uff12)\n[Walk] <kitchen> ()"),
        ("missing-id", "an argument needs an id", "[Walk] <kitchen>"),
        ("trailing-text", "text after the last argument rejects the line; the next line is taken",
         "[Walk] <kitchen> (11) and then open the fridge\n[Walk] <kitchen> (11)."),
        ("chatter-first", "lines before the first script line are rejected; lines after are ignored",
         "I think the robot should:\n- [Walk] <kitchen> (11)\nthen it can grab the plate"),
        ("list-markers", "the list markers of plan lines are accepted", "2) [Open] <fridge> (45)"),
        ("class-words", "a class is ASCII words of letters, digits and _, separated by white space",
         "[Walk] <kitchen   cabinet> (3)"),
        ("class-punctuation", "punctuation in a class rejects the line", "[Walk] <tv-stand> (3)\n[Walk] < tv > (3)"),
        ("verb-case-kept", "the verb is kept as written", "[WALK] <kitchen> (11)"),
        ("crlf", "a \\r\\n line end is accepted", "[Walk] <kitchen> (11)\r\n"),
        ("unicode-space", "a no-break space is not white space", "[Walk]\u00a0<kitchen> (11)"),
        ("blank-only", "blank lines give no action and nothing rejected", " \n\t\n"),
        ("empty-text", "the empty text gives no action", ""),
    ])


def future_cases() -> list[Case]:
    return _cases(FUTURE, [
        ("two-lines", "two script lines", "[Open] <fridge> (5)\n[Grab] <milk> (8)"),
        ("done", "DONE alone is 0", "DONE"),
        ("done-variants", "DONE in any ASCII case, padded, with one trailing '.'", "  done. "),
        ("done-capitalised", "Done is DONE", "Done"),
        ("done-with-exclamation", "DONE! is not DONE", "DONE!"),
        ("done-with-marker", "a list marker before DONE rejects it", "- DONE"),
        ("done-with-trailing-text", "DONE followed by words is not DONE", "DONE - nothing left to do"),
        ("chatter-then-done", "a DONE line anywhere counts; the other lines are rejected", "I think we are finished.\nDONE"),
        ("done-and-lines", "script lines win over DONE, which is not rejected", "DONE\n[Walk] <kitchen> (11)"),
        ("lines-and-junk", "script lines are counted, junk lines rejected", "[Walk] <kitchen> (11)\nthen\n[Open] <fridge> (5)"),
        ("three-arguments-rejected", "a line with three arguments is not counted",
         "[PutIn] <a> (1) <b> (2) <c> (3)\n[Walk] <kitchen> (11)"),
        ("neither", "no script line and no DONE: the sample is left out", "no idea"),
        ("empty-text", "the empty text is left out too", ""),
        ("crlf", "\\r\\n line ends", "[Walk] <kitchen> (11)\r\n[Open] <fridge> (5)\r\nDONE\r\n"),
    ])


def script_plan_cases() -> list[Case]:
    return _cases(SCRIPT_PLAN, [
        ("cot-plan", "the lines after the last Plan: line, in any case",
         "Reasoning: the cup is in the sink.\nplan:\n[Walk] <cup> (8)\nPLAN: \n[Walk] <sink> (4)\n[Grab] <cup> (8)"),
        ("program", "headers, assertions with recovery lines, actions",
         "# put cup in sink\n[Walk] <cup> (8)\nassert close to <cup> (8) else: [Walk] <cup> (8)\n[Grab] <cup> (8)"),
        ("assert-case", "the assertion keywords in any ASCII case",
         "Assert Close To <cup>(8) ELSE:   [walk]  <cup> (8)"),
        ("assert-bad-recovery", "an assertion whose recovery is not a script line is a bad step",
         "assert close to <cup> (8) else: walk to the cup"),
        ("assert-decimal-id", "an assertion target needs a plain integer id", "assert close to <cup> (1.8) else: [Walk] <cup> (8)"),
        ("continue", "CONTINUE in any case with one trailing '.'", "[Walk] <kitchen> (11)\ncontinue.\nCONTINUE"),
        ("bad-lines", "other lines are kept as bad steps, stripped", "  walk to the kitchen \t\n[Walk] <kitchen> (11) now"),
        ("no-plan-line", "without a Plan: line every line counts", "[Walk] <kitchen> (11)\n\n[Open] <fridge> (5)"),
        ("crlf", "\\r\\n line ends", "Plan:\r\n[Walk] <kitchen> (11)\r\nCONTINUE\r\n"),
        ("empty-text", "no steps", ""),
    ])


def report_cases() -> list[Case]:
    residual = ('{"object": "red block", "location": [0.1, 0.2, 0.0], "action": "stacked", '
                '"target": "blue block"}')
    return _cases(REPORT, [
        ("bare", "a bare JSON object", '{"success": true, "residuals": []}'),
        ("fenced", "a fenced JSON block inside prose",
         'The blocks look right.\n```json\n{"success": false, "residuals": [' + residual + ']}\n```\nDone.'),
        ("target-point", "a target given as [x, y, z] becomes its text form",
         '{"success": false, "residuals": [{"object": "cup", "location": [1, 2, 3], "action": "moved", '
         '"target": [0.5, 0.25, 0]}]}'),
        ("target-point-ties-and-signs", "three decimals: ties to even, the sign of -0.0 and of what rounds to zero kept",
         '{"success": false, "residuals": [{"object": "cup", "location": [1, 2, 3], "action": "moved", '
         '"target": [0.0625, -0.0, -0.0001]}]}'),
        ("target-point-exact-digits", "three decimals of the exact binary value: 0.1875 up, 2.0005 up, 1.0005 down",
         '{"success": false, "residuals": [{"object": "cup", "location": [1, 2, 3], "action": "moved", '
         '"target": [0.1875, 2.0005, 1.0005]}]}'),
        ("target-point-huge", "no exponent: every integer digit of the double, then three decimals",
         '{"success": false, "residuals": [{"object": "cup", "location": [1, 2, 3], "action": "moved", '
         '"target": [1e300, -1.5e20, 0]}]}'),
        ("missing-residuals", "residuals may be left out", '{"success": true}'),
        ("no-object", "no JSON object: unreadable", "It worked."),
        ("two-objects", "from the first { to the last }: two objects are not one JSON text",
         '{"success": true} and {"success": false}'),
        ("nan-refused", "NaN is not JSON", '{"success": true, "residuals": [], "score": NaN}'),
        ("success-not-bool", "success must be true or false", '{"success": "yes", "residuals": []}'),
        ("bad-location", "a location must be three finite numbers",
         '{"success": false, "residuals": [{"object": "cup", "location": [1, 2], "action": "moved", "target": "box"}]}'),
        ("location-beyond-a-double", "a 400-digit coordinate has no double to print: unreadable",
         '{"success": false, "residuals": [{"object": "cup", "location": [1%s, 2, 3], "action": "moved", '
         '"target": "box"}]}' % ("0" * 400)),
        ("empty-object-name", "object and action must be non-empty strings",
         '{"success": false, "residuals": [{"object": "", "location": [1, 2, 3], "action": "moved", "target": "box"}]}'),
    ])


# Fragments that random texts are built from: every rule's near misses sit beside its matches.
FRAGMENTS = ["Navigate(kitchen)", "1. Acquire( plate ,fridge )", "- Place(plate, table).", "2) Open(fridge)",
             "navigate(kitchen)", "Acquire(plate (12), fridge)", "[Walk] <kitchen> (11)", "- [PutIn] <plate>(12) <sink> (4)",
             "[Grab] <plate> (1.12)", "[PutIn] <a> (1) <b> (2) <c> (3)", "[Walk] <tv-stand> (3)", "[Walk] <kitchen>",
             "DONE", "done.", "Done", "DONE!", "- DONE", "CONTINUE", "continue.", "Plan:", "plan: ", "# put cup in sink",
             "assert close to <cup> (8) else: [Walk] <cup> (8)", "Assert close to <cup>(8) else: walk",
             "I think the robot should", "", " ", "\t", "\u00a0Open(fridge)", "Navigate(kitchen)\rOpen(fridge)",
             "A(x)\u2028B(y)", "\uff11. Place(plate, table)", '{"success": true, "residuals": []}',
             '```json\n{"success": false, "residuals": [{"object": "cup", "location": [1, 2, 3], "action": "moved", '
             '"target": [0.5, 0.25, 0]}]}\n```', '{"success": NaN}', "{", "}"]


def _random_text(rng) -> str:
    lines = [rng.choice(FRAGMENTS) for _ in range(rng.randint(0, 7))]
    return rng.choice(["\n", "\n", "\r\n", "\n\n"]).join(lines) + rng.choice(["", "\n", "\r\n"])


ERRORS = (ParseInputError,)
RUNS = [("parse.action", run_action, action_cases), ("parse.alternatives", run_alternatives, alternatives_cases),
        ("parse.future", run_future, future_cases), ("parse.plan", run_plan, plan_cases),
        ("parse.report", run_report, report_cases), ("parse.script_plan", run_script_plan, script_plan_cases)]
SUITES = [Suite(name, run, with_domain_errors(cases, [("text-not-a-string", "the text must be a string", {"text": 5})]), ERRORS, generate=lambda rng: {"text": _random_text(rng)})
          for name, run, cases in RUNS]
