"""A TTA* episode as the viewer's steps, read off a `lhref tta --trace` record.

The record holds the plans, the LLM's answers, the expanded tree and each visit's A* search with
its events (`reference.astar.SearchTrace`). From them this module rebuilds the episode in the
paper's order: the proposals (Sec. III-A), Alg. 1 subtask by subtask, the ordering by agreement
(D9), Alg. 2 branch by branch, then Alg. 3 visit by visit with each subtask's A* expansion by
expansion and try by try, the open list at every moment. Alg. 2 is replayed with the reference's
own `expand` on the recorded alternatives, and the result must be the recorded tree: a record
that does not add up is refused (`ViewerError`), never drawn half right.

Nodes are named by their id in the final (expanded) tree throughout, and a node is identified
by its path of subtask texts from the root, which Alg. 1 and Alg. 2 keep unique (siblings carry
distinct subtasks, D4).
"""

from __future__ import annotations

from reference.parsing import parse_alternatives
from reference.task_tree import (Node, TaskTreeError, construct, expand, find_fallback, find_failures, next_branch,
                                 order_by_agreement)
from reference.tree_json import node_ids, nodes_by_id, preorder, tree_from_json, tree_to_json
from reference.tta import TTAConfig, located_subtask_rule

SCORE_TERMS = ("c_path", "c_state", "c_action", "c_key", "g", "h", "f")
COST_EQUATIONS = tuple(f"Eq. {n}" for n in range(1, 10))  # what an expansion's scores are made of


class ViewerError(ValueError):
    """A trace the viewer cannot show: the message names the missing or inconsistent part."""


def subtask_path(node: Node) -> tuple[str, ...]:
    """The subtasks from the root's child down to ``node``: its identity across Alg. 1 and Alg. 2."""
    path = []
    while node.parent is not None:
        path.append(node.subtask)
        node = node.parent
    return tuple(reversed(path))


def _paths(root: Node) -> dict[tuple, str]:
    """Each node's subtask path -> its id."""
    return {subtask_path(node): node_id for node_id, node in preorder(root)}


class EpisodeBuilder:
    """Steps and nodes of the page; a node is born at a step and may be visited at later ones."""

    def __init__(self, root: Node) -> None:
        self.root = root
        self.steps: list[dict] = []
        self.nodes: list[dict] = []
        self.index: dict[str, int] = {}  # node id -> position in self.nodes
        self.by_path = _paths(root)
        for node_id, node in preorder(root):
            parent = node_id.rpartition(".")[0] if "." in node_id else ("" if node_id else None)
            self.index[node_id] = len(self.nodes)
            self.nodes.append({"id": node_id, "subtask": node.subtask, "parent": None if parent is None
                               else self.index[parent], "born": 0, "inserted": False, "target": None,
                               "visits": []})
        self.strings: list[str] = []
        self._string_index: dict[str, int] = {}
        self.reordered = 0  # the step from which siblings stand in their final order

    def text(self, value: str) -> int:
        """A long text (an observation) once in the page's string table; steps refer to it by number."""
        if value not in self._string_index:
            self._string_index[value] = len(self.strings)
            self.strings.append(value)
        return self._string_index[value]

    def node_at(self, path: tuple) -> int:
        if path not in self.by_path:
            raise ViewerError(f"the trace's tree has no node for the subtasks {' -> '.join(path)}")
        return self.index[self.by_path[path]]

    def step(self, phase: str, title: str, text: str = "", refs: tuple = (), lines: tuple = (), **extra) -> int:
        self.steps.append({"phase": phase, "title": title, "text": text, "refs": list(refs),
                           "lines": [list(line) for line in lines], **extra})
        return len(self.steps) - 1


