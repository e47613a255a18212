"""The episode viewer in a real browser: headless Chromium drives the three pages of record.

Each test opens a page, moves with the controls a reader uses (keys, buttons, the slider, node links,
the URL fragment) and checks the DOM against what the run recorded (its --json and --trace), then
that the page logged no error and requested nothing but itself. Without Chromium these tests are
skipped, and with LHREF_BROWSER=1 (.ci/run) they fail (tests/browser.py).
"""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

import pytest

from browser import Browser, require_browser
from viewer_pages import build, step_of

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    require_browser()
    folder = tmp_path_factory.mktemp("viewer")
    return {name: build(name, folder) for name in ("demo", "hard", "dahlia")}


@pytest.fixture(scope="module")
def browser():
    b = Browser(require_browser())
    yield b
    b.close()


def text(b: Browser, selector: str) -> str:
    return b.evaluate(f"(document.querySelector({json.dumps(selector)}) || {{textContent: null}}).textContent")


def count(b: Browser, selector: str) -> int:
    return b.evaluate(f"document.querySelectorAll({json.dumps(selector)}).length")


def settle(b: Browser) -> None:
    """Let the page handle what was queued (a hashchange event runs after the script that caused it)."""
    b.evaluate("new Promise(done => setTimeout(done, 30))")


def go(b: Browser, page, step: int) -> None:
    b.open(f"{page.url}#step={step}")


def clean(b: Browser, page) -> None:
    """No error logged, and no request but the page itself (data: images are not requests to anywhere)."""
    assert b.errors() == []
    assert {url for url in b.requests() if not url.startswith("data:")} <= {page.url}
    assert b.evaluate("performance.getEntriesByType('resource').length") == 0


def test_demo_grows_the_tree_then_backtracks_to_the_right_sibling(pages, browser):
    page, b = pages["demo"], browser
    b.open(page.url)
    total = len(page.document()["steps"])
    assert text(b, "#counter") == f"step 1 / {total}"
    assert count(b, "#tree li:not(.unborn)") == 1  # the root alone: no planner's subtask is in yet
    b.key("ArrowRight")
    assert text(b, "#counter") == f"step 2 / {total}"
    assert count(b, "#tree li:not(.unborn)") == 2
    assert page.summary["plans"][0][0] in text(b, "a.node.current")  # Alg. 1 took plan 1's first subtask

    visits = page.summary["visits"]
    failed = next(k for k, v in enumerate(visits) if not v["ok"])
    failed_id, fallback_id = visits[failed]["id"], visits[failed + 1]["id"]
    b.evaluate(f"[...document.querySelectorAll('a.node')].find(a => a.querySelector('.nid') && "
               f"a.querySelector('.nid').textContent === '[{failed_id}] ').click()")  # the node's link to its step
    settle(b)
    assert text(b, "#steptitle").startswith(f"visit {failed + 1}: [{failed_id}]")
    assert text(b, "a.node.current .nid") == f"[{failed_id}] "
    for _ in range(300):
        if "FAILED" in text(b, "#steptitle"):
            break
        b.key("ArrowRight")
    assert text(b, "#steptitle") == f"visit {failed + 1}: [{failed_id}] FAILED"
    assert text(b, "a.node.fail.current .nid") == f"[{failed_id}] "
    assert text(b, "a.node.backtrack .nid") == f"[{fallback_id}] "
    assert f"[{fallback_id}]" in text(b, "#note")
    assert text(b, "#visits") == f"visits done {failed + 1} / {len(visits)}"
    assert "FindFallback(node)" in text(b, "#paper-alg3 div.hit:nth-of-type(6)")  # Alg. 3 l.6 is marked
    b.key("ArrowLeft")
    assert count(b, "a.node.backtrack") == 0 and text(b, "#visits") == f"visits done {failed} / {len(visits)}"
    b.key("End")
    assert text(b, "#steptitle") == f"Alg. 3 returns {page.summary['status']}"
    assert text(b, "#counter") == f"step {total} / {total}" and b.evaluate("location.hash") == f"#step={total}"
    clean(b, page)


