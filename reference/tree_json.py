"""Task trees as data: the JSON form of the golden vectors and node ids (pictures: `reference.pictures.tree`).

JSON form (fixtures/golden/README.md): a tree is ``{"subtask": null | str, "children": [tree, ...]}``;
the root's subtask is null. A node's id is the dot-joined child indices from the
root, taken on the tree as given: ``""`` is the root, ``"0"`` its first child,
``"0.2.1"`` the second child of the third child of the first child.
"""

from __future__ import annotations

from collections.abc import Iterator

from reference.task_tree import Node, TaskTreeError, add_child, validate_tree


def tree_from_json(data: object, where: str = "tree") -> Node:
    """Build a task tree from its JSON form; TaskTreeError names the offending field."""
    # Iterative, so that a deep chain cannot exhaust the recursion limit; each node's field path is a link to
    # its parent's (rendered only for an error), so that a chain 100,000 deep costs linear time.
    root = Node(None)
    stack: list[tuple[object, tuple, Node | None]] = [(data, (where,), None)]
    while stack:
        obj, trail, parent = stack.pop()
        path = _Path(trail)
        if not isinstance(obj, dict):
            raise TaskTreeError(f"{path}: expected an object with 'subtask' and 'children', got {type(obj).__name__}")
        extra = sorted(set(obj) - {"subtask", "children"})
        if extra:
            raise TaskTreeError(f"{path}: unexpected field {extra[0]!r}")
        if "subtask" not in obj or "children" not in obj:
            missing = "subtask" if "subtask" not in obj else "children"
            raise TaskTreeError(f"{path}: missing field {missing!r}")
        subtask, children = obj["subtask"], obj["children"]
        if parent is None:
            if subtask is not None:
                raise TaskTreeError(f"{path}.subtask: the root must be null, got {subtask!r}")
            node = root
        else:
            if not isinstance(subtask, str) or not subtask.strip(" \t"):  # blank: spaces and tabs only (L1)
                raise TaskTreeError(f"{path}.subtask: expected a non-empty string, got {subtask!r}")
            node = Node(subtask)
            add_child(parent, node)
        if not isinstance(children, list):
            raise TaskTreeError(f"{path}.children: expected a list, got {type(children).__name__}")
        for i in reversed(range(len(children))):  # reversed: the stack pops them in order
            stack.append((children[i], (trail, i), node))
    validate_tree(root)
    return root


class _Path:
    """A field path such as ``tree.children[0].children[2]``, kept as links and written out when formatted."""

    def __init__(self, trail: tuple) -> None:
        self.trail = trail

    def __format__(self, spec: str) -> str:
        indices, trail = [], self.trail
        while len(trail) == 2:
            trail, index = trail
            indices.append(index)
        return trail[0] + "".join(f".children[{i}]" for i in reversed(indices))


def tree_to_json(root: Node) -> dict:
    """The JSON form of a task tree (built iteratively; children in sibling order)."""
    out: dict = {"subtask": root.subtask, "children": []}
    stack = [(root, out)]
    while stack:
        node, obj = stack.pop()
        for child in node.children():
            child_obj = {"subtask": child.subtask, "children": []}
            obj["children"].append(child_obj)
            stack.append((child, child_obj))
    return out


def preorder(root: Node) -> Iterator[tuple[str, Node]]:
    """Every node with its id, in pre-order (the root first, then each child's subtree left to right)."""
    stack: list[tuple[str, Node]] = [("", root)]
    while stack:
        node_id, node = stack.pop()
        yield node_id, node
        kids = list(node.children())
        for i in reversed(range(len(kids))):
            stack.append((child_id(node_id, i), kids[i]))


def child_id(parent_id: str, index: int) -> str:
    """The id of the ``index``-th child of the node ``parent_id``."""
    return str(index) if parent_id == "" else f"{parent_id}.{index}"


def node_ids(root: Node) -> dict[int, str]:
    """Map id(node) -> node id; identity-keyed, so equal texts never collide."""
    return {id(node): node_id for node_id, node in preorder(root)}


def node_at(root: Node, node_id: str) -> Node | None:
    """The node a node id names, or None: ids are ``""`` or dot-joined child indices written in ASCII digits
    without leading zeros (``"0.2.1"``; ``"00"``, ``"0."`` and ``"٠"`` name no node)."""
    if node_id == "":
        return root
    node = root
    for part in node_id.split("."):
        if not (part.isascii() and part.isdigit()) or (len(part) > 1 and part[0] == "0"):
            return None
        index, child = int(part), node.first_child
        while index and child is not None:
            child, index = child.next_sibling, index - 1
        if child is None:
            return None
        node = child
    return node


def ids_of(nodes: list[Node]) -> list[str]:
    """The ids of some nodes of one tree, each computed from its parent's (memoised), not from the whole tree."""
    known: dict[int, str] = {}
    positions: dict[int, dict[int, int]] = {}  # id(parent) -> id(child) -> its index

    def id_of(node: Node) -> str:
        chain = []
        while node.parent is not None and id(node) not in known:
            chain.append(node)
            node = node.parent
        prefix = known.get(id(node), "")
        for item in reversed(chain):
            parent = item.parent
            if id(parent) not in positions:
                positions[id(parent)] = {id(c): i for i, c in enumerate(parent.children())}
            prefix = child_id(prefix, positions[id(parent)][id(item)])
            known[id(item)] = prefix
        return prefix
    return [id_of(n) for n in nodes]


def nodes_by_id(root: Node) -> dict[str, Node]:
    return {node_id: node for node_id, node in preorder(root)}
