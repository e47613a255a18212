"""Golden suites task_tree.construct, task_tree.trunk, task_tree.expand, task_tree.execute (TTA* Alg. 1-3).

Each suite is a runner (input -> expected, the contract documented in
fixtures/golden/README.md) and its cases: hand-written edge cases first, then
seeded random ones.
"""

from __future__ import annotations

from reference import fig2
from reference.golden.suites import _random_trees as random_trees
from reference.golden.vectors import Case, Suite, with_domain_errors
from reference.task_tree import (
    TaskTreeError,
    construct,
    execute_loop,
    expand,
    failure_prone_types,
    find_failures,
    leftmost_path,
    order_by_agreement,
)
from reference.tree_json import ids_of, node_at, node_ids, preorder, tree_from_json, tree_to_json

RANDOM_CASES = 15

ALG1 = ("TTA* Alg. 1 l.1-27", "We merge nodes that have the same parent and content.")
TRUNK = ("TTA* Sec. III-A", "The main trunk of the tree shows the path where most planners agree.")
ALG2 = ("TTA* Alg. 2 l.1-23",
        "This inference leads to the creation of new plan branches, which are added as right siblings to the original node")
ALG3 = ("TTA* Alg. 3 l.1-16",
        "If a subtask fails, the algorithm backtracks to the nearest ancestor with an unexplored branch "
        "and continues with the next branch.")


def _require(data: dict, fields: tuple[str, ...]) -> None:
    for name in fields:
        if name not in data:
            raise TaskTreeError(f"missing field {name!r}")
    extra = sorted(set(data) - set(fields))
    if extra:
        raise TaskTreeError(f"unexpected field {extra[0]!r}")


# --------------------------------------------------------------------------- runners


def run_construct(data: dict) -> dict:
    """{"plans": [[str]]} -> {"tree": tree}."""
    _require(data, ("plans",))
    return {"tree": tree_to_json(construct(data["plans"]))}


def run_trunk(data: dict) -> dict:
    """{"plans": [[str]]} -> {"tree": tree}: Alg. 1, then siblings ordered by agreement (D9)."""
    _require(data, ("plans",))
    root = construct(data["plans"])
    return {"tree": tree_to_json(order_by_agreement(root, data["plans"]))}


def run_expand(data: dict) -> dict:
    """{"tree", "failure_prone_types", "alternatives": {target id: [[str]]}} -> {"targets", "tree"}."""
    _require(data, ("tree", "failure_prone_types", "alternatives"))
    root = tree_from_json(data["tree"])
    types, alternatives = data["failure_prone_types"], data["alternatives"]
    if not isinstance(types, list) or not all(isinstance(t, str) for t in types):
        raise TaskTreeError("failure_prone_types: expected a list of strings")
    if not isinstance(alternatives, dict):
        raise TaskTreeError("alternatives: expected an object keyed by target id")
    is_failure_prone = failure_prone_types(types)
    targets: list = []
    find_failures(root, targets, is_failure_prone)
    target_ids = ids_of(targets)  # taken on the input tree, before any insertion
    ids = {id(node): node_id for node, node_id in zip(targets, target_ids)}
    for key in sorted(alternatives):
        if key not in target_ids:
            raise TaskTreeError(f"alternatives[{key!r}]: node {key!r} is not a failure-prone node of the tree")
    expand(root, is_failure_prone, lambda node: alternatives.get(ids[id(node)], []))
    return {"targets": target_ids, "tree": tree_to_json(root)}


def run_execute(data: dict) -> dict:
    """{"tree", "outcomes": {id: bool}} -> {"status", "visits": [id]}."""
    _require(data, ("tree", "outcomes"))
    root = tree_from_json(data["tree"])
    outcomes = data["outcomes"]
    if not isinstance(outcomes, dict):
        raise TaskTreeError("outcomes: expected an object keyed by node id")
    by_node: dict[int, bool] = {}
    for key in sorted(outcomes):
        node = node_at(root, key)
        if node is None or node is root:
            raise TaskTreeError(f"outcomes[{key!r}]: no such node in the tree")
        if not isinstance(outcomes[key], bool):
            raise TaskTreeError(f"outcomes[{key!r}]: expected true or false, got {outcomes[key]!r}")
        by_node[id(node)] = outcomes[key]

    def run_subtask(node) -> bool:
        if id(node) not in by_node:
            raise TaskTreeError(f"outcomes: no outcome for visited node {ids_of([node])[0]!r} ({node.subtask})")
        return by_node[id(node)]

    result = execute_loop(root, run_subtask)  # the same visits as the recursive form, on any size
    return {"status": result.status.value, "visits": ids_of(result.visits)}


