"""The corpus of real answers (SmolLM2-135M-Instruct Q4_1 to the project's own requests, every purpose).

`tests/corpus/*.jsonl` were collected with `lhref corpus collect` (README "Run with a real model");
`tests/corpus/parse_rates.json` is what `lhref corpus rates --json` measured on them, as
docs/benchmarks.md reports it. A parser change that moves a rate shows up here, and no answer,
however odd, makes a parser raise.
"""

import json
import sys
from collections import Counter
from pathlib import Path

import pytest

from llm_stub.recorded import load_records
from reference.harness.parse_audit import PARSERS, audit, verdict
from reference.llm import LLMRequest, Message

CORPUS = Path(__file__).parent / "corpus"
FILES = sorted(CORPUS.glob("*.jsonl"))
sys.path.insert(0, str(CORPUS))
import reader  # noqa: E402  (tests/corpus/reader.py: the reader's label, apart from the parsers)


def measured() -> dict:
    return json.loads((CORPUS / "parse_rates.json").read_text(encoding="utf-8"))


def test_the_corpus_holds_real_answers_from_tta_the_baselines_and_dahlia():
    records = [r for path in FILES for r in load_records(path)]
    purposes = {request.purpose for request, _ in records}
    assert purposes >= {"plan", "alternatives", "propose_actions", "cot_plan", "code_plan", "report"}
    assert set(measured()) == {path.name for path in FILES}  # every file measured, none dropped


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_parse_rates_are_what_the_docs_report(path):
    rates, log = audit(load_records(path))
    assert {p: r.as_dict() for p, r in rates.items()} == measured()[path.name]
    assert all(entry["reason"] for entry in log)
    assert len(log) == sum(r.answers - r.parsed for r in rates.values())


def test_the_reader_labels_kept_beside_the_corpus_are_what_its_rules_give():
    kept = json.loads(reader.LABELS.read_text(encoding="utf-8"))
    assert kept == reader.labels(FILES)
    assert {row["file"] for row in kept} == {path.name for path in FILES}


def test_every_answer_a_reader_accepts_parses():
    rows = json.loads(reader.LABELS.read_text(encoding="utf-8"))
    texts = {(path.name, call): response.texts for path in FILES
             for call, (_, response) in enumerate(load_records(path), start=1)}
    counts: dict[tuple, Counter] = {}
    refused = []
    for row in rows:
        text = texts[(row["file"], row["call"])][row["sample"]]
        ok = verdict(row["purpose"], text).ok
        variant = "format-examples" if "format-examples" in row["file"] else "plain"
        counts.setdefault((variant, row["purpose"]), Counter()).update(
            answers=1, reader_valid=row["reader_valid"], parsed=ok)
        if row["reader_valid"] and not ok:
            refused.append((row["file"], row["call"], row["sample"], row["rule"], text[:120]))
    print(f"\n{'variant':16s} {'purpose':17s} reader-valid parsed answers")
    for (variant, purpose), c in sorted(counts.items()):
        print(f"{variant:16s} {purpose:17s} {c['reader_valid']:12d} {c['parsed']:6d} {c['answers']:7d}")
    assert not refused, refused


def test_every_parser_survives_hostile_text():
    hostile = ["", "\x00\x01", "\ufffd" * 1000, "(" * 5000, "[" * 5000 + "]", "```python\n" + "(" * 3000 + "\n```",
               "{" * 2000, '{"success": true, "residuals": [' * 500, "1e999999", "9" * 5000, "\n" * 10000]
    for purpose in PARSERS:
        for text in hostile:
            v = verdict(purpose, text)
            assert v.ok or v.reason, (purpose, text[:20])
            request = LLMRequest((Message("user", text),), purpose)
            valid, rule = reader.label(request, text)
            assert isinstance(valid, bool) and rule, (purpose, text[:20])


def test_every_format_example_is_in_its_purposes_grammar_and_changes_only_the_last_user_message():
    from reference.harness.format_examples import EXAMPLES, example_text, with_format_example
    from reference.llm import LLMRequest, Message

    for purpose, (_, answer) in EXAMPLES.items():
        assert verdict(purpose, answer).ok, purpose
        assert verdict(purpose, answer).rejected_lines == 0, purpose
        request = LLMRequest((Message("system", "S"), Message("user", "U\n")), purpose, 3, 0.7, 5)
        changed = with_format_example(request)
        assert changed.messages[0] == request.messages[0]
        assert changed.messages[1].content == "U\n" + example_text(purpose)
        assert (changed.purpose, changed.n, changed.temperature, changed.seed) == (purpose, 3, 0.7, 5)
        assert changed.key() != request.key()
    with pytest.raises(KeyError):
        with_format_example(LLMRequest((Message("user", "U"),), "code_plan"))


