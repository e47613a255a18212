// A port of the TTA* cost terms (the costs.* golden suites, Eq. 1-9) and the hashgram-v1 embedding
// (embedding.hashgram-v1) in plain JavaScript, written from fixtures/golden/README.md, docs/embedding.md,
// docs/porting.md ("The grammar of LLM text") and docs/spec-notes.md C1-C8. No packages: node:crypto gives SHA-256.
// Usage: node costs_port.mjs SUITE < inputs.jsonl > outputs.jsonl   (one input object per line, like `lhref golden run`)
import { createHash } from "node:crypto";
import { createInterface } from "node:readline";

class DomainError extends Error {}                 // an input outside the suite's domain: {"error": message}
const check = (ok, message) => { if (!ok) throw new DomainError(message); };
const isNum = (x) => typeof x === "number" && Number.isFinite(x);
const num = (d, k, lo, hi, openLo = false) => {
  const x = d[k];
  check(isNum(x) && (openLo ? x > lo : x >= lo) && x <= hi, `field ${k}: a number in ${openLo ? "(" : "["}${lo}, ${hi}]`);
  return x;
};
const text = (x, k) => { check(typeof x === "string", `field ${k}: a string`); return x; };
const texts = (x, k) => { check(Array.isArray(x) && x.every((t) => typeof t === "string"), `field ${k}: strings`); return x; };
const sum = (xs) => xs.reduce((a, b) => a + b, 0);

// ---- hashgram-v1 (docs/embedding.md)
const DIM = 256;
const words = (t) => t.replace(/[A-Z]/g, (c) => c.toLowerCase()).split(/[^a-z0-9]+/).filter((w) => w);
function features(t) {
  const ws = words(t), out = ws.map((w) => ["w:" + w, 1.0]);
  for (let i = 0; i + 1 < ws.length; i++) out.push([`b:${ws[i]} ${ws[i + 1]}`, 1.0]);
  for (const w of ws) { const p = `#${w}#`; for (let i = 0; i + 3 <= p.length; i++) out.push(["c:" + p.slice(i, i + 3), 0.5]); }
  return out;
}
const bucket = (f) => createHash("sha256").update(f, "utf8").digest().readUInt32BE(0) % DIM;
const cache = new Map();
function embed(t) {
  if (cache.has(t)) return cache.get(t);
  const v = new Array(DIM).fill(0);
  for (const [f, w] of features(t)) v[bucket(f)] += w;            // multiples of 0.5: exact in any order
  const len = Math.sqrt(sum(v.map((x) => x * x)));
  const out = len === 0 ? v : v.map((x) => x / len);
  cache.set(t, out);
  return out;
}
function sim(u, v) {                               // cosine clipped to [0, 1]; 0 if either vector is zero
  const uu = sum(u.map((x) => x * x)), vv = sum(v.map((x) => x * x));
  if (uu === 0 || vv === 0) return 0;
  return Math.min(1, Math.max(0, sum(u.map((x, i) => x * v[i])) / Math.sqrt(uu * vv)));
}

// ---- texts of the cost terms (README "Cost terms"; spec-notes C3)
const actionKey = (a) => a.replace(/[ \t\n\r\f\v]*\([0-9]+(?:\.[0-9]+)?\)/g, "").split(/[ \t\n\r\f\v]+/).filter((x) => x).join(" ");
const historyText = (actions) => actions.map(actionKey).join("; ");

// ---- Eq. 1-9
const norm = (x) => 1 - Math.exp(-((x / 8) ** 3));                     // Eq. 8
function softmax(sims, T) {                                           // Eq. 4, maximum subtracted
  if (sims.length === 0) return [];
  const top = Math.max(...sims), e = sims.map((s) => Math.exp((s - top) / T)), total = sum(e);
  return e.map((x) => x / total);
}
const cPath = (sims, w) => 1 - sum(sims.map((s, i) => w[i] * s));     // Eq. 3
const cState = (sims) => (sims.length === 0 ? 1 : 1 - Math.max(...sims)); // Eq. 5, empty S costs 1
const mix = (a, x, y) => a * x + (1 - a) * y;                         // Eq. 2 and Eq. 6
const cAction = (lengths) => (lengths.length === 0 ? 1 : norm(sum(lengths) / lengths.length));  // Eq. 7
function cKey(action, dProg) {                                        // Eq. 9, 1-based last occurrence
  if (dProg.length === 0) return 1;
  return 1 - sum(dProg.map((tau) => (tau.lastIndexOf(action) + 1) / tau.length)) / dProg.length;
}

