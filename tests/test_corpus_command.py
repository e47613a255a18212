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