def test_hard_task_shows_each_subtask_search_with_its_open_list(pages, browser):
    page, b = pages["hard"], browser
    v = next(k for k, s in enumerate(page.trace["search"]) if len(s["expansions"]) > 1
             and len(s["expansions"][0]["candidates"]) > 2)  # a visit whose first expansion offers a choice
    search = page.trace["search"][v]
    first = search["expansions"][0]["candidates"]
    step = step_of(page, lambda s: s["phase"] == "A*" and s.get("visit") == v)
    go(b, page, step)  # the first expansion of that visit
    assert count(b, "#open tr.new") == len(first)
    shown = b.evaluate("[...document.querySelectorAll('#open tr')].slice(1)"
                       ".map(r => [...r.cells].map(c => c.textContent))")
    assert sorted((row[1], row[6], row[7], row[8]) for row in shown) == \
        sorted((c["action"], f"{c['g']:.4f}", f"{c['h']:.4f}", f"{c['f']:.4f}") for c in first)

    b.key("ArrowRight")  # the first try: the lowest f is popped
    tried = search["tries"][0]
    assert text(b, "#steptitle").endswith(f"try 1: {tried['action']}")
    assert b.evaluate("document.querySelector('#popped tr.popped').cells[1].textContent").endswith(tried["action"])
    assert b.evaluate("document.querySelector('#popped tr.popped').cells[8].textContent") == f"{tried['f']:.4f}"
    opened = b.evaluate("[...document.getElementById('open').rows].slice(1)"
                        ".map(r => parseFloat(r.cells[8].textContent))")
    assert len(opened) == len(first) - 1  # what is left of the open list, lowest f first
    assert opened == sorted(opened) and all(f >= round(tried["f"], 4) for f in opened)
    assert text(b, "#visitline").startswith(f"visit {v + 1} of {len(page.trace['visits'])}:")
    assert text(b, "#observation") == search["events"][0]["observation"]
    assert page.html.stat().st_size < 400_000  # a hard task's page stays a few hundred kB
    clean(b, page)


def test_alg1_shows_its_own_order_until_the_ordering_by_agreement(pages, browser):
    page, b = pages["demo"], browser
    top = "[...document.querySelectorAll('#tree > ul > li > ul > li:not(.unborn)')].map(li => li.querySelector('a')" \
          ".textContent.replace(/^\\[[^\\]]*\\] /, '').replace(/(target|visit \\d+)/g, ''))"
    ordering = step_of(page, lambda s: s["title"] == "siblings ordered by agreement")
    go(b, page, ordering - 1)  # Alg. 1 is done: its root's children in order of first appearance
    built = list(dict.fromkeys(plan[0] for plan in page.summary["plans"] if plan))
    assert b.evaluate(top) == built
    b.key("ArrowRight")  # the ordering by agreement (D9): the trunk is where most planners agree
    final = [child["subtask"] for child in page.summary["tree"]["children"]]
    assert b.evaluate(top) == [s for s in final if s in built]
    assert built != b.evaluate(top)  # the demo's planners disagree on where to start
    b.key("ArrowLeft")
    assert b.evaluate(top) == built
    clean(b, page)


def test_alg2_marks_its_targets_and_inserts_dashed_branches(pages, browser):
    page, b = pages["hard"], browser
    visible = "[...document.querySelectorAll({})].filter(e => e.offsetParent !== null && !e.hidden).length"
    go(b, page, step_of(page, lambda s: s["title"] == "siblings ordered by agreement"))
    b.evaluate("document.getElementById('unfold').click()")
    assert b.evaluate(visible.format("'.badge.target'")) == 0 and b.evaluate(visible.format("'a.node.inserted'")) == 0
    b.key("ArrowRight")  # FindFailures
    assert text(b, "#steptitle") == f"FindFailures: {len(page.trace['targets'])} failure-prone node(s)"
    assert b.evaluate(visible.format("'.badge.target'")) == len(page.trace["targets"])
    b.key("End")
    b.evaluate("document.getElementById('unfold').click()")
    inserted = b.evaluate(visible.format("'a.node.inserted'"))
    tree_nodes = json.dumps(page.trace["tree"]).count('"subtask"') - 1  # the root aside
    constructed = len({tuple(plan[:j + 1]) for plan in page.trace["plans"] for j in range(len(plan))})  # Alg. 1
    assert inserted == tree_nodes - constructed > 0
    clean(b, page)


def test_the_page_fits_the_window_and_the_tree_folds(pages, browser):
    page, b = pages["hard"], browser
    last = len(page.document()["steps"])
    for width in (1280, 700):
        b.resize(width, 800)
        go(b, page, last)
        assert b.evaluate("document.documentElement.scrollWidth <= innerWidth"), width
    b.resize(1280, 800)
    never = [n for n in page.document()["nodes"] if not n["visits"]]
    assert count(b, "li.folded") > 0  # subtrees nobody entered start folded
    b.evaluate("document.getElementById('unfold').click()")
    assert count(b, "li.folded") == 0
    assert b.evaluate("[...document.querySelectorAll('a.node')].filter(a => a.offsetParent !== null).length") \
        == len(page.document()["nodes"])
    b.evaluate("document.getElementById('fold').click()")
    hidden = b.evaluate("[...document.querySelectorAll('a.node')].filter(a => a.offsetParent === null).length")
    assert 0 < hidden <= len(never)
    b.evaluate("document.querySelector('li[data-node=\"0\"] > .row > .toggle').click()")  # fold the root by hand
    assert b.evaluate("[...document.querySelectorAll('a.node')].filter(a => a.offsetParent !== null).length") == 1
    clean(b, page)