# --------------------------------------------------------------------------- cases

def _fig2_expansion_input() -> dict:
    """TTA* Fig. 2 as an expansion case: the LLM's alternatives for every Acquire(plate, fridge)."""
    root = construct(fig2.PLANS)
    targets: list = []
    find_failures(root, targets, failure_prone_types(fig2.FAILURE_PRONE_TYPES))
    ids = node_ids(root)
    alternatives = {ids[id(t)]: fig2.alternatives_for(t.subtask, leftmost_path(t)) for t in targets}
    return {"tree": tree_to_json(root), "failure_prone_types": fig2.FAILURE_PRONE_TYPES,
            "alternatives": alternatives}


def _fig2_outcomes(tree: dict, plate_location: str | None) -> dict[str, bool]:
    """The scripted world of reference.fig2, as an outcome per node id."""
    def outcome(subtask: str) -> bool:
        if subtask.startswith("Acquire(plate,"):
            return subtask == f"Acquire(plate, {plate_location})"
        return fig2.outcome(subtask)
    return {node_id: outcome(node.subtask) for node_id, node in preorder(tree_from_json(tree)) if node_id}


def _t(subtask, *children):
    return {"subtask": subtask, "children": list(children)}


def _chain(*subtasks):
    node = None
    for subtask in reversed(subtasks):
        node = _t(subtask, *([node] if node else []))
    return node


def construct_cases() -> list[Case]:
    hand = [
        ("empty-plan-list", "no plans give a root that is a leaf", []),
        ("one-plan", "one plan gives a chain", [["Navigate(kitchen)", "Acquire(cup, cabinet)", "Place(cup, table)"]]),
        ("identical-plans", "identical plans merge into one chain", [["A(x)", "B(y)"], ["A(x)", "B(y)"], ["A(x)", "B(y)"]]),
        ("divergence-at-first-step", "plans that differ at once give several root children",
         [["Navigate(kitchen)", "Acquire(plate, fridge)"], ["Navigate(bedroom)", "Acquire(plate, nightstand)"]]),
        ("divergence-in-the-middle", "a shared prefix then a split",
         [["A()", "B()", "C()", "D()"], ["A()", "B()", "X()", "D()"]]),
        ("plan-is-prefix", "a plan that is a prefix of another adds no node", [["A()", "B()", "C()"], ["A()", "B()"]]),
        ("empty-plan-among-others", "an empty plan contributes nothing", [["A()"], [], ["A()", "B()"]]),
        ("fig2-plate", "TTA* Fig. 2: three planners on the plate task", fig2.PLANS),
        ("repeated-subtask-in-plan", "a subtask repeated within one plan is a chain, not a merge",
         [["Navigate(kitchen)", "Navigate(kitchen)", "Navigate(kitchen)"]]),
        ("same-subtask-different-parents", "equal texts under different parents stay separate",
         [["A()", "C()"], ["B()", "C()"]]),
        ("first-appearance-order", "children are ordered by first appearance",
         [["A()", "Z()"], ["A()", "M()"], ["A()", "B()"], ["A()", "M()"]]),
        ("texts-compared-exactly", "whitespace and case variants are different subtasks",
         [["Acquire(plate, fridge)"], ["Acquire(plate,fridge)"], ["acquire(plate, fridge)"], ["Acquire(plate, fridge) "]]),
        ("unicode-subtasks", "non-ASCII texts merge by exact equality", [["Navigate(küche)", "Acquire(Teller, Kühlschrank)"], ["Navigate(küche)"]]),
        ("unicode-space-is-a-text", "a subtask of a no-break space or U+3000 is not blank: white space is ASCII",
         [["\u00a0"], ["\u3000", "\u2028"]]),
        ("deep-plan", "a 60-step plan gives a 60-deep chain", [[f"Step({i})" for i in range(60)]]),
        ("wide-root", "twelve one-step plans give twelve root children", [[f"Navigate(room_{i})"] for i in range(12)]),
    ]
    cases = [Case(name, desc, *ALG1, {"plans": plans}) for name, desc, plans in hand]
    for i in range(RANDOM_CASES):
        plans = random_trees.plan_list(f"task_tree.construct/random-{i:03d}")
        cases.append(Case(f"random-{i:03d}", f"seeded random plan list {i:03d}", *ALG1, {"plans": plans}))
    return cases


