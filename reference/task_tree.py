"""TTA* task tree: Algorithms 1-3 of the paper (Sec. III-A), line for line.

    construct(plans)                                    Alg. 1  Task Tree Construct, FindMatch
    order_by_agreement(root, plans)                     Sec. III-A "the main trunk ... where most planners agree"
    expand(root, is_failure_prone, propose_alternatives) Alg. 2  Task Tree Expansion, FindFailures
    execute(root, run_subtask)                           Alg. 3  Recursive Execution with Backtracking
    execute_loop(root, run_subtask)                      Alg. 3  the same visits without recursion (any size)

The tree is a first-child / next-sibling tree, as in the pseudo-code. The module
knows no world and no LLM: Alg. 2's ``IsFailureProne`` and ``LLM.Generate`` and
Alg. 3's ``AStarExecute`` are callables passed in. Comments ``# l.N`` mark the
pseudo-code line a statement implements. Decisions the paper leaves open are
numbered D1-D9 here and explained in docs/spec-notes.md.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from enum import Enum

Plan = Sequence[str]  # one planner's subtask sequence, e.g. ["Navigate(kitchen)", "Acquire(plate, fridge)"]


class TaskTreeError(ValueError):
    """Malformed input to the task-tree algorithms; the message names the offending item."""


class Status(str, Enum):
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"


@dataclass(eq=False)  # identity semantics: two nodes with the same text are different nodes
class Node:
    """A task-tree node (Alg. 1 l.2, l.8). The root's subtask is None (D1)."""

    subtask: str | None
    parent: Node | None = field(default=None, repr=False)
    first_child: Node | None = field(default=None, repr=False)
    next_sibling: Node | None = field(default=None, repr=False)

    @property
    def is_leaf(self) -> bool:
        return self.first_child is None

    def children(self) -> Iterator[Node]:
        child = self.first_child
        while child is not None:
            yield child
            child = child.next_sibling

    def __repr__(self) -> str:
        return f"Node({self.subtask!r})"


def add_child(parent: Node, child: Node) -> None:
    """Alg. 1 l.9 AddChild: append ``child`` as the last child, so child order is order of first appearance."""
    child.parent = parent
    if parent.first_child is None:
        parent.first_child = child
        return
    last = parent.first_child
    while last.next_sibling is not None:
        last = last.next_sibling
    last.next_sibling = child


# --------------------------------------------------------------------------- Alg. 1


def construct(plans: Sequence[Plan]) -> Node:
    """TTA* Alg. 1 l.1-17 CONSTRUCT: merge plan proposals into one task tree.

    Nodes with the same parent and the same subtask text are merged (exact string
    equality, D5: normalising texts is the plan parser's job). An empty plan list
    gives a root that is a leaf (D1).
    """
    validate_plans(plans, "plans")
    root_node = Node(None)  # l.2
    for plan in plans:  # l.3
        current_node = root_node  # l.4
        for subtask in plan:  # l.5
            match = find_match(current_node, subtask)  # l.6
            if match is None:  # l.7
                new_child = Node(subtask)  # l.8
                add_child(current_node, new_child)  # l.9
                current_node = new_child  # l.10
            else:
                current_node = match  # l.12
    return root_node  # l.16


def find_match(parent_node: Node, subtask: str) -> Node | None:
    """TTA* Alg. 1 l.18-27 FINDMATCH: the child of ``parent_node`` whose subtask equals ``subtask``."""
    child_node = parent_node.first_child  # l.19
    while child_node is not None:  # l.20
        if child_node.subtask == subtask:  # l.21
            return child_node  # l.22
        child_node = child_node.next_sibling  # l.24
    return None  # l.26


