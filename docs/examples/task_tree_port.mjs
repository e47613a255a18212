// A complete port of TTA* Algorithms 1-3 and the trunk by agreement (the task_tree.* golden suites) in plain JavaScript.
// Usage: node task_tree_port.mjs SUITE < inputs.jsonl > outputs.jsonl   (one input object per line)
// It is the worked example of docs/porting.md: no dependencies, checked against fixtures/golden/.
import { createInterface } from "node:readline";

const node = (subtask) => ({ subtask, children: [] });
class DomainError extends Error {}                 // an input outside the suite's domain: {"error": message}
const check = (ok, message) => { if (!ok) throw new DomainError(message); };
const checkPlans = (plans) => {
  check(Array.isArray(plans) && plans.every(Array.isArray), "plans: expected a list of lists");
  for (const plan of plans) for (const s of plan) check(typeof s === "string" && strip(s) !== "", "a subtask must be a non-empty string");
};
const strip = (t) => t.replace(/^[ \t]+|[ \t]+$/g, "");   // white space is " " and "\t" only (JS trim() is Unicode's)
const type = (subtask) => strip(subtask.split("(")[0]);
const isObject = (x) => x !== null && typeof x === "object" && !Array.isArray(x);
const fields = (data, names) => {              // exactly these fields, as the reference requires
  check(isObject(data), "input: expected an object");
  for (const name of names) check(name in data, `missing field ${name}`);
  for (const name of Object.keys(data)) check(names.includes(name), `unexpected field ${name}`);
};
const text = (key, value) => {                 // JSON.parse reviver: a lone surrogate escape is no text
  for (const s of [key, value]) check(typeof s !== "string" || s.isWellFormed(), "a string holds a lone surrogate");
  return value;
};

function construct(plans) {                       // Alg. 1
  checkPlans(plans);
  const root = node(null);
  for (const plan of plans) {
    let current = root;
    for (const subtask of plan) {
      let match = current.children.find((c) => c.subtask === subtask);   // FindMatch
      if (!match) { match = node(subtask); current.children.push(match); }
      current = match;
    }
  }
  return root;
}

function trunk(plans) {                           // D9: siblings by plans through them, ties in order
  const root = construct(plans), votes = new Map();
  for (const plan of plans) {
    let current = root;
    for (const subtask of plan) {
      current = current.children.find((c) => c.subtask === subtask);
      votes.set(current, (votes.get(current) ?? 0) + 1);
    }
  }
  const order = (n) => { n.children.sort((a, b) => votes.get(b) - votes.get(a)); n.children.forEach(order); };
  order(root);                                    // Array.prototype.sort is stable
  return root;
}

function withIds(tree, id = "", parent = null, out = []) {   // pre-order, ids on the input tree
  check(isObject(tree) && Array.isArray(tree.children) && "subtask" in tree && Object.keys(tree).length === 2,
        `tree ${id}: expected {"subtask", "children": [...]}`);
  check(parent !== null || tree.subtask === null, "the root must carry no subtask");
  check(parent === null || (typeof tree.subtask === "string" && strip(tree.subtask) !== ""), "a subtask must be a non-empty string");
  const copy = { subtask: tree.subtask, children: [], id, parent };
  out.push(copy);
  tree.children.forEach((c, i) => copy.children.push(withIds(c, id === "" ? `${i}` : `${id}.${i}`, copy, out)[0]));
  return [copy, out];
}
const plain = (n) => ({ subtask: n.subtask, children: n.children.map(plain) });

function expand(data) {                           // Alg. 2
  fields(data, ["tree", "failure_prone_types", "alternatives"]);
  const { tree, failure_prone_types, alternatives } = data;
  const [root, nodes] = withIds(tree);
  check(Array.isArray(failure_prone_types) && failure_prone_types.every((t) => typeof t === "string"),
        "failure_prone_types: expected a list of strings");
  check(isObject(alternatives), "alternatives: expected an object keyed by target id");
  const targets = nodes.filter((n) => n.subtask !== null && failure_prone_types.includes(type(n.subtask)));
  for (const id of Object.keys(alternatives)) check(targets.some((t) => t.id === id), `alternatives for non-target ${id}`);
  for (const target of targets) {
    const siblings = target.parent.children;
    let at = siblings.indexOf(target);
    const offered = alternatives[target.id] ?? [];
    checkPlans(offered);
    for (const plan of offered) {
      if (plan.length === 0 || siblings.some((s) => s.subtask === plan[0])) continue;  // skipped duplicate
      const head = node(plan[0]);                                                     // ConstructBranch
      plan.slice(1).reduce((tail, s) => { const n = node(s); tail.children.push(n); return n; }, head);
      head.parent = target.parent;
      siblings.splice(++at, 0, head);                                                 // InsertSibling
    }
  }
  return { targets: targets.map((t) => t.id), tree: plain(root) };
}

function execute(data) {                          // Alg. 3 in loop form (spec-notes D2)
  fields(data, ["tree", "outcomes"]);
  const { tree, outcomes } = data;
  const [root, nodes] = withIds(tree);
  check(isObject(outcomes), "outcomes: expected an object keyed by node id");
  for (const [id, ok] of Object.entries(outcomes)) {
    check(id !== "" && nodes.some((n) => n.id === id), `outcomes[${id}]: no such node in the tree`);
    check(typeof ok === "boolean", `outcomes[${id}]: expected true or false`);
  }
  const visits = [];
  const nextBranch = (n) => {                     // the right sibling, else the parent's, and so on up
    for (; n.parent !== null; n = n.parent) {
      const siblings = n.parent.children, next = siblings[siblings.indexOf(n) + 1];
      if (next) return next;
    }
    return null;
  };
  for (let n = root.children[0] ?? null; n !== null;) {   // no child: FAILURE, Alg. 3 l.2 (spec-notes D1)
    check(n.id in outcomes, `no outcome for visited node ${n.id}`);
    visits.push(n.id);
    if (!outcomes[n.id]) { n = nextBranch(n); continue; }
    if (n.children.length === 0) return { status: "SUCCESS", visits };
    n = n.children[0];
  }
  return { status: "FAILURE", visits };
}

const run = {
  "task_tree.construct": (data) => { fields(data, ["plans"]); return { tree: construct(data.plans) }; },
  "task_tree.trunk": (data) => { fields(data, ["plans"]); return { tree: trunk(data.plans) }; },
  "task_tree.expand": expand,
  "task_tree.execute": execute,
}[process.argv[2]];
if (!run) { console.error(`unknown suite ${process.argv[2]}`); process.exit(2); }
for await (const line of createInterface({ input: process.stdin })) {
  if (!line.trim()) continue;
  try {
    let data;
    try {
      data = JSON.parse(line, text);
    } catch (e) {                                 // not JSON, or nested deeper than the stack: outside the domain
      if (e instanceof SyntaxError || e instanceof RangeError) throw new DomainError(`not valid JSON: ${e.message}`);
      throw e;
    }
    console.log(JSON.stringify(run(data)));
  } catch (e) {
    if (!(e instanceof DomainError)) throw e;
    console.log(JSON.stringify({ error: e.message }));
  }
}