def tta_episode(trace: dict) -> dict:
    """The viewer's document (nodes, steps, visits, strings) of one `lhref tta --trace` record."""
    for key in ("plans", "tree", "targets", "visits", "subtasks", "search", "llm", "goal", "task"):
        if key not in trace:
            raise ViewerError(f"not a TTA* trace: no {key!r} field (write one with lhref tta --trace)")
    try:
        final = tree_from_json(trace["tree"])
    except TaskTreeError as exc:
        raise ViewerError(f"tree: {exc}") from None
    book = EpisodeBuilder(final)
    plans = [list(p) for p in trace["plans"]]
    answers = [book.text(_first_text(c)) for c in trace["llm"] if isinstance(c, dict)
               and isinstance(c.get("request"), dict) and c["request"].get("purpose") == "plan"]
    book.step("Sec. III-A", f"{len(plans)} planners propose subtask sequences", "One plan request per planner "
              "style; each answer parsed into subtasks (lines that do not parse are dropped).",
              refs=("TTA* Sec. III-A",), plans=True, answers=answers)
    _construct_steps(book, plans)
    _expand_steps(book, plans, trace)
    visits = _execute_steps(book, trace)
    status = trace.get("status", "")
    if final.is_leaf:  # G5: no planner proposed a subtask, so there is no tree to execute
        book.step("result", "no subtask in any plan: FAILURE", "With no subtask there is no tree to execute; the "
                  "episode fails with no visits (docs/spec-notes.md G5), not Alg. 3's SUCCESS of an empty tree (D1).",
                  refs=("TTA* Sec. III-A",))
        return _document(book, trace, plans, visits, status)
    book.step("result", f"Alg. 3 returns {status}",
              f"SR {int(bool(trace.get('success')))}, GCR {trace.get('gcr', 0):.2f}, Exec {trace.get('exec', 0):.2f}; "
              f"{len(visits)} visits, {trace.get('llm_calls', len(trace['llm']))} LLM calls.",
              refs=("Alg. 3 l.12" if status == "SUCCESS" else "Alg. 3 l.2",),
              lines=(("alg3", 12 if status == "SUCCESS" else 2),))
    return _document(book, trace, plans, visits, status)


def _document(book: EpisodeBuilder, trace: dict, plans: list, visits: list, status: str) -> dict:
    return {"kind": "tta", "task": trace["task"], "goal": trace["goal"], "plans": plans, "nodes": book.nodes,
            "reordered": book.reordered,
            "steps": book.steps, "visits": visits, "strings": book.strings,
            "summary": {"success": bool(trace.get("success")), "gcr": trace.get("gcr"), "exec": trace.get("exec"),
                        "status": status, "llm_calls": trace.get("llm_calls")}}


def _first_text(call: dict) -> str:
    texts = call.get("response", {}).get("texts")
    if not isinstance(texts, list) or not texts or not isinstance(texts[0], str):
        raise ViewerError("llm: a plan call without an answer")
    return texts[0]


def _construct_steps(book: EpisodeBuilder, plans: list[list[str]]) -> None:
    """Alg. 1 subtask by subtask: the node a plan reaches after its first j subtasks is the path of those j."""
    seen: set[tuple] = {()}
    for number, plan in enumerate(plans, start=1):
        for j, subtask in enumerate(plan):
            path = tuple(plan[:j + 1])
            node = book.node_at(path)
            parent_id = book.nodes[book.node_at(path[:-1])]["id"] or "root"
            if path in seen:
                book.step("Alg. 1", f"plan {number}: {subtask} matches [{book.nodes[node]['id']}]",
                          f"FindMatch finds a child of [{parent_id}] with the same subtask: the nodes merge.",
                          refs=("Alg. 1 l.6", "Alg. 1 l.12"), lines=(("alg1", 6), ("alg1", 12), ("alg1", 21)),
                          node=node)
                continue
            seen.add(path)
            book.nodes[node]["born"] = book.step(
                "Alg. 1", f"plan {number}: new node [{book.nodes[node]['id']}] {subtask}",
                f"No child of [{parent_id}] carries this subtask: a new node is added as its child.",
                refs=("Alg. 1 l.8", "Alg. 1 l.9"), lines=(("alg1", 7), ("alg1", 8), ("alg1", 9), ("alg1", 10)),
                node=node)
    constructed = construct(plans)  # Alg. 1's own sibling order (first appearance), shown until the reordering
    for node_id, node in preorder(constructed):
        if node.parent is not None:
            book.nodes[book.node_at(subtask_path(node))]["built_order"] = int(node_id.rpartition(".")[2])
    book.reordered = book.step(
        "Sec. III-A", "siblings ordered by agreement", "Every node's children are ordered by how many plans pass "
        "through them, most first, so that the leftmost branch, the default execution path, is where most planners "
        "agree (docs/spec-notes.md D9). Until here the tree shows Alg. 1's order (first appearance); node ids are "
        "those of the final tree throughout.", refs=("TTA* Sec. III-A",))


