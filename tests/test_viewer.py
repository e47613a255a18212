"""The episode viewer without a browser: what the page holds, its escaping, its determinism, the CLI's contract."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from reference.cli import main
from reference.pictures.viewer import episode_page, script_json
from reference.pictures.viewer_dahlia import dahlia_episode, prompt_sections
from reference.pictures.viewer_tta import ViewerError, tta_episode
from viewer_pages import build

ROOT = Path(__file__).resolve().parent.parent
HOSTILE = "</script><script>alert(1)</script><!-- é \"quoted\" 'single' & &amp; \u2028 {{data}} ☕"


def lhref(*args, env=None):
    return subprocess.run([sys.executable, "-m", "reference", *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})})


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    folder = tmp_path_factory.mktemp("viewer")
    return {name: build(name, folder) for name in ("hard", "dahlia")}


def data_block(html: str) -> dict:
    blocks = re.findall(r'<script type="application/json" id="episode">(.*?)</script>', html, re.S)
    assert len(blocks) == 1
    return json.loads(blocks[0])


def test_the_tta_document_follows_the_run(pages):
    page = pages["hard"]
    doc = tta_episode(page.trace)
    visits = page.summary["visits"]
    assert [(v["node"], v["ok"]) for v in doc["visits"]] == \
        [(next(i for i, n in enumerate(doc["nodes"]) if n["id"] == v["id"]), v["ok"]) for v in visits]
    assert len(doc["nodes"]) == len(list(re.finditer(r'"subtask"', json.dumps(page.trace["tree"]))))
    inserted = {n["id"] for n in doc["nodes"] if n["inserted"]}
    assert inserted and all(not n["born"] < min(s for s, st in enumerate(doc["steps"]) if st["phase"] == "Alg. 2")
                            for n in doc["nodes"] if n["id"] in inserted)  # Alg. 2's nodes come after Alg. 1's
    # each visit's search: one step per expansion and per try, and the pops are the tries in order
    for v, search in enumerate(page.trace["search"]):
        mine = [s for s in doc["steps"] if s["phase"] == "A*" and s["visit"] == v]
        assert len(mine) == len(search["expansions"]) + len(search["tries"])
        popped = [doc["visits"][v]["candidates"][s["search"]["popped"]]["action"] for s in mine
                  if "popped" in s["search"]]
        assert popped == [t["action"] for t in search["tries"]]
    failures = [k for k, v in enumerate(visits) if not v["ok"] and k + 1 < len(visits)]
    backtracks = [s for s in doc["steps"] if "backtrack" in s]
    assert [doc["nodes"][s["backtrack"]]["id"] for s in backtracks] == [visits[k + 1]["id"] for k in failures]


def test_the_dahlia_document_follows_the_run(pages):
    page = pages["dahlia"]
    doc = dahlia_episode(page.trace)
    assert [e["error"] for e in doc["episodes"]] == [e["error"] for e in page.summary["episodes"]]
    assert [e["report"] for e in doc["episodes"]] == [e["report"] for e in page.summary["episodes"]]
    assert all(len(e["before"]["camera"]) == len(e["after"]["camera"]) == 2 for e in doc["episodes"])
    assert all(e["before"]["scene"].startswith("data:image/svg+xml;base64,") for e in doc["episodes"])
    titles = [t for t, _ in doc["episodes"][0]["prompt"]]
    assert titles[0] == "system message" and "Current Task" in titles and "Task Examples" in titles


def test_prompt_sections_split_on_the_framed_headers_only():
    rule = "# " + "-" * 40
    text = f"intro\n{rule}\n# First\n{rule}\none\n# not a header\n{rule}\n# Second\n{rule}\ntwo"
    assert prompt_sections([{"role": "user", "content": text}]) == \
        [["prompt", "intro"], ["First", "one\n# not a header"], ["Second", "two"]]


def test_script_json_cannot_end_its_script_block():
    text = script_json({"a": HOSTILE})
    assert not set("<>&") & set(text) and "\u2028" not in text
    assert json.loads(text) == {"a": HOSTILE}


def test_hostile_text_of_a_trace_reaches_the_page_only_as_data(pages):
    trace = json.loads(json.dumps(pages["hard"].trace))
    trace["goal"] = trace["task"] = HOSTILE
    for search in trace["search"]:
        for event in search["events"]:
            if "observation" in event:
                event["observation"] = HOSTILE + event["observation"]
        for tried in search["tries"]:
            tried["reason"] = HOSTILE
    html = episode_page(tta_episode(trace), HOSTILE, HOSTILE)
    assert html.count("</script>") == 2 and html.count("<script") == 2  # the data block and the script
    assert "<script>alert" not in html and "<!--" not in html
    assert "<title>&lt;/script&gt;" in html and "{{data}}" in html  # the title is text, filled in once
    doc = data_block(html)
    assert doc["goal"] == HOSTILE and any(s.startswith(HOSTILE) for s in doc["strings"])


def test_the_page_fetches_nothing():
    html = episode_page({"kind": "dahlia", "nodes": [], "steps": [], "episodes": [], "strings": [], "visits": []},
                        "t", "s")
    policy = re.search(r'http-equiv="Content-Security-Policy" content="([^"]*)"', html)[1]
    assert policy.startswith("default-src 'none'") and "img-src data:" in policy
    assert not re.search(r"(src|href)=\"(?!data:|#)", html)
    assert "http://" not in html and "https://" not in html


def test_images_other_than_png_data_urls_are_dropped(pages):
    trace = json.loads(json.dumps(pages["dahlia"].trace))
    for call in trace["llm"]:
        for message in call["request"]["messages"]:
            if message.get("images"):
                message["images"][0] = "javascript:alert(1)"
                message["images"][-1] = "https://example.com/x.png"
    episode = dahlia_episode(trace)["episodes"][0]
    assert all(src.startswith("data:image/png;base64,") for src in episode["before"]["camera"] +
               episode["after"]["camera"])
    assert len(episode["before"]["camera"]) + len(episode["after"]["camera"]) == 2


@pytest.mark.parametrize("command", [["tta", "--task", "3"], ["dahlia", "--task", "A", "--seed", "5"]])
def test_the_page_is_byte_identical_across_runs_and_hash_seeds(tmp_path, command):
    pages = []
    for seed in ("0", "4242"):
        path = tmp_path / f"page-{seed}.html"
        assert lhref(*command, "--html", str(path), "--json", env={"PYTHONHASHSEED": seed}).returncode == 0
        pages.append(path.read_bytes())
    assert pages[0] == pages[1]


def test_view_writes_the_page_the_run_wrote(pages, tmp_path):
    for name, page in pages.items():
        trace = tmp_path / f"{name}.json"
        trace.write_text(json.dumps(page.trace), encoding="utf-8")
        assert main(["view", str(trace), "--html", str(tmp_path / f"{name}.html")]) == 0
        assert (tmp_path / f"{name}.html").read_bytes() == page.html.read_bytes()


def test_view_of_a_recording_replays_the_command_that_made_it(tmp_path):
    assert main(["view", "fixtures/recorded/dahlia-A-seed1-full.jsonl", "--html", str(tmp_path / "a.html")]) == 0
    doc = data_block((tmp_path / "a.html").read_text(encoding="utf-8"))
    assert doc["kind"] == "dahlia" and doc["task"] == "A"


def one_error_line(result) -> str:
    assert result.returncode == 2 and result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("lhref: error: "), result.stderr
    return lines[0]


def test_view_refuses_what_is_not_a_trace(pages, tmp_path):
    cases = {"list.json": "[]", "other.json": '{"a": 1}', "bad.json": "{", "fields.json": '{"tree": 5}'}
    cases["types.json"] = json.dumps({**pages["hard"].trace, "plans": 5})
    old = json.loads(json.dumps(pages["hard"].trace))
    for search in old["search"]:
        del search["events"]
    cases["old.json"] = json.dumps(old)
    tampered = json.loads(json.dumps(pages["hard"].trace))
    tampered["tree"]["children"] = tampered["tree"]["children"][:1]
    cases["tampered.json"] = json.dumps(tampered)
    words = {"list.json": "a JSON object", "other.json": "neither", "bad.json": "not valid JSON",
             "fields.json": "no 'plans' field", "types.json": "malformed", "old.json": "predates",
             "tampered.json": "tree"}
    for name, content in cases.items():
        (tmp_path / name).write_text(content, encoding="utf-8")
        line = one_error_line(lhref("view", str(tmp_path / name), "--html", str(tmp_path / "out.html")))
        assert words[name] in line, line
    assert not (tmp_path / "out.html").exists()
    (tmp_path / "calls.jsonl").write_text("", encoding="utf-8")
    assert "MANIFEST.json" in one_error_line(lhref("view", str(tmp_path / "calls.jsonl"), "--html",
                                                    str(tmp_path / "out.html")))
    assert "viewer shows runs of" in one_error_line(lhref("view", "fixtures/recorded/table2-one-seed.jsonl", "--html",
                                                          str(tmp_path / "out.html")))


def test_html_on_the_path_of_another_output_is_refused_before_any_work(tmp_path):
    same = str(tmp_path / "same")
    for command in (["tta", "--task", "3", "--trace", same], ["dahlia", "--task", "A", "--trace", same],
                    ["demo", "--svg", same], ["view", same], ["dahlia", "--task", "A", "--render", same]):
        line = one_error_line(lhref(*command, "--html", same))
        assert "same file" in line or "same path" in line, line
    assert not Path(same).exists()
    assert "--fig2" in one_error_line(lhref("demo", "--fig2", "--html", str(tmp_path / "x.html")))
    assert "no such directory" in one_error_line(lhref("tta", "--html", str(tmp_path / "missing" / "x.html")))


def test_view_has_help():
    result = lhref("view", "--help")
    assert result.returncode == 0 and "--html" in result.stdout and "TRACE" in result.stdout


def test_a_search_event_that_pops_another_action_is_refused(pages):
    trace = json.loads(json.dumps(pages["hard"].trace))
    search = next(s for s in trace["search"] if len(s["tries"]) > 1)
    pops = [e for e in search["events"] if "try" in e]
    pops[0]["popped"], pops[1]["popped"] = pops[1]["popped"], pops[0]["popped"]
    with pytest.raises(ViewerError, match="not its action"):
        tta_episode(trace)


def test_a_run_with_no_subtask_ends_in_failure_without_visits(pages):
    trace = pages["hard"].trace
    empty = {**trace, "plans": [[], [], []], "tree": {"subtask": None, "children": []}, "targets": [], "visits": [],
             "subtasks": [], "search": [], "status": "FAILURE",
             "llm": [c for c in trace["llm"] if c["request"]["purpose"] == "plan"]}
    doc = tta_episode(empty)
    assert doc["visits"] == [] and len(doc["nodes"]) == 1
    assert doc["steps"][-1]["title"] == "no subtask in any plan: FAILURE"


def test_a_real_model_run_that_proposed_no_subtask_shows_what_the_planners_wrote(tmp_path):
    recording = ROOT / "fixtures/recorded/smollm2-135m-instruct-q4_1-tta-base-simple-0000.jsonl"
    assert main(["view", str(recording), "--html", str(tmp_path / "small.html")]) == 0
    doc = data_block((tmp_path / "small.html").read_text(encoding="utf-8"))
    plans = [json.loads(line) for line in recording.read_text(encoding="utf-8").splitlines() if line.strip()]
    written = [call["response"]["texts"][0] for call in plans if call["request"]["purpose"] == "plan"]
    assert [doc["strings"][k] for k in doc["steps"][0]["answers"]] == written
    assert doc["steps"][-1]["title"] == "no subtask in any plan: FAILURE"
