"""The executed task tree as a picture: SVG (TTA* Fig. 2 style), indented ASCII and Graphviz DOT.

The SVG shows subtasks, visit order, outcome and inserted branches.

Layout: leaves take consecutive columns left to right, a parent sits centred over its children,
depth runs downward. Each box shows the node id and subtask; a visited node also shows its
visit number and is green (succeeded) or red (failed); a node Alg. 2 inserted has a dashed
border. A subtree nobody entered may be folded into its root (``fold``), with a count below.
"""

from __future__ import annotations

from collections.abc import Callable

from reference.pictures.svg import Canvas, text_width
from reference.task_tree import Node
from reference.tree_json import child_id, preorder

OK, FAIL, UNVISITED = "#c7e9c0", "#fcbba1", "#f0f0f0"
BOX_H, ROW, GAP, MARGIN, TOP = 40, 70, 14, 20, 60


def subtask_paths(root: Node) -> set[tuple]:
    """Every node's path of subtask texts from the root: the identity used to tell inserted nodes apart."""
    paths, stack = set(), [((), root)]
    while stack:
        path, node = stack.pop()
        paths.add(path)
        stack.extend((path + (child.subtask,), child) for child in node.children())
    return paths


def render_tree_svg(root: Node, title: str, visits: dict[str, tuple[int, bool]],
                    original: set[tuple] | None = None,
                    fold: Callable[[str, Node], bool] | None = None) -> str:
    """SVG text of ``root``; ``visits`` maps node id -> (visit number, ok); ``original`` holds the subtask
    paths of the tree before expansion (nodes outside it are drawn as inserted)."""
    def label(node_id: str, node: Node) -> tuple[str, str]:
        if node.subtask is None:
            return "(root)", ""
        head = f"[{node_id}] {node.subtask}"
        if node_id in visits:
            number, ok = visits[node_id]
            return head, f"visit {number}: {'ok' if ok else 'FAILED'}"
        return head, "not visited"

    # the tree as drawn: (node id, node, depth, path, shown children), in pre-order
    drawn, kids_of = [], {}
    stack = [("", root, 0, ())]
    while stack:
        node_id, node, depth, path = stack.pop()
        folded = fold is not None and node.subtask is not None and not node.is_leaf and fold(node_id, node)
        kids = [] if folded else list(node.children())
        ids = [str(i) if node_id == "" else f"{node_id}.{i}" for i in range(len(kids))]
        kids_of[node_id] = ids
        head, sub = label(node_id, node)
        if folded:
            sub += f" (+{sum(1 for _ in preorder(node)) - 1} below, folded)"
        drawn.append((node_id, node, depth, path, head, sub))
        for i in reversed(range(len(kids))):
            stack.append((ids[i], kids[i], depth + 1, path + (kids[i].subtask,)))
    widths = {d[0]: max(text_width(d[4], 12), text_width(d[5], 11)) + 16 for d in drawn}
    span: dict[str, float] = {}  # width of each drawn subtree: its box or its children side by side
    for node_id, *_ in reversed(drawn):
        children = sum(span[c] for c in kids_of[node_id]) + GAP * (len(kids_of[node_id]) - 1)
        span[node_id] = max(widths[node_id], children)
    left, centre = {"": 0.0}, {}
    for node_id, *_ in drawn:
        centre[node_id] = left[node_id] + span[node_id] / 2
        children = kids_of[node_id]
        x = left[node_id] + (span[node_id] - (sum(span[c] for c in children) + GAP * (len(children) - 1))) / 2
        for c in children:
            left[c] = x
            x += span[c] + GAP
    boxes = {d[0]: (centre[d[0]], d[2], d[4], d[5], d[3], d[0] in visits) for d in drawn}
    edges = [(parent, c) for parent, children in kids_of.items() for c in children]
    column = [span[""]]

    depth_max = max(d for _, d, *_ in boxes.values())
    legend_w = 780
    width = max(column[0], legend_w) + 2 * MARGIN
    height = TOP + (depth_max + 1) * ROW + 50
    canvas = Canvas(width, height, title)
    canvas.text(MARGIN, 24, title, size=15, font_weight="bold")
    for parent, child in edges:
        px, pd = boxes[parent][:2]
        cx, cd = boxes[child][:2]
        canvas.line(MARGIN + px, TOP + pd * ROW + BOX_H, MARGIN + cx, TOP + cd * ROW, stroke="#555")
    for node_id, (x, depth, head, sub, path, visited) in boxes.items():
        w = widths[node_id]
        fill = UNVISITED if not visited else (OK if visits[node_id][1] else FAIL)
        inserted = original is not None and path not in original
        canvas.rect(MARGIN + x - w / 2, TOP + depth * ROW, w, BOX_H, rx=6, fill=fill, stroke="#333",
                    stroke_width=1.5 if visited else 1, stroke_dasharray="5,3" if inserted else None)
        canvas.text(MARGIN + x, TOP + depth * ROW + (16 if sub else 25), head, size=12, anchor="middle")
        if sub:
            canvas.text(MARGIN + x, TOP + depth * ROW + 32, sub, size=11, anchor="middle", fill="#333")
    y = height - 22
    items = [(OK, None, "visited, succeeded"), (FAIL, None, "visited, failed"), (UNVISITED, None, "never entered"),
             ("white", "5,3", "inserted by Alg. 2 (alternative branch)")]
    x = MARGIN
    for fill, dash, text in items:
        canvas.rect(x, y - 11, 22, 14, fill=fill, stroke="#333", stroke_dasharray=dash)
        canvas.text(x + 28, y, text, size=11)
        x += 40 + text_width(text, 11)
    return canvas.render()