def _recorded_alternatives(trace: dict, config: TTAConfig) -> list[list[list[str]]]:
    answers = [c for c in trace["llm"] if isinstance(c, dict) and c.get("request", {}).get("purpose") == "alternatives"]
    try:
        return [parse_alternatives(c["response"]["texts"][0]).items[: config.alternatives] for c in answers]
    except (KeyError, IndexError, TypeError) as exc:
        raise ViewerError(f"llm: a malformed alternatives call ({exc})") from None


def _expanded(plans: list[list[str]], alternatives: list[list[list[str]]], config: TTAConfig) -> Node:
    """Alg. 2 on the ordered tree with the given alternatives per target (fewer calls than targets: none)."""
    root = order_by_agreement(construct(plans), plans)
    answers = iter(alternatives)
    return expand(root, located_subtask_rule(config.failure_prone), lambda target: next(answers, []))


def _expand_steps(book: EpisodeBuilder, plans: list[list[str]], trace: dict) -> None:
    """Alg. 2 branch by branch, replayed with the recorded alternatives; the result must be the recorded tree."""
    config = TTAConfig()
    recorded = _recorded_alternatives(trace, config)
    ordered = order_by_agreement(construct(plans), plans)
    targets: list[Node] = []
    find_failures(ordered, targets, located_subtask_rule(config.failure_prone))
    if len(recorded) != len(targets):
        raise ViewerError(f"llm: {len(recorded)} alternatives call(s) for {len(targets)} failure-prone node(s)")
    if tree_to_json(_expanded(plans, recorded, config)) != trace["tree"]:
        raise ViewerError("tree: the recorded tree does not follow from the plans and the recorded alternatives")
    target_nodes = [book.node_at(subtask_path(target)) for target in targets]
    names = ", ".join(f"[{book.nodes[n]['id']}] {book.nodes[n]['subtask']}" for n in target_nodes) or "none"
    found = book.step("Alg. 2", f"FindFailures: {len(targets)} failure-prone node(s)", f"Subtasks of a failure-prone "
                      f"type that name a location, in pre-order: {names}.", refs=("Alg. 2 l.3", "Alg. 2 l.18"),
                      lines=(("alg2", 2), ("alg2", 3), ("alg2", 18), ("alg2", 19)), targets=target_nodes)
    for n in target_nodes:
        book.nodes[n]["target"] = found  # a target from the step FindFailures found it on
    known = set(_paths(_expanded(plans, [], config)))
    for t, (target, answer) in enumerate(zip(target_nodes, recorded)):
        book.step("Alg. 2", f"LLM.Generate([{book.nodes[target]['id']}] {book.nodes[target]['subtask']})",
                  f"{len(answer)} alternative plan(s): " + " | ".join(" -> ".join(p) for p in answer),
                  refs=("Alg. 2 l.5",), lines=(("alg2", 5), ("alg2", 6)), node=target)
        for b, plan in enumerate(answer):
            grown = _paths(_expanded(plans, recorded[:t] + [answer[:b + 1]], config))
            born = sorted((book.node_at(p) for p in set(grown) - known), key=lambda n: len(book.nodes[n]["id"]))
            known |= set(grown)
            if not born:
                book.step("Alg. 2", "branch skipped", f"The branch {' -> '.join(plan) or '(empty)'} starts with a "
                          "subtask a sibling already carries (docs/spec-notes.md D4).", refs=("Alg. 2 l.7",),
                          lines=(("alg2", 7),), node=target)
                continue
            head = born[0]  # the chain's first node: the shortest id
            step = book.step("Alg. 2", f"new branch [{book.nodes[head]['id']}] {book.nodes[head]['subtask']}",
                             f"ConstructBranch makes the plan a chain of {len(born)} node(s); InsertSibling puts it "
                             "right of the target, or of the branch inserted for it before.",
                             refs=("Alg. 2 l.8", "Alg. 2 l.9"),
                             lines=(("alg2", 8), ("alg2", 9), ("alg2", 10)), node=head)
            for n in born:
                book.nodes[n]["born"], book.nodes[n]["inserted"] = step, True