// ---- a future's length (docs/porting.md, the grammar: ACTION and DONE over whole lines)
const WS = "[ \\t]*", MARKER = "(?:(?:[-*]|[0-9]+[.)])[ \\t]*)?", CLASS = "[A-Za-z0-9_]+(?:[ \\t]+[A-Za-z0-9_]+)*";
const ACTION = new RegExp(`^${WS}${MARKER}\\[[A-Za-z]+\\](?:${WS}<${CLASS}>${WS}\\([0-9]+(?:\\.[0-9]+)?\\)){0,2}${WS}$`);
const DONE = new RegExp(`^${WS}[Dd][Oo][Nn][Ee]${WS}\\.?${WS}$`);
function futureLength(t) {
  const lines = t.split("\n").map((l) => (l.endsWith("\r") ? l.slice(0, -1) : l));
  const count = lines.filter((l) => ACTION.test(l)).length;
  if (count > 0) return count;
  return lines.some((l) => DONE.test(l)) ? 0 : null;
}

// ---- costs.score: D_rel, S and D_prog (spec-notes C1, C2, C5, C6)
function score(d) {
  const cfg = d.config;
  check(cfg && isCount(cfg, "top_k") && cfg.top_k >= 1, "config.top_k >= 1");
  const T = num(cfg, "temperature", 0, Infinity, true), alpha = num(cfg, "alpha", 0, 1);
  check(d.embedding === "hashgram-v1", "embedding: hashgram-v1");
  const expert = d.expert;
  check(Array.isArray(expert), "expert: a list");
  for (const s of expert) {
    text(s.goal, "goal"); text(s.subtask, "subtask"); texts(s.actions, "actions"); texts(s.observations, "observations");
    check(s.observations.length === s.actions.length + 1, "one observation more than actions");
  }
  const history = texts(d.history, "history"), action = text(d.action, "action"), subtask = text(d.subtask, "subtask");
  const lengths = d.future_lengths;
  check(Array.isArray(lengths) && lengths.every((n, i) => isCount(lengths, i) && n >= 0 && n <= 1e6), "future_lengths");
  const goal = embed(subtask), start = embed(text(d.start_observation, "start_observation"));
  const ranked = expert.map((s, i) => {                                // mean of goal and start-state similarity
    const g = sim(goal, embed(s.subtask));
    return { i, g, key: -(g + sim(start, embed(s.observations[0]))) / 2 };
  }).sort((a, b) => a.key - b.key || a.i - b.i).slice(0, cfg.top_k);  // ties by position
  const weights = softmax(ranked.map((r) => r.g), T);
  const h = embed(historyText([...history, action])), obs = embed(text(d.observation, "observation"));
  const path = cPath(ranked.map((r) => sim(h, embed(historyText(expert[r.i].actions)))), weights);
  const key = actionKey(action), stateSet = [];
  for (const r of ranked) {                                            // t < |actions|; both conditions count once
    const s = expert[r.i];
    s.actions.forEach((a, t) => { if (t === history.length || actionKey(a) === key) stateSet.push(s.observations[t]); });
  }
  const state = cState(stateSet.map((o) => sim(obs, embed(o))));
  const classes = { similar: [], miscellaneous: [] };
  for (const s of expert) {
    const keys = s.actions.map(actionKey);
    if (!keys.includes(key)) continue;
    const g = sim(goal, embed(s.subtask));
    if (g >= 0.6) classes.similar.push(keys); else if (g >= 0.3) classes.miscellaneous.push(keys);
  }
  const dClass = classes.similar.length ? "similar" : classes.miscellaneous.length ? "miscellaneous" : "none";
  const act = cAction(lengths), k = cKey(key, dClass === "none" ? [] : classes[dClass]);
  const gv = mix(alpha, path, state), hv = mix(alpha, act, k);
  return { relevant: ranked.map((r) => r.i), weights, state_set_size: stateSet.length, d_prog_class: dClass,
           c_path: path, c_state: state, c_action: act, c_key: k, g: gv, h: hv, f: gv + hv };
}