def trunk_cases() -> list[Case]:
    hand = [
        ("majority-goes-left", "two planners against one: the pair's choice becomes the first child",
         [["A()"], ["B()"], ["B()"]]),
        ("tie-keeps-first-appearance", "equal counts keep the order of first appearance", [["A()"], ["B()"]]),
        ("fig2-plate", "TTA* Fig. 2: the two agreeing planners form the trunk", fig2.PLANS),
        ("deeper-levels-ordered", "children are ordered at every depth",
         [["N()", "X()"], ["N()", "Y()"], ["N()", "Y()"], ["M()"]]),
        ("votes-count-plans-through-a-node", "a node counts every plan through it, not its leaves",
         [["A()", "P()"], ["B()", "Q()"], ["A()", "R()"], ["B()", "S()"], ["B()"]]),
        ("prefix-plan-votes", "a plan that ends at an inner node still votes for its path",
         [["A()", "C()"], ["B()"], ["A()"]]),
        ("empty-plans-vote-for-nothing", "empty plans change no order", [["A()"], [], [], ["B()"], ["B()"]]),
        ("empty-plan-list", "no plans, no tree", []),
        ("three-way-split", "three branches sorted by 3, 2 and 1 votes",
         [["C()"], ["B()"], ["A()"], ["A()"], ["B()"], ["A()"]]),
    ]
    cases = [Case(name, desc, *TRUNK, {"plans": plans}) for name, desc, plans in hand]
    for i in range(RANDOM_CASES):
        plans = random_trees.plan_list(f"task_tree.trunk/random-{i:03d}")
        cases.append(Case(f"random-{i:03d}", f"seeded random plan list {i:03d}", *TRUNK, {"plans": plans}))
    return cases


def expand_cases() -> list[Case]:
    fig2_tree = run_construct({"plans": fig2.PLANS})["tree"]
    chain = _chain("Navigate(kitchen)", "Acquire(cup, cabinet)", "Acquire(milk, fridge)", "Place(cup, table)")
    hand = [
        ("no-failure-prone-nodes", "no target leaves the tree unchanged", fig2_tree, ["Search"], {}),
        ("root-only", "an empty tree has no targets", _t(None), ["Acquire"], {}),
        ("target-without-alternatives", "a target the LLM gives nothing for is unchanged", fig2_tree, ["Acquire"], {}),
        ("alternatives-at-several-depths", "targets at depth 2 and 3 in one chain",
         _t(None, chain), ["Acquire"],
         {"0.0": [["Acquire(cup, dishwasher)", "Acquire(milk, fridge)", "Place(cup, table)"]],
          "0.0.0": [["Acquire(milk, counter)", "Place(cup, table)"], ["Acquire(milk, pantry)"]]}),
        ("duplicate-alternatives", "the second copy of an alternative is skipped", _t(None, chain), ["Acquire"],
         {"0.0": [["Acquire(cup, sink)"], ["Acquire(cup, sink)"], ["Acquire(cup, sink)", "Place(cup, table)"]]}),
        ("alternative-equal-to-target", "an alternative starting with the target's subtask is skipped",
         _t(None, chain), ["Acquire"],
         {"0.0": [["Acquire(cup, cabinet)", "Place(cup, sink)"], ["Acquire(cup, sink)"]]}),
        ("alternative-equal-to-sibling", "an alternative starting like an existing sibling is skipped",
         _t(None, _t("Navigate(kitchen)", _t("Acquire(cup, cabinet)"), _t("Acquire(cup, sink)"))), ["Acquire"],
         {"0.0": [["Acquire(cup, sink)", "Place(cup, table)"], ["Acquire(cup, table)"]]}),
        ("empty-alternative-plan", "an empty alternative plan is skipped", _t(None, chain), ["Acquire"],
         {"0.0": [[], ["Acquire(cup, sink)"]]}),
        ("insertion-order", "alternatives keep the LLM's order, right of the target",
         _t(None, _t("Acquire(cup, cabinet)", _t("Place(cup, table)")), _t("Navigate(bedroom)")), ["Acquire"],
         {"0": [["Acquire(cup, a)"], ["Acquire(cup, b)"], ["Acquire(cup, c)"]]}),
        ("inserted-branches-not-expanded", "failure-prone subtasks inside inserted branches get no alternatives",
         _t(None, _chain("Acquire(cup, cabinet)", "Place(cup, table)")), ["Acquire"],
         {"0": [["Acquire(cup, sink)", "Acquire(saucer, sink)", "Place(cup, table)"]]}),
        ("several-types", "every listed type is failure-prone", _t(None, _chain("Find(cup)", "Acquire(cup, sink)", "Open(fridge)")),
         ["Acquire", "Find"], {"0": [["Find(mug)"]], "0.0": [["Acquire(cup, table)"]]}),
        ("nested-targets", "a target inside another target's subtree keeps its own alternatives",
         _t(None, _t("Acquire(a, x)", _t("Acquire(b, y)", _t("Place(b, z)")))), ["Acquire"],
         {"0": [["Acquire(a, w)", "Place(b, z)"]], "0.0": [["Acquire(b, v)", "Place(b, z)"]]}),
        ("type-is-text-before-paren", "a type matches the text before the first parenthesis, stripped",
         _t(None, _t(" Acquire (cup, sink)"), _t("AcquireAll(cups)"), _t("Acquire")), ["Acquire"],
         {"0": [["Acquire(cup, table)"]], "2": [["Acquire(cup)"]]}),
        ("type-white-space-is-ascii", "only spaces and tabs are stripped from a type: a no-break space stays",
         _t(None, _t("\tAcquire (cup, sink)"), _t("\u00a0Acquire(cup, shelf)"), _t("Acquire\u3000(cup, box)")),
         ["Acquire"], {"0": [["Acquire(cup, table)"]]}),
    ]
    cases = [Case("fig2-plate", "TTA* Fig. 2: the plate may also be in the cabinet or on the table",
                  *ALG2, _fig2_expansion_input())]
    cases += [Case(name, desc, *ALG2, {"tree": tree, "failure_prone_types": types, "alternatives": alts})
              for name, desc, tree, types, alts in hand]
    for i in range(RANDOM_CASES):
        tree, types, alts = random_trees.expansion_input(f"task_tree.expand/random-{i:03d}")
        cases.append(Case(f"random-{i:03d}", f"seeded random expansion {i:03d}", *ALG2,
                          {"tree": tree, "failure_prone_types": types, "alternatives": alts}))
    return cases