# --------------------------------------------------------------------------- text forms


def render_ascii(root: Node, annotate: Callable[[str, Node], str] | None = None,
                 collapse: Callable[[str, Node], bool] | None = None) -> str:
    """The tree as indented ASCII lines; ``annotate(node_id, node)`` adds a prefix to a node's text.

    A node for which ``collapse(node_id, node)`` is true is shown without its subtree, with a count
    of the nodes below it.
    """
    lines = ["(root)"]
    stack: list[tuple[str, Node, str, bool]] = []
    kids = list(root.children())
    for i in reversed(range(len(kids))):
        stack.append((child_id("", i), kids[i], "", i == len(kids) - 1))
    while stack:
        node_id, node, indent, last = stack.pop()
        note = annotate(node_id, node) if annotate else ""
        folded = collapse is not None and not node.is_leaf and collapse(node_id, node)
        below = f"  (+{sum(1 for _ in preorder(node)) - 1} below)" if folded else ""
        lines.append(f"{indent}{'`-- ' if last else '|-- '}{note}{node.subtask}{below}")
        child_indent = indent + ("    " if last else "|   ")
        kids = [] if folded else list(node.children())
        for i in reversed(range(len(kids))):
            stack.append((child_id(node_id, i), kids[i], child_indent, i == len(kids) - 1))
    return "\n".join(lines) + "\n"


def render_dot(root: Node, label: Callable[[str, Node], str] | None = None) -> str:
    """The tree in Graphviz DOT; siblings keep their left-to-right order."""
    def quote(text: str) -> str:
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

    lines = ["digraph task_tree {", "  ordering=out;", "  node [shape=box, fontname=Helvetica];"]
    for node_id, node in preorder(root):
        text = "(root)" if node.subtask is None else node.subtask
        if label:
            text = label(node_id, node)
        lines.append(f"  {quote('n' + node_id)} [label={quote(text)}];")
        if node.parent is not None:
            parent_id = node_id.rpartition(".")[0]
            lines.append(f"  {quote('n' + parent_id)} -> {quote('n' + node_id)};")
    lines.append("}")
    return "\n".join(lines) + "\n"