def order_by_agreement(root_node: Node, plans: Sequence[Plan]) -> Node:
    """TTA* Sec. III-A: make the leftmost branch the path where most planners agree (D9).

    "The main trunk of the tree shows the path where most planners agree" and "the leftmost
    branch is used as the default execution path": after Alg. 1, every node's children are
    ordered by how many of ``plans`` pass through them, most first; equal counts keep Alg. 1's
    order (first appearance). ``plans`` must be the list ``root_node`` was constructed from.
    """
    validate_plans(plans, "plans")
    votes: dict[int, int] = {}  # id(node) -> plans through it; identity only, never on an output path
    for i, plan in enumerate(plans):
        node = root_node
        for subtask in plan:
            node = find_match(node, subtask)
            if node is None:
                raise TaskTreeError(f"plans[{i}]: {subtask!r} is not in the tree; construct it from these plans")
            votes[id(node)] = votes.get(id(node), 0) + 1
    stack = [root_node]
    while stack:
        parent = stack.pop()
        ranked = sorted(parent.children(), key=lambda child: -votes.get(id(child), 0))  # stable: ties keep order
        _relink_children(parent, ranked)
        stack.extend(ranked)
    return root_node


def _relink_children(parent: Node, children: Sequence[Node]) -> None:
    parent.first_child = children[0] if children else None
    for left, right in zip(children, children[1:]):
        left.next_sibling = right
    if children:
        children[-1].next_sibling = None


# --------------------------------------------------------------------------- Alg. 2


def expand(
    root_node: Node,
    is_failure_prone: Callable[[str], bool],
    propose_alternatives: Callable[[Node], Sequence[Plan]],
) -> Node:
    """TTA* Alg. 2 l.1-14 EXPAND: give every failure-prone node alternative branches as right siblings.

    ``is_failure_prone(subtask)`` is the paper's action-type rule and
    ``propose_alternatives(target)`` its ``LLM.Generate(target_node)``: it returns
    alternative plans, each the rest of the task from the target's position on.
    All targets are collected before anything is inserted, so inserted branches
    are never expanded (D4). Each alternative becomes a chain inserted right of
    the previously inserted one. An alternative is skipped when it is empty or its
    first subtask equals that of the target or of a node that is by then one of
    the target's siblings, so siblings keep distinct subtasks (D4).
    """
    validate_tree(root_node)
    failure_nodes: list[Node] = []  # l.2
    find_failures(root_node, failure_nodes, is_failure_prone)  # l.3
    for target_node in failure_nodes:  # l.4
        alt_plan_list = propose_alternatives(target_node)  # l.5
        validate_plans(alt_plan_list, f"alternatives for {target_node.subtask!r}")
        current_node = target_node  # l.6
        for plan in alt_plan_list:  # l.7
            if not plan or _sibling_subtask_taken(target_node, plan[0]):
                continue  # D4: a duplicate branch would break FindMatch's distinct-siblings invariant
            new_node = construct_branch(plan)  # l.8
            insert_sibling(current_node, new_node)  # l.9
            current_node = new_node  # l.10
    return root_node  # l.13


def find_failures(node: Node | None, found: list[Node], is_failure_prone: Callable[[str], bool]) -> None:
    """TTA* Alg. 2 l.15-23 FINDFAILURES: append failure-prone nodes in pre-order.

    Written with an explicit stack rather than the paper's two recursive calls
    (l.21 first_child, l.22 next_sibling) so long sibling chains cannot exhaust
    Python's recursion limit; the visiting order is the same.
    """
    stack = [node]
    while stack:
        node = stack.pop()
        if node is None:  # l.16
            continue
        if node.subtask is not None and is_failure_prone(node.subtask):  # l.18 (the root has no subtask)
            found.append(node)  # l.19
        stack.append(node.next_sibling)  # l.22, pushed first so that l.21 runs first
        stack.append(node.first_child)  # l.21


def construct_branch(plan: Plan) -> Node:
    """TTA* Alg. 2 l.8 ConstructBranch: the plan as a chain, each subtask the first child of the previous.

    Returns the chain's head; an empty plan has no branch (callers skip it).
    """
    if not plan:
        raise TaskTreeError("construct_branch: the plan is empty")
    head = Node(plan[0])
    tail = head
    for subtask in plan[1:]:
        child = Node(subtask)
        add_child(tail, child)
        tail = child
    return head


def insert_sibling(node: Node, new_node: Node) -> None:
    """TTA* Alg. 2 l.9 InsertSibling: make ``new_node`` the immediate right sibling of ``node``."""
    new_node.parent = node.parent
    new_node.next_sibling = node.next_sibling
    node.next_sibling = new_node


def _sibling_subtask_taken(target: Node, subtask: str) -> bool:
    parent = target.parent
    assert parent is not None, "the root is never a target"
    return any(sibling.subtask == subtask for sibling in parent.children())