def execute_cases() -> list[Case]:
    fig2_expanded = run_expand(_fig2_expansion_input())["tree"]
    two_level = _t(None, _t("A()", _t("B()", _t("C()")), _t("B2()")), _t("A2()", _t("D()")))
    hand = [
        ("root-only", "an empty tree fails with no visits: Alg. 3 l.2, Execute(null) (D1)", _t(None), {}),
        ("single-success", "one subtask that succeeds", _t(None, _t("A()")), {"0": True}),
        ("single-failure", "one subtask that fails", _t(None, _t("A()")), {"0": False}),
        ("chain-all-succeed", "a chain runs top to bottom", _t(None, _chain("A()", "B()", "C()")),
         {"0": True, "0.0": True, "0.0.0": True}),
        ("failure-at-last-leaf", "the last leaf fails with no alternative", _t(None, _chain("A()", "B()", "C()")),
         {"0": True, "0.0": True, "0.0.0": False}),
        ("last-leaf-sibling-rescues", "a failed last leaf falls back to its right sibling",
         _t(None, _t("A()", _t("B()"), _t("B2()"))), {"0": True, "0.0": False, "0.1": True}),
        ("all-failures", "every root child fails; deeper nodes never run",
         _t(None, _t("A()", _t("X()")), _t("B()", _t("Y()")), _t("C()")),
         {"0": False, "0.0": False, "1": False, "1.0": False, "2": False}),
        ("backtrack-across-levels", "a failed leaf goes to its parent's sibling, then to the next root child",
         two_level, {"0": True, "0.0": True, "0.0.0": False, "0.1": False, "1": True, "1.0": True}),
        ("leaf-failure-uncle-rescues", "a failed leaf with no sibling falls back to its parent's sibling",
         two_level, {"0": True, "0.0": True, "0.0.0": False, "0.1": True, "1": True, "1.0": True}),
        ("first-leaf-success-stops", "success at the leftmost leaf leaves alternatives unrun",
         two_level, {"0": True, "0.0": True, "0.0.0": True}),
        ("fig2-plate-on-table", "TTA* Fig. 2: fridge and cabinet fail, the table branch succeeds",
         fig2_expanded, _fig2_outcomes(fig2_expanded, "table")),
        ("fig2-plate-in-cabinet", "TTA* Fig. 2: the fridge fails, the cabinet branch succeeds",
         fig2_expanded, _fig2_outcomes(fig2_expanded, "cabinet")),
        ("fig2-plate-nowhere", "TTA* Fig. 2: the plate is in none of the guessed places, so the task fails",
         fig2_expanded, _fig2_outcomes(fig2_expanded, "garage")),
        ("completed-ancestor-kept", "a failed deep node's sibling runs without rerunning the ancestors",
         _t(None, _t("A()", _t("B()", _t("C()"), _t("C2()", _t("E()"))))),
         {"0": True, "0.0": True, "0.0.0": False, "0.0.1": True, "0.0.1.0": True}),
        ("success-then-subtree-failure", "a node succeeds, its subtree fails, its right sibling runs",
         _t(None, _t("A()", _t("B()")), _t("A2()")), {"0": True, "0.0": False, "1": True}),
        ("d2-counterexample", "a node's subtree fails: its right sibling runs, as Alg. 3's l.14 means (D2)",
         _t(None, _t("A()", _t("a1()")), _t("B()", _t("b1()")), _t("C()")),
         {"0": True, "0.0": False, "1": True, "1.0": False, "2": True}),
        ("many-failing-siblings", "1,200 failing root children, then one that succeeds (no depth limit)",
         _t(None, *[_t(f"Acquire(plate, place_{i})") for i in range(1201)]),
         {**{str(i): False for i in range(1200)}, "1200": True}),
        ("deep-chain", "a 40-deep chain that succeeds", _t(None, _chain(*[f"S({i})" for i in range(40)])),
         {".".join(["0"] * (i + 1)): True for i in range(40)}),
        ("deep-chain-fails-at-bottom", "a 40-deep chain whose leaf fails and backtracks to a root sibling",
         _t(None, _chain(*[f"S({i})" for i in range(40)]), _t("T()")),
         {**{".".join(["0"] * (i + 1)): True for i in range(39)}, ".".join(["0"] * 40): False, "1": True}),
    ]
    cases = [Case(name, desc, *ALG3, {"tree": tree, "outcomes": outcomes}) for name, desc, tree, outcomes in hand]
    for i in range(RANDOM_CASES):
        tree, outcomes = random_trees.execution_input(f"task_tree.execute/random-{i:03d}")
        cases.append(Case(f"random-{i:03d}", f"seeded random execution {i:03d}", *ALG3,
                          {"tree": tree, "outcomes": outcomes}))
    return cases