def _execute_steps(book: EpisodeBuilder, trace: dict) -> list[dict]:
    """Alg. 3 visit by visit; inside each visit the subtask's A* event by event."""
    visits_out = []
    runs = trace["subtasks"]
    if not (len(runs) == len(trace["search"]) == len(trace["visits"])):
        raise ViewerError("search: one entry per visit expected")
    for v, (run, search) in enumerate(zip(runs, trace["search"])):
        if run["id"] not in book.index or search.get("id") != run["id"]:
            raise ViewerError(f"subtasks[{v}]: node {run['id']!r} is not in the tree")
        node = book.index[run["id"]]
        visit = {"node": node, "subtask": run["subtask"], "ok": run["ok"], "reason": run["reason"],
                 "actions": run["actions"], "tried": run["tried"], "valid": run["valid"], "candidates": []}
        visits_out.append(visit)
        label = f"visit {v + 1}: [{run['id']}] {run['subtask']}"
        first = next((e["observation"] for e in search.get("events", ()) if "observation" in e), None)
        start = book.step("Alg. 3", label, "Execute(node) runs the subtask's A* from the current world state.",
                          refs=("Alg. 3 l.4", "TTA* Sec. III-B"), lines=(("alg3", 4),), node=node, visit=v,
                          search={"start": True}, observation=None if first is None else book.text(first))
        _search_steps(book, visit, v, search, label)
        end = book.step("Alg. 3", *_outcome(book, run, v), node=node, visit=v, search={"end": True},
                        **_backtrack(book, run, v, runs))
        book.nodes[node]["visits"].append([start, end, v + 1, run["ok"]])
    return visits_out