def subtask_type(subtask: str) -> str:
    """The action type of a subtask: the text before its first '(', stripped of spaces and tabs (D5, L1).

    ``subtask_type("Acquire(plate, fridge)") == "Acquire"``; a text without '(' is its own type. White space is
    ASCII " " and "\t" as everywhere in the grammar: a no-break space is part of the type.
    """
    return subtask.split("(", 1)[0].strip(" \t")


def leftmost_path(node: Node) -> list[str]:
    """The subtasks below ``node`` along first children: the default continuation of its branch."""
    path = []
    child = node.first_child
    while child is not None:
        path.append(child.subtask)
        child = child.first_child
    return path


def failure_prone_types(types: Sequence[str]) -> Callable[[str], bool]:
    """The paper's 'predefined action-type rules' (Sec. III-A) as an ``is_failure_prone`` callable."""
    wanted = frozenset(types)
    return lambda subtask: subtask_type(subtask) in wanted


# --------------------------------------------------------------------------- Alg. 3


@dataclass
class ExecutionResult:
    """What Alg. 3 returns (``status``) plus the trace: the nodes whose subtask ran, in order, and their outcomes."""

    status: Status
    visits: list[Node]
    outcomes: list[bool]


def execute(root_node: Node, run_subtask: Callable[[Node], bool]) -> ExecutionResult:
    """TTA* Alg. 3 l.1-16 EXECUTE, recursive as written, with l.14 read as FindFallback(node) (D2).

    ``run_subtask(node)`` is the paper's ``AStarExecute(node)``: it runs the
    node's subtask in the world and returns True on success. The root carries no
    subtask and is never run: execution starts at its first child, and a root
    without children is l.2's ``Execute(null)``: FAILURE with no visits (D1). The world is never rolled
    back: subtasks done before a backtrack stay done (D3).

    FindFallback is the next branch to the right (`find_fallback`). The climb to
    "the nearest ancestor with an unexplored branch" is the recursion unwinding:
    a failed subtree returns FAILURE to its parent's l.11, whose l.14 then tries
    the parent's own next branch. The paper's l.14 reads
    ``FindFallback(node.first_child)``; taken literally it stops after a subtree
    fails instead of trying the node's right siblings (the counterexample of D2).

    The recursion is as deep as the number of visits, so Python's recursion
    limit caps it near 1,000 visits; `execute_loop` visits the same nodes on a
    tree of any size (property tests check they agree), and the agent uses it.
    """
    validate_tree(root_node)
    visits: list[Node] = []
    outcomes: list[bool] = []

    def execute_node(node: Node | None) -> Status:
        if node is None:  # l.2
            return Status.FAILURE
        succeeded = _run(run_subtask, node, visits, outcomes)  # l.4 status <- AStarExecute(node)
        if not succeeded:  # l.5
            fallback = find_fallback(node)  # l.6
            return execute_node(fallback)  # l.7
        if node.is_leaf:  # l.9
            return Status.SUCCESS
        if execute_node(node.first_child) is Status.SUCCESS:  # l.11
            return Status.SUCCESS  # l.12
        fallback = find_fallback(node)  # l.14 (the paper: FindFallback(node.first_child); D2)
        return execute_node(fallback)  # l.15

    status = execute_node(root_node.first_child)  # D1: the root itself is not run; no child is l.2's FAILURE
    return ExecutionResult(status, visits, outcomes)


def find_fallback(node: Node) -> Node | None:
    """TTA* Alg. 3 l.6, l.14 FindFallback: "the next branch" (Sec. III-A), the node's right sibling.

    Execution goes left to right, so a right sibling is always unexplored; None
    when the node is its parent's last child (D2).
    """
    return node.next_sibling


def next_branch(node: Node) -> Node | None:
    """Where Alg. 3 goes after ``node`` fails, with the recursion's unwinding made explicit (D2).

    ``find_fallback(node)``; when that is null, Execute returns FAILURE to the
    parent's l.11 and l.14 takes ``find_fallback(parent)``; and so on up to the
    root's children. None when no branch is left: the task has failed.
    """
    while node.parent is not None:
        fallback = find_fallback(node)
        if fallback is not None:
            return fallback
        node = node.parent
    return None