# --------------------------------------------------------------------------- domain errors, random inputs

OUT_OF_DOMAIN = {
    "task_tree.construct": [("subtask-not-a-string", "a subtask must be a string", {"plans": [["A()", 1]]}),
                            ("blank-subtask", "a subtask must not be blank (spaces and tabs only)",
                             {"plans": [["A()", " \t"]]})],
    "task_tree.trunk": [("plans-not-a-list", "plans are a list of lists", {"plans": "A()"})],
    "task_tree.expand": [("alternatives-for-a-non-target", "alternatives only for targets",
                          {"tree": _t(None, _t("Navigate(kitchen)")), "failure_prone_types": ["Acquire"],
                           "alternatives": {"0": [["Navigate(bedroom)"]]}})],
    "task_tree.execute": [("missing-outcome", "every visited node needs an outcome",
                           {"tree": _t(None, _t("A()", _t("B()"))), "outcomes": {"0": True}}),
                          ("root-with-subtask", "the root carries no subtask",
                           {"tree": _t("A()"), "outcomes": {}})],
}


def _gen_name(rng) -> str:
    return f"gen-{rng.getrandbits(64):016x}"  # the streams of _random_trees are seeded by a name


GENERATORS = {
    "task_tree.construct": lambda rng: {"plans": random_trees.plan_list(_gen_name(rng))},
    "task_tree.trunk": lambda rng: {"plans": random_trees.plan_list(_gen_name(rng))},
    "task_tree.expand": lambda rng: dict(zip(("tree", "failure_prone_types", "alternatives"),
                                             random_trees.expansion_input(_gen_name(rng)))),
    "task_tree.execute": lambda rng: dict(zip(("tree", "outcomes"), random_trees.execution_input(_gen_name(rng)))),
}
RUNS = [("task_tree.construct", run_construct, construct_cases), ("task_tree.trunk", run_trunk, trunk_cases),
        ("task_tree.expand", run_expand, expand_cases), ("task_tree.execute", run_execute, execute_cases)]
SUITES = [Suite(name, run, with_domain_errors(cases, OUT_OF_DOMAIN[name]), (TaskTreeError,),
                generate=GENERATORS[name])
          for name, run, cases in RUNS]
