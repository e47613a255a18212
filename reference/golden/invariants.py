"""The papers' invariants as properties of a port's own answers, independent of agreement with the reference.

Each `Invariant` reads one input and the port's answer to it and says what is violated (None when it holds),
without computing the answer itself: it checks what the paper promises of any answer (a trie, insertions to
the right, a depth-first walk, costs in [0, 1], pops in f order), so a port is caught even where the
reference and the port were never compared, and a port that agrees only by luck on the sampled inputs is not
trusted. `lhref golden conform` checks them on every answer that is a result (not ``{"error": ...}``) to an
input in the suite's domain. docs/porting.md ("Invariants") lists them with their quotes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from reference.task_tree import Node, TaskTreeError, subtask_type
from reference.tree_json import preorder, tree_from_json

SLACK = 1e-9  # the float suites' tolerance: a sum of weights may miss 1 by rounding


@dataclass(frozen=True)
class Invariant:
    name: str
    suites: tuple[str, ...]
    ref: str  # where in the papers
    quote: str  # the paper's sentence the property states
    check: Callable[[str, dict, dict], str | None]  # (suite, input, answer) -> what is violated, or None


class Unreadable(Exception):
    """The answer lacks what the invariant reads: that is a violation too."""


def violations(suite: str, data: dict, answer: dict) -> list[tuple[Invariant, str]]:
    """Every invariant of ``suite`` that ``answer`` (the port's, to ``data``) breaks, with what is wrong."""
    found = []
    for invariant in for_suite(suite):
        try:
            problem = invariant.check(suite, data, answer)
        except (Unreadable, TaskTreeError, KeyError, TypeError, AttributeError, ValueError, IndexError,
                RecursionError) as exc:
            problem = f"the answer cannot be read for this property ({type(exc).__name__}: {exc})"
        if problem is not None:
            found.append((invariant, problem))
    return found


def for_suite(suite: str) -> list[Invariant]:
    return [invariant for invariant in INVARIANTS if suite in invariant.suites]


# --------------------------------------------------------------------------- reading answers


def _tree(answer: dict, key: str = "tree") -> Node:
    if not isinstance(answer, dict) or key not in answer:
        raise Unreadable(f"no {key!r} in the answer")
    return tree_from_json(answer[key], f"answer.{key}")


def _children(node: Node) -> list[Node]:
    return list(node.children())


def _path(node: Node) -> list[str]:
    """The subtasks from the root's child down to ``node``."""
    texts = []
    while node.parent is not None:
        texts.append(node.subtask)
        node = node.parent
    return texts[::-1]


def _number(answer: dict, key: str) -> float:
    value = answer[key]
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise Unreadable(f"{key!r} is not a finite number")
    return value


# --------------------------------------------------------------------------- Alg. 1: construct and the trunk


def _plan_paths(plans: list[list[str]]) -> dict[tuple[str, ...], tuple[int, int]]:
    """Each prefix of a plan -> (index of the first plan through it, how many plans pass through it)."""
    found: dict[tuple[str, ...], tuple[int, int]] = {}
    for index, plan in enumerate(plans):
        for end in range(1, len(plan) + 1):
            first, count = found.get(tuple(plan[:end]), (index, 0))
            found[tuple(plan[:end])] = (first, count + 1)
    return found


def trie_of_the_plans(suite: str, data: dict, answer: dict) -> str | None:
    paths = _plan_paths(data["plans"])
    seen = set()
    for node_id, node in preorder(_tree(answer)):
        texts = [c.subtask for c in _children(node)]
        if len(set(texts)) != len(texts):
            return f"node {node_id or 'root'!r} has two children with the same subtask (they were not merged)"
        if node.parent is not None:
            path = tuple(_path(node))
            if path not in paths:
                return f"node {node_id!r} ({node.subtask!r}) lies on no plan's path"
            seen.add(path)
    missing = sorted(set(paths) - seen)
    return f"the plan prefix {list(missing[0])!r} is no root-to-node path" if missing else None


def first_appearance_order(suite: str, data: dict, answer: dict) -> str | None:
    return _children_ordered(data, answer, lambda first, count: first, "in the order the plans first reach them")


def agreement_order(suite: str, data: dict, answer: dict) -> str | None:
    return _children_ordered(data, answer, lambda first, count: (-count, first),
                             "by the number of plans through them, most first, ties in first-appearance order")


def _children_ordered(data: dict, answer: dict, key, how: str) -> str | None:
    paths = _plan_paths(data["plans"])
    for node_id, node in preorder(_tree(answer)):
        keys = [key(*paths.get(tuple(_path(c)), (math.inf, 0))) for c in _children(node)]
        if keys != sorted(keys):
            return f"the children of node {node_id or 'root'!r} are not {how}"
    return None


# --------------------------------------------------------------------------- Alg. 2: expand


def _inserted(before: Node, after: Node) -> tuple[str | None, list[tuple[Node, Node, list[Node]]]]:
    """Match ``after`` onto ``before``: the original children must come back in order (a subsequence by subtask,
    recursively); every other child is inserted. Returns (what was lost, [(target, parent in after, run)])."""
    runs, stack = [], [(before, after)]
    while stack:
        old, new = stack.pop()
        originals, kids = _children(old), _children(new)
        i, previous, run = 0, None, []
        for kid in kids:
            if i < len(originals) and kid.subtask == originals[i].subtask:
                if run:
                    runs.append((previous, new, run))
                stack.append((originals[i], kid))
                previous, run, i = originals[i], [], i + 1
            else:
                run.append(kid)
        if run:
            runs.append((previous, new, run))
        if i < len(originals):
            return f"the original node {originals[i].subtask!r} under {old.subtask!r} is gone or moved", []
    return None, runs


def inserted_right_of_targets(suite: str, data: dict, answer: dict) -> str | None:
    before, after = tree_from_json(data["tree"]), _tree(answer)
    ids = {id(node): node_id for node_id, node in preorder(before)}
    prone = set(data["failure_prone_types"])
    lost, runs = _inserted(before, after)
    if lost:
        return lost
    for target, parent, run in runs:
        if target is None or target.parent is None or subtask_type(target.subtask) not in prone:
            where = "first among its siblings" if target is None else f"right of the non-target {target.subtask!r}"
            return f"{run[0].subtask!r} was inserted {where}"
        offered = [list(plan) for plan in data["alternatives"].get(ids[id(target)], [])]
        for head in run:
            chain, node = [], head
            while node is not None:
                chain.append(node.subtask)
                kids = _children(node)
                if len(kids) > 1:
                    return f"the inserted branch {head.subtask!r} is not a chain"
                node = kids[0] if kids else None
            if chain not in offered:
                return f"the inserted branch {chain!r} is no alternative offered for target {ids[id(target)]!r}"
    return None


def default_path_unchanged(suite: str, data: dict, answer: dict) -> str | None:
    def leftmost(node: Node) -> list[str]:
        texts = []
        while node.first_child is not None:
            node = node.first_child
            texts.append(node.subtask)
        return texts
    was, now = leftmost(tree_from_json(data["tree"])), leftmost(_tree(answer))
    return None if was == now else f"the leftmost path changed from {was!r} to {now!r}"


# --------------------------------------------------------------------------- Alg. 3: execute


def _walk(suite: str, data: dict, answer: dict) -> tuple[Node, list[tuple[str, Node, bool]], str]:
    """The tree walked, the visits as (id, node, outcome), and the status, from either suite's answer."""
    if suite == "tta.episode":
        root = _tree(answer)
        visits = [(v["id"], v["ok"]) for v in answer["visits"]]
    else:
        root = tree_from_json(data["tree"])
        visits = [(v, data["outcomes"].get(v)) for v in answer["visits"]]
    nodes = dict(preorder(root))
    walked = []
    for node_id, ok in visits:
        if not isinstance(node_id, str) or node_id not in nodes or node_id == "":
            raise Unreadable(f"the visit {node_id!r} is no node of the tree")
        if not isinstance(ok, bool):
            raise Unreadable(f"the visit {node_id!r} has no outcome")
        walked.append((node_id, nodes[node_id], ok))
    if answer["status"] not in ("SUCCESS", "FAILURE"):
        raise Unreadable(f"status {answer['status']!r}")
    return root, walked, answer["status"]


def _next_branch(node: Node) -> Node | None:
    while node.parent is not None:
        if node.next_sibling is not None:
            return node.next_sibling
        node = node.parent
    return None


def depth_first(suite: str, data: dict, answer: dict) -> str | None:
    root, walked, status = _walk(suite, data, answer)
    expected = root.first_child
    for node_id, node, ok in walked:
        if node is not expected:
            return f"visit {node_id!r} is not the next node of a depth-first, left-to-right walk"
        expected = node.first_child if ok else _next_branch(node)
        if ok and node.is_leaf:
            expected = None
    return None


def no_rerun(suite: str, data: dict, answer: dict) -> str | None:
    _, walked, _ = _walk(suite, data, answer)
    ran = set()
    for node_id, node, ok in walked:
        if node_id in ran:
            return f"node {node_id!r} ran twice"
        ran.add(node_id)
    return None


def success_iff_a_path_succeeds(suite: str, data: dict, answer: dict) -> str | None:
    root, walked, status = _walk(suite, data, answer)
    outcome = {id(node): ok for _, node, ok in walked}
    if status == "SUCCESS":
        last = walked[-1][1] if walked else None
        if last is None or not last.is_leaf:
            return "SUCCESS, but the last visit is no leaf"
        node = last
        while node.parent is not None:
            if outcome.get(id(node)) is not True:
                return f"SUCCESS, but {node.subtask!r} on the path to the last leaf did not succeed"
            node = node.parent
        return None
    for _, node in preorder(root):  # every root-to-leaf path holds a node that ran and failed (none: D1)
        if node.parent is not None and node.is_leaf:
            step = node
            while step.parent is not None and outcome.get(id(step)) is not False:
                step = step.parent
            if step.parent is None:
                return f"FAILURE, but the path to {node.subtask!r} was never exhausted (no node of it failed)"
    return None


# --------------------------------------------------------------------------- Eq. 1-9 and the A*


COST_TERMS = ("c_path", "c_state", "c_action", "c_key", "g", "h")
VALUE_SUITES = ("costs.norm", "costs.c_path", "costs.c_state", "costs.c_action", "costs.c_key", "costs.g", "costs.h")


def _scored(suite: str, answer: dict) -> list[dict]:
    """The objects carrying the cost terms: the answer, or every candidate of every A* expansion."""
    if suite == "astar.search":
        return [c for e in answer["expansions"] for c in e["candidates"]]
    return [answer]


def costs_in_the_unit_interval(suite: str, data: dict, answer: dict) -> str | None:
    if suite in VALUE_SUITES or suite == "costs.f":
        high = 2 if suite == "costs.f" else 1
        value = _number(answer, "value")
        return None if -SLACK <= value <= high + SLACK else f"value {value!r} is outside [0, {high}]"
    for scored in _scored(suite, answer):
        for term in COST_TERMS:
            value = _number(scored, term)
            if not -SLACK <= value <= 1 + SLACK:
                return f"{term} = {value!r} is outside [0, 1]"
    return None


def f_is_g_plus_h(suite: str, data: dict, answer: dict) -> str | None:
    for scored in _scored(suite, answer):
        f, g, h = (_number(scored, k) for k in ("f", "g", "h"))
        if abs(f - (g + h)) > SLACK:
            return f"f = {f!r} but g + h = {g + h!r}"
    return None


def weights_sum_to_one(suite: str, data: dict, answer: dict) -> str | None:
    weights = answer["weights"]
    if not isinstance(weights, list):
        raise Unreadable("'weights' is not a list")
    given = {"costs.softmax_weights": lambda: data["similarities"], "costs.c_path": lambda: data["relevant"],
             "costs.score": lambda: answer["relevant"]}[suite]()
    if len(weights) != len(given):
        return f"{len(weights)} weights for {len(given)} similarities"
    for i in range(len(weights)):
        w = weights[i]
        if not isinstance(w, (int, float)) or isinstance(w, bool) or not -SLACK <= w <= 1 + SLACK:
            return f"weight {i} = {w!r} is not a probability"
    if weights and abs(math.fsum(weights) - 1) > SLACK:
        return f"the weights sum to {math.fsum(weights)!r}, not 1"
    return None


def pops_in_f_order(suite: str, data: dict, answer: dict) -> str | None:
    """Replay the open list from the answer's expansions; each try must pop an open node of least f."""
    expansions, tries = answer["expansions"], answer["tries"]
    open_list: list[tuple[float, int, tuple]] = []
    counter, next_expansion = 0, 0

    def push(expansion: dict) -> None:
        nonlocal counter
        for candidate in expansion["candidates"]:
            open_list.append((_number(candidate, "f"), counter, (*expansion["history"], candidate["action"])))
            counter += 1

    if expansions:
        if expansions[0]["history"] != []:
            return "the first expansion is not the start node's"
        push(expansions[0])
        next_expansion = 1
    for number, attempt in enumerate(tries, start=1):
        path = (*attempt["history"], attempt["action"])
        entry = next((e for e in open_list if e[2] == path), None)
        if entry is None:
            return f"try {number} ({attempt['action']!r} after {len(attempt['history'])} actions) pops no open node"
        least = min(e[0] for e in open_list)
        if entry[0] > least + SLACK:
            return f"try {number} pops f = {entry[0]!r} while an open node has f = {least!r}"
        open_list.remove(entry)
        if next_expansion < len(expansions) and tuple(expansions[next_expansion]["history"]) == path:
            push(expansions[next_expansion])
            next_expansion += 1
    if next_expansion < len(expansions):
        return f"expansion {next_expansion + 1} expands a node that was never popped"
    return None


# --------------------------------------------------------------------------- the list


_SEARCH = "TTA* Sec. III-B"
INVARIANTS = [
    Invariant("trie", ("task_tree.construct", "task_tree.trunk"), "TTA* Alg. 1; Sec. III-A",
              "We merge nodes that have the same parent and content.", trie_of_the_plans),
    Invariant("first-appearance-order", ("task_tree.construct",), "TTA* Alg. 1 l.7-9",
              "if match is null then new_child <- new Node(subtask); AddChild(current_node, new_child)",
              first_appearance_order),
    Invariant("trunk-by-agreement", ("task_tree.trunk",), "TTA* Sec. III-A",
              "The main trunk of the tree shows the path where most planners agree.", agreement_order),
    Invariant("inserted-right-of-targets", ("task_tree.expand",), "TTA* Alg. 2 l.4-11; Sec. III-A",
              "This inference leads to the creation of new plan branches, which are added as right siblings to "
              "the original node", inserted_right_of_targets),
    Invariant("default-path-kept", ("task_tree.expand",), "TTA* Sec. III-A",
              "In this structure, the leftmost branch is used as the default execution path, and the right "
              "siblings are reserved as alternative branches.", default_path_unchanged),
    Invariant("depth-first", ("task_tree.execute", "tta.episode"), "TTA* Alg. 3; Sec. III-A",
              "the agent traverses the subtask tree in a depth-first, left-to-right order", depth_first),
    Invariant("no-rerun", ("task_tree.execute", "tta.episode"), "TTA* Sec. I",
              "This allows the agent to switch branches after subtask failure while preserving progress on "
              "completed subtasks.", no_rerun),
    Invariant("success-iff-a-path-succeeds", ("task_tree.execute", "tta.episode"), "TTA* Sec. III-A",
              "If a path to a leaf node is successfully completed, the overall task is considered accomplished. "
              "The search terminates unsuccessfully only when all possible paths in the task tree have been "
              "exhausted.", success_iff_a_path_succeeds),
    Invariant("costs-in-unit-interval", (*VALUE_SUITES, "costs.f", "costs.score", "astar.search"),
              "TTA* Eq. 1-9", "The path consistency cost is defined as one minus this score; [...] The mean length "
              "of these sequences is then normalized to the (0, 1) interval", costs_in_the_unit_interval),
    Invariant("softmax-sums-to-one", ("costs.softmax_weights", "costs.c_path", "costs.score"), "TTA* Eq. 4",
              "w_i = Softmax(sim(E(G), E(G_tau_i)) / T)", weights_sum_to_one),
    Invariant("f-is-g-plus-h", ("costs.score", "astar.search"), "TTA* Eq. 1", "f(n) = g(n) + h(n)", f_is_g_plus_h),
    Invariant("pops-in-f-order", ("astar.search",), _SEARCH,
              "The algorithm then expands the candidate with the best evaluation score", pops_in_f_order),
]
