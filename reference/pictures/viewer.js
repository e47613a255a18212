// The episode viewer (reference/pictures/viewer.py). Reads the episode from the JSON block, puts every
// text into the page with textContent (never as HTML), and moves through its steps: buttons, slider,
// arrow keys, play, and the URL fragment #step=N (1-based), which it also keeps up to date.
"use strict";
(function () {
  const doc = JSON.parse(document.getElementById("episode").textContent);
  const steps = doc.steps, nodes = doc.nodes, last = steps.length - 1;
  let current = 0, timer = null;

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === "class") e.className = v; else e.setAttribute(k, v);
    }
    for (const c of children) e.append(c === null || c === undefined ? "" : c);
    return e;
  }
  const $ = (id) => document.getElementById(id);
  const num = (x) => (x === null || x === undefined) ? "–" : Number(x).toFixed(4);

  // ------------------------------------------------------------------ the tree (or the episode list)
  const rows = [];  // per node: {li, link}
  const children = nodes.map(() => []);
  nodes.forEach((n, i) => { if (n.parent !== null) children[n.parent].push(i); });

  function nodeLabel(n) {
    const span = el("span");
    if (n.id !== undefined && n.id !== "") span.append(el("span", {class: "nid"}, "[" + n.id + "] "));
    span.append(n.label !== undefined ? n.label : (n.subtask === null ? "(root)" : n.subtask));
    if (n.target !== undefined && n.target !== null) {
      span.append(el("span", {class: "badge target", title: "failure-prone (Alg. 2 target)"}, "target"));
    }
    return span;
  }

  function firstStep(i) {  // where a node's link goes: its own step, its first visit, or where it was born
    const n = nodes[i];
    if (n.link !== undefined) return n.link;
    return n.visits.length ? n.visits[0][0] : n.born;
  }

  function buildTree() {
    function build(i) {
      const n = nodes[i];
      const toggle = el("button", {class: "toggle" + (children[i].length ? "" : " none"), "aria-label": "fold"},
                        "▾");
      const link = el("a", {class: "node" + (n.inserted ? " inserted" : ""), href: "#step=" + (firstStep(i) + 1),
                            "data-node": String(i)}, nodeLabel(n));
      const li = el("li", {"data-node": String(i)}, el("div", {class: "row"}, toggle, link));
      toggle.addEventListener("click", () => {
        li.classList.toggle("folded");
        toggle.textContent = li.classList.contains("folded") ? "▸" : "▾";
      });
      rows[i] = {li, link, toggle, badge: null, list: null};
      if (children[i].length) li.append(rows[i].list = el("ul", {class: "tree"}, ...children[i].map(build)));
      return li;
    }
    const roots = nodes.map((n, i) => i).filter((i) => nodes[i].parent === null);
    const top = el("ul", {class: "tree"}, ...roots.map(build));
    $("tree").append(top);
  }

  // Before the ordering by agreement (TTA* D9) siblings stand in Alg. 1's order of first appearance.
  let builtOrder = false;
  function arrange(s) {
    const early = doc.reordered !== undefined && s < doc.reordered;
    if (early === builtOrder) return;
    builtOrder = early;
    const rank = (i) => nodes[i].built_order === undefined ? 1e9 : nodes[i].built_order;  // inserted: last, stable
    nodes.forEach((n, i) => {
      if (!rows[i].list) return;
      const order = early ? children[i].slice().sort((a, b) => rank(a) - rank(b)) : children[i];
      for (const c of order) rows[i].list.append(rows[c].li);  // append moves an element: no copy is made
    });
  }

  function foldAll(test) {
    nodes.forEach((n, i) => {
      if (!children[i].length) return;
      const fold = test(i);
      rows[i].li.classList.toggle("folded", fold);
      rows[i].toggle.textContent = fold ? "▸" : "▾";
    });
  }
  function visitedBelow(i) {
    return nodes[i].visits.length > 0 || children[i].some(visitedBelow);
  }

  function paintTree(s) {
    const step = steps[s];
    arrange(s);
    nodes.forEach((n, i) => {
      const r = rows[i];
      r.li.classList.toggle("unborn", n.born > s);
      let state = "";
      let count = 0;
      for (const [start, end, number, ok] of n.visits) {
        if (start > s) break;
        state = end <= s ? (ok ? "ok" : "fail") : "running";
        count = number;
      }
      r.link.classList.remove("ok", "fail", "running", "current", "backtrack");
      if (state) r.link.classList.add(state);
      if (step.node === i) r.link.classList.add("current");
      if (step.backtrack === i) r.link.classList.add("backtrack");
      const target = r.link.querySelector(".badge.target");
      if (target) target.hidden = s < n.target;  // a target once FindFailures has found it
      if (r.badge) { r.badge.remove(); r.badge = null; }
      if (count && doc.kind === "tta") {  // an episode's label already says what it is
        r.badge = el("span", {class: "badge visit", title: "visit number"}, "visit " + count);
        r.link.append(r.badge);
      }
    });
    for (const i of [step.node, step.backtrack]) {
      if (i === undefined || i === null) continue;
      for (let p = nodes[i].parent; p !== null; p = nodes[p].parent) {
        rows[p].li.classList.remove("folded");
        rows[p].toggle.textContent = "▾";
      }
    }
    const focus = step.node !== undefined && step.node !== null ? rows[step.node].link : null;
    if (focus) {  // scroll the tree pane only, never the window: the controls stay where the reader's eyes are
      const pane = $("treepane"), r = focus.getBoundingClientRect(), p = pane.getBoundingClientRect();
      if (r.top < p.top || r.bottom > p.bottom) pane.scrollTop += r.top - p.top - p.height / 3;
    }
  }

  // ------------------------------------------------------------------ the paper
  function paper(step) {
    const box = $("paper");
    box.replaceChildren();
    const lines = {};
    for (const [alg, line] of step.lines || []) (lines[alg] = lines[alg] || new Set()).add(line);
    for (const alg of Object.keys(lines)) {
      const [title, text] = doc.paper.algorithms[alg];
      const listing = el("div", {class: "listing", id: "paper-" + alg});
      text.forEach((line, k) => listing.append(el("div", {class: lines[alg].has(k + 1) ? "hit" : ""},
                                                  String(k + 1).padStart(2) + ": " + line)));
      box.append(el("h3", {}, title), listing);
    }
    for (const ref of step.refs) {
      const text = doc.paper.equations[ref] || doc.paper.sections[ref];
      if (text) box.append(el("p", {id: "paper-" + ref.replace(/\W+/g, "-")}, el("b", {}, ref + ": "), text));
    }
  }

  function refButtons(step) {
    const box = $("refs");
    box.replaceChildren();
    for (const ref of step.refs) {
      const b = el("button", {title: "show in the paper panel"}, ref);
      const alg = /^Alg\. (\d)/.exec(ref);
      const target = alg ? "paper-alg" + alg[1] : "paper-" + ref.replace(/\W+/g, "-");
      b.addEventListener("click", () => { const t = $(target); if (t) t.scrollIntoView({block: "center"}); });
      box.append(b);
    }
  }

  // ------------------------------------------------------------------ TTA* details
  function plansTable() {
    const t = el("table", {}, el("tr", {}, el("th", {}, "planner"), el("th", {}, "subtasks")));
    doc.plans.forEach((p, i) => t.append(el("tr", {}, el("td", {class: "num"}, String(i + 1)),
                                             el("td", {}, p.join(" → ") || "(no subtask)"))));
    return t;
  }

  const TERMS = [["c_path", "C_path Eq. 3"], ["c_state", "C_state Eq. 5"], ["c_action", "C_action Eq. 7"],
                 ["c_key", "C_key Eq. 9"], ["g", "g Eq. 2"], ["h", "h Eq. 6"], ["f", "f Eq. 1"]];

  function candidateRow(visit, k, cls) {
    const c = visit.candidates[k];
    const path = c.history.length ? c.history.join(" → ") + " → " : "";
    const row = el("tr", {class: cls, "data-candidate": String(k)}, el("td", {class: "num"}, String(k + 1)),
                   el("td", {}, el("span", {class: "nid"}, path), c.action));
    for (const [key] of TERMS) row.append(el("td", {class: "num"}, num(c[key])));
    row.append(el("td", {}, c.futures ? c.futures.join(", ") : "–"));
    return row;
  }

  function candidateTable(visit, ids, classOf, id) {
    const head = el("tr", {}, el("th", {}, "#"), el("th", {}, "action (after its path)"));
    for (const [, label] of TERMS) {
      const [term, eq] = label.split(" Eq. ");
      head.append(el("th", {class: "term"}, term, el("small", {}, "Eq. " + eq)));
    }
    head.append(el("th", {class: "term", title: "lengths of the futures the LLM sampled (Eq. 7)"}, "futures"));
    const t = el("table", {class: "candidates", id: id}, head);
    for (const k of ids) t.append(candidateRow(visit, k, classOf(k)));
    return t;
  }

  function searchDetail(s, step) {
    const visit = doc.visits[step.visit], out = [];
    const tried = [];  // the pops of this visit up to this step, in order
    for (let k = 0; k <= s; k++) {
      const q = steps[k];
      if (q.visit === step.visit && q.search && q.search.popped !== undefined) tried.push([q.search.popped, q.search]);
    }
    const search = step.search;
    out.push(el("p", {id: "visitline"}, `visit ${step.visit + 1} of ${doc.visits.length}: ` +
                `${visit.candidates.length} candidates scored, ${visit.tried} tried, ${visit.valid} executable; ` +
                (visit.ok ? "succeeded" : "failed") + ` (${visit.reason})`));
    if (search.popped !== undefined) {
      out.push(el("h3", {}, "Popped and tried"),
               candidateTable(visit, [search.popped], () => "popped" + (visit.candidates[search.popped].valid
                                                                           ? "" : " invalid"), "popped"));
    }
    if (search.open) {
      out.push(el("h3", {}, `Open list (${search.open.length}), lowest f first`));
      out.push(search.open.length ? candidateTable(visit, search.open, (k) => search.new.includes(k) ? "new" : "",
                                                   "open")
                                  : el("p", {id: "open"}, "(empty)"));
    }
    if (tried.length) {
      out.push(el("h3", {}, "Tried so far, in order"));
      const t = el("table", {class: "tried"}, el("tr", {}, el("th", {}, "#"), el("th", {}, "action"),
                                                  el("th", {}, "f"), el("th", {}, "executable")));
      tried.forEach(([k, srch], i) => {
        const c = visit.candidates[k];
        t.append(el("tr", {class: srch.committed ? "committed" : (c.valid ? "" : "invalid")},
                    el("td", {class: "num"}, String(i + 1)), el("td", {}, c.action), el("td", {class: "num"}, num(c.f)),
                    el("td", {}, c.valid ? "yes" : "no")));
      });
      out.push(t);
    }
    if (search.end) {
      out.push(el("h3", {}, "Committed path"), el("pre", {id: "committed"}, visit.actions.join("\n") || "(none)"));
    }
    return out;
  }

  // ------------------------------------------------------------------ DAHLIA details
  function codeBlock(code, error) {
    const ol = el("ol", {class: "code"});
    code.replace(/\n$/, "").split("\n").forEach((line, k) => {
      const li = el("li", {}, line);
      if (error && error.line === k + 1) {
        li.className = "fail";
        li.setAttribute("data-error", `${error.type}: ${error.message}`);
      }
      ol.append(li);
    });
    return ol;
  }

  function image(src, cls, caption) {
    return el("figure", {}, el("img", {class: cls, src: src, alt: caption}), el("figcaption", {}, caption));
  }

  function episodeDetail(step) {
    const e = doc.episodes[step.episode], out = [];
    if (step.part === "prompt") {
      out.push(el("p", {}, `The planner's prompt, ${e.prompt.length} section(s) (click to unfold):`));
      for (const [title, text] of e.prompt) {
        out.push(el("details", {class: "section"}, el("summary", {}, `${title} (${text.length} characters)`),
                    el("pre", {}, text)));
      }
    } else if (step.part === "code") {
      const error = e.error;
      out.push(el("p", {class: "verdict " + (e.status === "ok" ? "ok" : "fail"), id: "codestatus"}, e.code_status));
      out.push(codeBlock(e.code, error));
      for (const helper of e.helpers) {
        out.push(el("details", {}, el("summary", {}, "helper generated by parse_function"), el("pre", {}, helper)));
      }
      out.push(el("h3", {}, `Action log (${e.actions.length})`));
      const t = el("table", {id: "actions"}, el("tr", {}, el("th", {}, "#"), el("th", {}, "call"),
                                                el("th", {}, "outcome")));
      e.actions.forEach((a, k) => t.append(el("tr", {class: a.ok ? "" : "invalid"},
                                              el("td", {class: "num"}, String(k + 1)), el("td", {}, a.text),
                                              el("td", {}, a.ok ? "ok" : "FAILED"))));
      out.push(e.actions.length ? t : el("p", {}, "(no action ran)"));
      if (e.printed) out.push(el("h3", {}, "Printed"), el("pre", {}, e.printed));
    } else if (step.part === "report") {
      const r = e.report || {success: false, residuals: []};
      out.push(el("p", {class: "verdict " + (r.success ? "ok" : "fail"), id: "verdict"},
                  "reporter: " + (r.success ? "task done" : "task not done")));
      if (r.note) out.push(el("p", {}, r.note));
      if ((r.residuals || []).length) {
        const t = el("table", {id: "residuals"}, el("tr", {}, el("th", {}, "object"), el("th", {}, "location"),
                                                   el("th", {}, "still to be"), el("th", {}, "target")));
        for (const res of r.residuals) {
          t.append(el("tr", {}, el("td", {}, String(res.object)), el("td", {}, JSON.stringify(res.location)),
                      el("td", {}, String(res.action)),
                      el("td", {}, String(res.target === undefined ? "" : res.target))));
        }
        out.push(el("h3", {}, "Residuals (what the reporter says is not done yet)"), t);
      }
      const box = el("table", {class: "images"}, el("tr", {}, el("th", {}, "before the plan"),
                                                  el("th", {}, "after the plan")));
      const scenes = el("tr", {}), cameras = el("tr", {});
      for (const [moment, shots] of [["before", e.before], ["after", e.after]]) {
        const caption = `${moment}: the scene, labelled for people`;
        scenes.append(el("td", {}, shots.scene ? image(shots.scene, "scene", caption) : "(no scene recorded)"));
        cameras.append(el("td", {}, ...shots.camera.map((src, k) => image(src, "camera",
          `${moment}: what the reporter saw (${k ? "depth" : "RGB"} camera)`))));
      }
      box.append(scenes, cameras);
      out.push(box);
    } else if (step.part === "feedback") {
      out.push(el("pre", {id: "feedback"}, e.feedback.join("\n") || "(none)"));
    }
    return out;
  }

  // ------------------------------------------------------------------ one step
  function show(s, keepHash) {
    current = Math.max(0, Math.min(last, s));
    const step = steps[current];
    $("slider").value = String(current);
    $("counter").textContent = `step ${current + 1} / ${steps.length}`;
    $("phase").textContent = step.phase;
    $("steptitle").textContent = step.title;
    $("steptext").textContent = step.text;
    $("note").textContent = step.note || "";
    $("prev").disabled = current === 0;
    $("next").disabled = current === last;
    let done = 0;
    for (const n of nodes) for (const v of n.visits) if (v[1] <= current) done++;  // [start, end, number, ok]
    $("visits").textContent = doc.kind === "tta" ? `visits done ${done} / ${doc.visits.length}`
                                                 : `episodes done ${done} / ${doc.episodes.length}`;
    refButtons(step);
    paper(step);
    const detail = $("detail");
    detail.replaceChildren();
    if (step.plans) detail.append(plansTable());
    (step.answers || []).forEach((k, i) => detail.append(el("details", {class: "answer"},
      el("summary", {}, `planner ${i + 1}'s answer, as the LLM wrote it`), el("pre", {}, doc.strings[k]))));
    if (step.search && doc.kind === "tta") detail.append(...searchDetail(current, step));
    if (step.episode !== undefined) detail.append(...episodeDetail(step));
    if (step.observation !== undefined && step.observation !== null) {
      detail.append(el("details", {open: ""}, el("summary", {}, "Observation (what the LLM was shown)"),
                       el("pre", {id: "observation"}, doc.strings[step.observation])));
    }
    paintTree(current);
    if (!keepHash && history.replaceState) history.replaceState(null, "", "#step=" + (current + 1));
  }

  function stepFromHash() {
    const m = /(?:^#|&)step=(\d+)/.exec(location.hash);
    return m ? parseInt(m[1], 10) - 1 : null;
  }

  function play() {
    if (timer) { clearInterval(timer); timer = null; $("play").textContent = "▶ play"; return; }
    if (current === last) show(0);
    $("play").textContent = "❚❚ pause";
    timer = setInterval(() => { if (current >= last) play(); else show(current + 1); }, 700);
  }

  const LEGEND = doc.kind === "tta"
    ? [["current", "current"], ["backtrack", "backtrack target"], ["running", "running"], ["ok", "succeeded"],
       ["fail", "failed"], ["inserted", "inserted by Alg. 2"]]
    : [["current", "current"], ["running", "running"], ["ok", "reporter: done"], ["fail", "reporter: not done"]];
  $("legend").append(...LEGEND.map(([cls, text]) => el("span", {class: cls}, text)));
  if (doc.kind !== "tta") $("fold").remove();
  buildTree();
  $("slider").max = String(last);
  $("slider").addEventListener("input", () => show(parseInt($("slider").value, 10)));
  $("prev").addEventListener("click", () => show(current - 1));
  $("next").addEventListener("click", () => show(current + 1));
  $("play").addEventListener("click", play);
  $("unfold").addEventListener("click", () => foldAll(() => false));
  if ($("fold")) $("fold").addEventListener("click", () => foldAll((i) => !visitedBelow(i)));
  document.addEventListener("keydown", (ev) => {
    if (ev.target && ev.target.tagName === "INPUT") return;  // the slider moves itself and says so by "input"
    if (ev.key === "ArrowRight") { show(current + 1); ev.preventDefault(); }
    else if (ev.key === "ArrowLeft") { show(current - 1); ev.preventDefault(); }
    else if (ev.key === "Home") { show(0); ev.preventDefault(); }
    else if (ev.key === "End") { show(last); ev.preventDefault(); }
  });
  window.addEventListener("hashchange", () => { const s = stepFromHash(); if (s !== null) show(s, true); });
  const start = stepFromHash();
  show(start === null ? 0 : start, start === null);
  if (doc.kind === "tta") foldAll((i) => !visitedBelow(i));
  paintTree(current);
})();