def _search_steps(book: EpisodeBuilder, visit: dict, v: int, search: dict, label: str) -> None:
    """One step per A* event; the open list is rebuilt from the pushes and pops (`astar.SearchTrace.events`)."""
    if "events" not in search:
        raise ViewerError(f"search[{v}]: no A* events (the trace predates them; run lhref tta --trace again)")
    candidates, observations, open_set = visit["candidates"], {}, set()
    expansions, tries = search["expansions"], search["tries"]
    for event in search["events"]:
        if "expand" in event:
            expansion = expansions[event["expand"]]
            seen = book.text(event["observation"])
            observations[tuple(expansion["history"])] = seen
            new = []
            for c in expansion["candidates"]:
                new.append(len(candidates))
                candidates.append({"action": c["action"], "history": expansion["history"],
                                   "futures": c.get("future_lengths"), **{k: c.get(k) for k in SCORE_TERMS}})
            open_set.update(new)
            where = " -> ".join(expansion["history"]) or "the subtask's start"
            book.step("A*", f"{label}: expansion {event['expand'] + 1}",
                      f"After {where}, the LLM proposes {len(new)} distinct candidate action(s); each is scored "
                      "f = g + h against D_expert and pushed on the open list.",
                      refs=("TTA* Sec. III-B",) + COST_EQUATIONS, node=visit["node"], visit=v,
                      observation=seen, search={"open": _ordered(open_set, candidates), "new": new})
            continue
        tried, popped = tries[event["try"]], event["popped"]
        if not 0 <= popped < len(candidates) or candidates[popped]["action"] != tried["action"]:
            raise ViewerError(f"search[{v}]: try {event['try']} pops candidate {popped}, which is not its action")
        open_set.discard(popped)
        last = event["try"] == len(tries) - 1
        if not tried["valid"]:
            outcome = f"not executable ({tried['reason']}): pruned, counted against Exec."
        elif last and visit["ok"]:
            outcome = "executable, and the subtask's termination condition holds: the path is committed."
        else:
            outcome = "executable; its node may be expanded next."
        candidates[popped]["valid"] = tried["valid"]
        book.step("A*", f"{label}: try {event['try'] + 1}: {tried['action']}",
                  f"The open list's lowest f ({tried['f']:.4f}) is popped and tried on its parent's state: {outcome}",
                  refs=("TTA* Sec. III-B", "Eq. 1"), node=visit["node"], visit=v,
                  observation=observations.get(tuple(tried["history"])),
                  search={"open": _ordered(open_set, candidates), "new": [], "popped": popped,
                          "committed": last and visit["ok"]})


def _ordered(open_set: set[int], candidates: list[dict]) -> list[int]:
    """The open list as the search orders it: by (f, insertion counter)."""
    return sorted(open_set, key=lambda n: (candidates[n]["f"], n))


def _outcome(book: EpisodeBuilder, run: dict, v: int) -> tuple:
    """The end of a visit: (title, text, refs, lines) by Alg. 3's branch taken."""
    head = f"visit {v + 1}: [{run['id']}] "
    if not run["ok"]:
        return (head + "FAILED", f"The A* stopped ({run['reason']}) after {run['tried']} tried action(s).",
                ("Alg. 3 l.5", "Alg. 3 l.6", "Alg. 3 l.7"), (("alg3", 5), ("alg3", 6), ("alg3", 7)))
    committed = " -> ".join(run["actions"]) or "nothing to do"
    leaf = not any(n["parent"] == book.index[run["id"]] for n in book.nodes)
    if leaf:
        return (head + "succeeded at a leaf", f"Committed: {committed}. A path to a leaf is complete: SUCCESS.",
                ("Alg. 3 l.9",), (("alg3", 9),))
    return (head + "succeeded", f"Committed: {committed}. The world keeps this state (D3); Execute continues with "
            "the first child.", ("Alg. 3 l.11",), (("alg3", 11),))


def _backtrack(book: EpisodeBuilder, run: dict, v: int, runs: list[dict]) -> dict:
    """After a failure: where Alg. 3 goes next (FindFallback, up the tree while null), checked against the trace."""
    if run["ok"]:
        return {}
    failed = nodes_by_id(book.root)[run["id"]]
    target = next_branch(failed)
    following = runs[v + 1]["id"] if v + 1 < len(runs) else None
    target_id = None if target is None else node_ids(book.root)[id(target)]
    if target_id != following:
        raise ViewerError(f"visits: after [{run['id']}] failed the next visit is {following!r}, Alg. 3 says "
                          f"{target_id!r}")
    if target is None:
        return {"note": "No branch is left: Execute(null) returns FAILURE (Alg. 3 l.2)."}
    how = "its right sibling" if find_fallback(failed) is target else \
        "the right sibling of the nearest ancestor with one (the recursion unwinding to l.14, D2)"
    return {"backtrack": book.index[target_id], "note": f"Backtrack to [{target_id}], {how}."}
