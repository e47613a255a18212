"""`lhref corpus collect|rates`: a fixed, content-addressed choice of requests; resumable; rates per purpose."""

import json

from llm_stub.recorded import load_records
from reference.commands.corpus import pick_requests
from reference.commands.fixtures import RECORDED, _run

DEMO = RECORDED / "demo.jsonl"


def test_the_choice_is_the_smallest_keys_of_each_purpose():
    records = load_records(DEMO)
    picked = pick_requests(records, 2)
    for purpose in {r.purpose for r, _ in records}:
        keys = sorted({r.key() for r, _ in records if r.purpose == purpose})
        assert [r.key() for r in picked if r.purpose == purpose] == keys[:2]
    assert pick_requests(list(reversed(records)), 2) == picked  # the order of the sources does not matter


def test_collect_then_resume_gives_the_same_corpus_and_rates_reports_it(tmp_path):
    whole, part = tmp_path / "whole.jsonl", tmp_path / "part.jsonl"
    replay = ["--llm", f"replay:{DEMO}"]
    assert _run(["corpus", "collect", str(DEMO), "--per-purpose", "3", "--out", str(whole), *replay])[0] == 0
    assert _run(["corpus", "collect", str(DEMO), "--per-purpose", "3", "--purposes", "plan", "--out", str(part),
                 *replay])[0] == 0
    assert {r.purpose for r, _ in load_records(part)} == {"plan"}
    status, out, _ = _run(["corpus", "collect", str(DEMO), "--per-purpose", "3", "--resume", "--concurrency", "2",
                           "--out", str(part), *replay])
    assert status == 0 and "calls/s" in out
    assert sorted(part.read_text().splitlines()) == sorted(whole.read_text().splitlines())
    status, out, _ = _run(["corpus", "rates", str(whole), "--json"])
    rates = json.loads(out)["parse_rate"]
    assert status == 0 and set(rates) == {"alternatives", "future", "plan", "propose_actions"}
    assert all(r["answers"] > 0 and r["rate"] is not None for r in rates.values())


def test_collect_needs_a_model():
    status, _, err = _run(["corpus", "collect", str(DEMO), "--out", "/dev/null"])
    assert status == 2 and "needs a model" in err


def test_collect_with_format_examples_sends_and_records_each_request_with_its_example(tmp_path):
    from llm_stub.recorded import record_line
    from reference.harness.format_examples import with_format_example

    records = load_records(DEMO)
    answers = tmp_path / "answers.jsonl"  # the changed requests, answered as the originals were
    answers.write_text("".join(record_line(with_format_example(q), a) + "\n" for q, a in records))
    out = tmp_path / "variant.jsonl"
    status, _, err = _run(["corpus", "collect", str(DEMO), "--per-purpose", "2", "--format-examples",
                           "--out", str(out), "--llm", f"replay:{answers}"])
    assert status == 0, err
    expected = [with_format_example(r) for r in pick_requests(records, 2)]
    assert [q for q, _ in load_records(out)] == expected
