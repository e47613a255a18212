// A complete port of TTA* Algorithms 1-3 and the trunk by agreement (the task_tree.* golden suites) in plain JavaScript.
// Usage: node task_tree_port.mjs SUITE < inputs.jsonl > outputs.jsonl   (one input object per line)
// It is the worked example of docs/porting.md: no dependencies, checked against fixtures/golden/.
import { createInterface } from "node:readline";

const node = (subtask) => ({ subtask, children: [] });
class DomainError extends Error {}                 // an input outside the suite's domain: {"error": message}
const check = (ok, message) => { if (!ok) throw new DomainError(message); };
const checkPlans = (plans) => {
  check(Array.isArray(plans) && plans.every(Array.isArray), "plans: expected a list of lists");
  for (const plan of plans) for (const s of plan) check(typeof s === "string" && s.trim() !== "", "a subtask must be a non-empty string");
};
const type = (subtask) => subtask.split("(")[0].trim();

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
  check(parent !== null || tree.subtask === null, "the root must carry no subtask");
  check(parent === null || (typeof tree.subtask === "string" && tree.subtask.trim() !== ""), "a subtask must be a non-empty string");
  const copy = { subtask: tree.subtask, children: [], id, parent };
  out.push(copy);
  tree.children.forEach((c, i) => copy.children.push(withIds(c, id === "" ? `${i}` : `${id}.${i}`, copy, out)[0]));
  return [copy, out];
}
const plain = (n) => ({ subtask: n.subtask, children: n.children.map(plain) });

function expand({ tree, failure_prone_types, alternatives }) {     // Alg. 2
  const [root, nodes] = withIds(tree);
  const targets = nodes.filter((n) => n.subtask !== null && failure_prone_types.includes(type(n.subtask)));
  for (const id of Object.keys(alternatives)) check(targets.some((t) => t.id === id), `alternatives for non-target ${id}`);
  for (const target of targets) {
    const siblings = target.parent.children;
    let at = siblings.indexOf(target);
    for (const plan of alternatives[target.id] ?? []) {
      if (plan.length === 0 || siblings.some((s) => s.subtask === plan[0])) continue;  // skipped duplicate
      const head = node(plan[0]);                                                     // ConstructBranch
      plan.slice(1).reduce((tail, s) => { const n = node(s); tail.children.push(n); return n; }, head);
      head.parent = target.parent;
      siblings.splice(++at, 0, head);                                                 // InsertSibling
    }
  }
  return { targets: targets.map((t) => t.id), tree: plain(root) };
}

function execute({ tree, outcomes }) {            // Alg. 3 in loop form (spec-notes D2)
  const [root] = withIds(tree);
  const visits = [];
  const nextBranch = (n) => {                     // the right sibling, else the parent's, and so on up
    for (; n.parent !== null; n = n.parent) {
      const siblings = n.parent.children, next = siblings[siblings.indexOf(n) + 1];
      if (next) return next;
    }
    return null;
  };
  if (root.children.length === 0) return { status: "SUCCESS", visits };
  for (let n = root.children[0]; n !== null;) {
    check(n.id in outcomes, `no outcome for visited node ${n.id}`);
    visits.push(n.id);
    if (!outcomes[n.id]) { n = nextBranch(n); continue; }
    if (n.children.length === 0) return { status: "SUCCESS", visits };
    n = n.children[0];
  }
  return { status: "FAILURE", visits };
}

const run = {
  "task_tree.construct": ({ plans }) => ({ tree: construct(plans) }),
  "task_tree.trunk": ({ plans }) => ({ tree: trunk(plans) }),
  "task_tree.expand": expand,
  "task_tree.execute": execute,
}[process.argv[2]];
if (!run) { console.error(`unknown suite ${process.argv[2]}`); process.exit(2); }
for await (const line of createInterface({ input: process.stdin })) {
  if (!line.trim()) continue;
  try {
    console.log(JSON.stringify(run(JSON.parse(line))));
  } catch (e) {
    if (!(e instanceof DomainError)) throw e;
    console.log(JSON.stringify({ error: e.message }));
  }
}