def test_format_examples_measured_on_the_same_requests_both_ways():
    """The household requests asked with and without a format example: reader-valid and parsed, paired."""
    from reference.harness.format_examples import with_format_example

    rows = json.loads(reader.LABELS.read_text(encoding="utf-8"))
    label = {(row["key"], row["sample"]): row["reader_valid"] for row in rows}
    variants = [p for p in FILES if p.name.endswith("-household-format-examples.jsonl")]
    if not variants:
        pytest.skip("no format-examples corpus")
    plain = {with_format_example(q).key(): (q, a) for q, a in load_records(CORPUS / variants[0].name.replace(
        "-format-examples", "")) if q.purpose in reader.RULES}
    table: dict[str, Counter] = {}
    for request, response in load_records(variants[0]):
        original = plain.get(request.key())
        assert original is not None, "every variant request has its plain request in the household corpus"
        q, a = original
        assert len(a.texts) == len(response.texts) == q.n
        c = table.setdefault(request.purpose, Counter())
        for sample, (without, with_) in enumerate(zip(a.texts, response.texts)):
            c.update(answers=1, parsed_without=verdict(q.purpose, without).ok, parsed_with=verdict(q.purpose, with_).ok,
                     valid_without=label[(q.key(), sample)], valid_with=label[(request.key(), sample)])
    print(f"\n{'purpose':17s} answers  parsed without/with  reader-valid without/with")
    for purpose, c in sorted(table.items()):
        print(f"{purpose:17s} {c['answers']:7d}  {c['parsed_without']:7d} {c['parsed_with']:5d}"
              f"          {c['valid_without']:7d} {c['valid_with']:5d}")
    assert table


@pytest.mark.parametrize("purpose, text, valid", [
    ("plan", "Here is the plan:\n1. **Navigate(kitchen)**\n2. Acquire(plate, fridge).", True),
    ("plan", "Navigate(place)\nAcquire(object, location)", False),  # the subtask list copied
    ("plan", "Navigate(kitchen)\nRemove(plate)", False),
    ("plan", "Go to the kitchen and take the plate.", False),
    ("alternatives", "Acquire(plate, kitchen_table)\nPlace(plate, sink)\n\nAcquire(plate, dishwasher)", True),
    ("alternatives", "Acquire(plate, fridge)\nPlace(plate, sink)", False),  # the same place again
    ("propose_actions", "I will walk there.\n[Walk] <kitchen> (2)", True),
    ("propose_actions", "[Walk] <kitchen> (2) [Walk] <fridge> (10)", False),
    ("propose_actions", "[Walk] [kitchen] (2)", False),
    ("future", "DONE", True),
    ("future", "- [Open] <fridge> (10)\n- [Grab] <plate> (12)", True),
    ("future", "You should open the fridge.", False),
    ("cot_plan", "The plate is in the fridge.\nPlan:\n[Walk] <fridge> (10)\nCONTINUE\nThat is all.", True),
    ("cot_plan", "Plan:\n[Walk] <fridge> (10)\nthen open it\n[Open] <fridge> (10)", False),
    ("program", "# plate\n[Walk] <fridge> (10)\nassert close to <fridge> (10) else: [Walk] <fridge> (10)", True),
    ("goal_conditions", "INSIDE(plate, sink)\nSTATE(tv, ON)", True),
    ("goal_conditions", "INSIDE(plate)", False),
    ("object_locations", "plate: inside kitchen_cabinet 50, on kitchen_table 15\nopens: kitchen_cabinet", True),
    ("object_locations", "opens: fridge", False),
    ("report", 'The result:\n```json\n{"success": false, "residuals": []}\n```', True),
    ("report", '{"success": "no"}', False),
    ("parse_position", "```python\n[0.1, -0.2, 0.3, 0.0]\n```", True),
    ("parse_position", "[]", False),
])
def test_the_readers_rules_read_as_a_person_would(purpose, text, valid):
    context = "Subtask: Acquire(plate, fridge)\nsee: fridge (10); plate (12); kitchen (2)\nobjects = ['plate']"
    assert reader.label(LLMRequest((Message("user", context),), purpose), text)[0] is valid


@pytest.mark.parametrize("name", ["demo.jsonl", "tta-base-hard-0003.jsonl", "table3-one-seed.jsonl"])
def test_on_the_scripted_llms_recordings_the_reader_and_the_parsers_agree(name):
    """The scripted LLM writes the grammar except for its modelled slips: there the reader rejects and the parsers
    may still find a usable value (a prose line inside a plan), never the other way round."""
    from reference.commands.fixtures import RECORDED

    agree = answers = 0
    for request, response in load_records(RECORDED / name):
        for text in response.texts:
            valid, _ = reader.label(request, text)
            ok = verdict(request.purpose, text).ok
            assert ok or not valid, (request.purpose, text[:200])
            agree += valid == ok
            answers += 1
    assert agree >= 0.95 * answers