def test_play_slider_and_buttons(pages, browser):
    page, b = pages["hard"], browser
    b.open(page.url)
    b.evaluate("document.getElementById('next').click(); document.getElementById('next').click()")
    assert text(b, "#counter").startswith("step 3 /")
    b.evaluate("document.getElementById('prev').click()")
    assert text(b, "#counter").startswith("step 2 /")
    b.evaluate("const s = document.getElementById('slider'); s.value = '40'; s.dispatchEvent(new Event('input'))")
    assert text(b, "#counter").startswith("step 41 /")
    b.evaluate("document.getElementById('play').click()")
    b.evaluate("new Promise(done => setTimeout(done, 1600))")
    b.evaluate("document.getElementById('play').click()")  # pause
    reached = int(text(b, "#counter").split()[1])
    assert reached >= 43 and text(b, "#play") == "▶ play"
    b.evaluate("new Promise(done => setTimeout(done, 900))")
    assert int(text(b, "#counter").split()[1]) == reached  # paused means paused
    clean(b, page)


def test_dahlia_page_shows_the_failing_line_the_images_the_verdict_and_the_feedback(pages, browser):
    page, b = pages["dahlia"], browser
    first, second = page.summary["episodes"]
    go(b, page, 1)
    sections = b.evaluate("[...document.querySelectorAll('details.section')].map(d => [d.open, "
                          "d.querySelector('summary').textContent])")
    assert len(sections) >= 5 and not any(is_open for is_open, _ in sections)  # folded
    assert any(title.startswith("Current Task") for _, title in sections)
    assert any(title.startswith("Existing Method Explanations") for _, title in sections)

    b.key("ArrowRight")  # the code of episode 1
    error = first["error"]
    assert count(b, "ol.code li.fail") == 1
    assert b.evaluate("[...document.querySelectorAll('ol.code li')].findIndex(li => li.classList.contains('fail'))") \
        == error["line"] - 1
    assert error["type"] in b.evaluate("document.querySelector('ol.code li.fail').dataset.error")
    assert "rejected" in text(b, "#codestatus")

    b.key("ArrowRight")  # the reporter
    assert text(b, "#verdict") == "reporter: task not done"
    assert count(b, "#residuals tr") - 1 == len(first["report"]["residuals"])
    assert b.evaluate("[...document.images].map(i => i.complete && i.naturalWidth > 0)") == [True] * 6
    b.key("ArrowRight")  # the feedback that goes into the next prompt
    assert text(b, "#feedback") == "\n".join(first["feedback"])
    b.key("ArrowRight")  # episode 2's prompt carries it
    prompt = b.evaluate("[...document.querySelectorAll('details.section pre')].map(p => p.textContent).join('\\n')")
    assert all(line in prompt for line in first["feedback"])
    b.key("ArrowRight")
    assert count(b, "ol.code li.fail") == 0 and len(second["actions"]) == count(b, "#actions tr") - 1
    b.key("End")
    assert text(b, "#steptitle") == f"ground truth: task {'done' if page.summary['success'] else 'not done'}"
    assert text(b, "#visits") == "episodes done 2 / 2"
    clean(b, page)


def test_hostile_text_in_a_trace_stays_text(pages, browser, tmp_path):
    from reference.pictures.viewer import episode_page
    from reference.pictures.viewer_dahlia import dahlia_episode

    hostile = "</script><script>window.owned=1</script><b id=bold>é \"'&amp;</b>\u2028"
    trace = json.loads(json.dumps(pages["dahlia"].trace))
    trace["instruction"] = hostile
    trace["episodes"][0]["feedback"] = [hostile]
    trace["episodes"][0]["code"] = hostile + "\n" + trace["episodes"][0]["code"]
    path = tmp_path / "hostile.html"
    path.write_text(episode_page(dahlia_episode(trace), hostile, hostile), encoding="utf-8")
    b = browser
    b.open(f"{path.as_uri()}#step=4")
    assert b.evaluate("window.owned === undefined && document.getElementById('bold') === null")
    assert b.evaluate("document.scripts.length") == 2
    assert text(b, "#feedback") == hostile and text(b, "#title") == hostile and b.evaluate("document.title") == hostile
    assert b.errors() == []


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_screenshots_at_1280_by_800(pages, browser, tmp_path):
    """Screenshots of the three pages, for people to look at: into $LHREF_SCREENSHOTS if set, never the repository."""
    folder = Path(os.environ.get("LHREF_SCREENSHOTS") or tmp_path)
    b = browser
    b.resize(1280, 800)
    b.send("Emulation.setScrollbarsHidden", {"hidden": True})
    views = {"demo": step_of(pages["demo"], lambda s: "FAILED" in s["title"]),
             "hard": step_of(pages["hard"], lambda s: s["phase"] == "A*" and "popped" in s["search"]
                             and len(s["search"]["open"]) >= 5),  # a try with a long open list
             "dahlia": step_of(pages["dahlia"], lambda s: s.get("part") == "report")}
    for name, step in views.items():
        go(b, pages[name], step)
        shot = b.screenshot()
        assert png_size(shot) == (1280, 800)
        (folder / f"viewer-{name}.png").write_bytes(shot)
        clean(b, pages[name])
    b.send("Emulation.setScrollbarsHidden", {"hidden": False})