const unit = (d, k) => num(d, k, 0, 1);
const run = {
  "costs.norm": (d) => ({ value: norm(num(d, "x", 0, Infinity)) }),
  "costs.softmax_weights": (d) => {
    check(Array.isArray(d.similarities), "similarities: a list");
    d.similarities.forEach((_, i) => num(d.similarities, i, 0, 1));
    return { weights: softmax(d.similarities, num(d, "temperature", 0, Infinity, true)) };
  },
  "costs.c_path": (d) => {
    check(d.embedding === "hashgram-v1" && Array.isArray(d.relevant), "embedding, relevant");
    const T = num(d, "temperature", 0, Infinity, true), h = embed(historyText(texts(d.history, "history")));
    const goal = embed(text(d.goal, "goal"));
    const gs = d.relevant.map((r) => sim(goal, embed(text(r.goal, "goal"))));
    const hs = d.relevant.map((r) => sim(h, embed(historyText(texts(r.history, "history")))));
    const w = softmax(gs, T);
    return { goal_similarities: gs, weights: w, history_similarities: hs, value: cPath(hs, w) };
  },
  "costs.c_state": (d) => {
    check(d.embedding === "hashgram-v1", "embedding");
    const o = embed(text(d.observation, "observation"));
    return { value: cState(texts(d.state_set, "state_set").map((s) => sim(o, embed(s)))) };
  },
  "costs.g": (d) => ({ value: mix(unit(d, "alpha"), unit(d, "c_path"), unit(d, "c_state")) }),
  "costs.h": (d) => ({ value: mix(unit(d, "alpha"), unit(d, "c_action"), unit(d, "c_key")) }),
  "costs.f": (d) => ({ value: unit(d, "g") + unit(d, "h") }),
  "costs.c_action": (d) => {
    const lengths = texts(d.futures, "futures").map(futureLength).filter((n) => n !== null);
    return { lengths, value: cAction(lengths) };
  },
  "costs.c_key": (d) => {
    const key = actionKey(text(d.action, "action"));
    check(Array.isArray(d.d_prog), "d_prog: a list");
    const dProg = d.d_prog.map((tau) => texts(tau, "d_prog[]").map(actionKey));
    check(dProg.every((tau) => tau.includes(key)), "every trajectory contains the action");
    return { value: cKey(key, dProg) };
  },
  "costs.score": score,
  "embedding.hashgram-v1": (d) => ({ vectors: texts(d.texts, "texts").map(embed) }),
}[process.argv[2]];
if (!run) { console.error(`unknown suite ${process.argv[2]}`); process.exit(2); }
const FIELDS = {                                  // every suite refuses a field it does not define (spec-notes V7)
  "costs.norm": ["x"], "costs.softmax_weights": ["similarities", "temperature"],
  "costs.c_path": ["embedding", "goal", "history", "relevant", "temperature"],
  "costs.c_state": ["embedding", "observation", "state_set"], "costs.g": ["alpha", "c_path", "c_state"],
  "costs.h": ["alpha", "c_action", "c_key"], "costs.f": ["g", "h"], "costs.c_action": ["futures"],
  "costs.c_key": ["action", "d_prog"], "embedding.hashgram-v1": ["texts"],
  "costs.score": ["action", "config", "embedding", "expert", "future_lengths", "history", "observation",
                  "start_observation", "subtask"],
}[process.argv[2]];
// Counts must be written as integers: 0.0, -0.0 and 1e2 are numbers, not counts (porting.md "Numbers and JSON").
// JSON.parse reads every number as a double, so the reviver notes, per holder, the keys whose number text has
// a fraction or an exponent; it sees the text where JSON.parse passes it (node >= 21, or node 20 with
// --harmony-json-parse-with-source), else such a count is taken by its value.
const writtenAsFloat = new WeakMap();
const isCount = (holder, key) => Number.isInteger(holder[key]) && !writtenAsFloat.get(holder)?.has(String(key));
function reviver(key, value, context) {         // also: a lone surrogate escape is no text
  for (const s of [key, value]) check(typeof s !== "string" || s.isWellFormed(), "a string holds a lone surrogate");
  if (typeof value === "number" && /[.eE]/.test(context?.source ?? "")) {
    if (!writtenAsFloat.has(this)) writtenAsFloat.set(this, new Set());
    writtenAsFloat.get(this).add(key);
  }
  return value;
}
function parse(line) {                            // not JSON, or nested deeper than the stack: outside the domain
  try {
    return JSON.parse(line, reviver);
  } catch (e) {
    if (e instanceof SyntaxError || e instanceof RangeError) throw new DomainError(`not valid JSON: ${e.message}`);
    throw e;
  }
}
for await (const line of createInterface({ input: process.stdin })) {
  if (!line.trim()) continue;
  try {
    const data = parse(line);
    check(data !== null && typeof data === "object" && !Array.isArray(data), "input: an object");
    for (const k of Object.keys(data)) check(FIELDS.includes(k), `unexpected field ${k}`);
    console.log(JSON.stringify(run(data)));
  } catch (e) {
    if (!(e instanceof DomainError)) throw e;
    console.log(JSON.stringify({ error: e.message }));
  }
}