def execute_loop(root_node: Node, run_subtask: Callable[[Node], bool]) -> ExecutionResult:
    """TTA* Alg. 3 l.1-16 in iterative form (D2): the same visits as `execute`, on a tree of any size.

    Each pass of the loop is one call of EXECUTE(node): start at the root's first
    child; after a success descend to the first child (l.11; a success at a leaf
    ends with SUCCESS, l.9, which l.12 passes up unchanged); after a failure go
    to ``next_branch``, which is l.6's FindFallback(node) followed, while it is
    null, by l.14's FindFallback of each ancestor whose subtree failed; no
    branch left is l.2's ``Execute(null)``: FAILURE.
    """
    validate_tree(root_node)
    visits: list[Node] = []
    outcomes: list[bool] = []
    node = root_node.first_child  # D1: the root itself is not run; with no child the loop ends at once: FAILURE
    while node is not None:  # l.2 (the loop's end): Execute(null) returns FAILURE
        succeeded = _run(run_subtask, node, visits, outcomes)  # l.4 status <- AStarExecute(node)
        if not succeeded:  # l.5
            node = next_branch(node)  # l.6-7 Execute(FindFallback(node)); when null, l.14-15 up the tree (D2)
            continue
        if node.is_leaf:  # l.9
            return ExecutionResult(Status.SUCCESS, visits, outcomes)  # l.9, then l.12 in every caller
        node = node.first_child  # l.11 Execute(node.first_child)
    return ExecutionResult(Status.FAILURE, visits, outcomes)  # l.2


def _run(run_subtask: Callable[[Node], bool], node: Node, visits: list[Node], outcomes: list[bool]) -> bool:
    """Run one node's subtask and record the visit."""
    outcome = run_subtask(node)
    if not isinstance(outcome, bool):
        raise TaskTreeError(f"run_subtask({node.subtask!r}) returned {outcome!r}, expected True or False")
    visits.append(node)
    outcomes.append(outcome)
    return outcome


# --------------------------------------------------------------------------- validation


def validate_plans(plans: object, where: str) -> None:
    """Raise TaskTreeError unless ``plans`` is a list of lists of non-empty strings."""
    if isinstance(plans, (str, bytes)) or not isinstance(plans, Sequence):
        raise TaskTreeError(f"{where}: expected a list of plans, got {type(plans).__name__}")
    for i, plan in enumerate(plans):
        if isinstance(plan, (str, bytes)) or not isinstance(plan, Sequence):
            raise TaskTreeError(f"{where}[{i}]: expected a list of subtasks, got {plan!r}")
        for j, subtask in enumerate(plan):
            if not isinstance(subtask, str) or not subtask.strip(" \t"):  # blank: spaces and tabs only (L1)
                raise TaskTreeError(f"{where}[{i}][{j}]: a subtask must be a non-empty string, got {subtask!r}")


def validate_tree(root: Node) -> None:
    """Raise TaskTreeError unless ``root`` is a well-formed task tree.

    The root has no subtask and no parent or siblings; every other node has a
    non-empty string subtask and its parent pointer names the node whose child
    list holds it; no node is reached twice (no cycles, no sharing).
    """
    if not isinstance(root, Node):
        raise TaskTreeError(f"expected a Node as the root, got {type(root).__name__}")
    if root.subtask is not None:
        raise TaskTreeError(f"the root must carry no subtask, got {root.subtask!r}")
    if root.parent is not None or root.next_sibling is not None:
        raise TaskTreeError("the root must have no parent and no sibling")
    seen: set[int] = {id(root)}
    stack = [root]
    while stack:
        parent = stack.pop()
        child = parent.first_child
        while child is not None:
            if id(child) in seen:
                raise TaskTreeError(f"node {child.subtask!r} is reached twice: not a tree")
            seen.add(id(child))
            if child.parent is not parent:
                raise TaskTreeError(f"node {child.subtask!r} has a wrong parent pointer")
            if not isinstance(child.subtask, str) or not child.subtask.strip(" \t"):
                raise TaskTreeError(f"a non-root node must carry a non-empty subtask, got {child.subtask!r}")
            stack.append(child)
            child = child.next_sibling
