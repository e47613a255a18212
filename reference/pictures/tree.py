"""The executed task tree as a picture: SVG, indented ASCII and Graphviz DOT.

The SVG is laid out depth first, one node a row, like an outline: a node's children sit below it,
indented, in sibling order, so the width grows with the tree's depth, never with its number of
leaves (a hard task's tree stays a page wide). The children of a branching node step right by a
full indent; an only child (the next subtask of a chain) by a small step, so long chains stay
narrow and a branch stands out. Each box shows the subtask and, for a visited node, its visit
number and outcome, green (succeeded) or red (failed); a node Alg. 2 inserted has a dashed border;
the node id and the whole label are the box's hover text (``<title>``). A subtree nobody entered may
be folded into its root (``fold``), with a count below.
"""

from __future__ import annotations

from collections.abc import Callable

from reference.pictures.svg import Canvas, text_width
from reference.task_tree import Node
from reference.tree_json import child_id, preorder

OK, FAIL, UNVISITED = "#c7e9c0", "#fcbba1", "#f0f0f0"
BOX_H, ROW, INDENT, STEP, MARGIN, TOP = 24, 32, 28, 10, 20, 56  # INDENT: a branch, STEP: a chain
MAX_LABEL = 60  # characters of a subtask shown in its box; the whole text is in the hover title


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
    rows = _rows(root, fold)  # (node id, node, column, parent row, path, folded count), in pre-order
    labels = [_label(node_id, node, visits, below) for node_id, node, _, _, _, below in rows]
    widths = [text_width(text, 12) + 16 for text, _ in labels]
    legend = [(OK, None, "visited, succeeded"), (FAIL, None, "visited, failed"), (UNVISITED, None, "never entered"),
              ("white", "5,3", "inserted by Alg. 2 (alternative branch)")]
    legend_w = sum(40 + text_width(text, 11) for *_, text in legend)
    width = max([MARGIN + x + w for (_, _, x, *_), w in zip(rows, widths)] + [legend_w]) + MARGIN
    heading = _wrap(title, (width - 2 * MARGIN) / text_width("x", 15))  # a long goal wraps, never widens the page
    top = TOP + 19 * (len(heading) - 1)
    height = top + len(rows) * ROW + 40
    canvas = Canvas(width, height, title)
    for i, line in enumerate(heading):
        canvas.text(MARGIN, 24 + 19 * i, line, size=15, font_weight="bold")
    canvas.text(MARGIN, top - 14, "depth first, one node a row; a node's children below it, indented; hover a box "
                                  "for its node id", size=10, fill="#555")
    for row, (_, _, x, parent, _, _) in enumerate(rows):  # connectors first, boxes over them
        if parent is not None:  # down from the parent's box, then right into this one
            x0, y1 = MARGIN + rows[parent][2] + 5, top + row * ROW + BOX_H / 2
            canvas.polyline([(x0, top + parent * ROW + BOX_H), (x0, y1), (MARGIN + x, y1)], "#555")
    for row, ((node_id, node, x, _, path, _), (text, tooltip), w) in enumerate(zip(rows, labels, widths)):
        visited = node_id in visits
        fill = UNVISITED if not visited else (OK if visits[node_id][1] else FAIL)
        inserted = original is not None and node.subtask is not None and path not in original
        canvas.begin_group(tooltip)
        canvas.rect(MARGIN + x, top + row * ROW, w, BOX_H, rx=6, fill=fill, stroke="#333",
                    stroke_width=1.5 if visited else 1, stroke_dasharray="5,3" if inserted else None)
        canvas.text(MARGIN + x + 8, top + row * ROW + 16, text, size=12)
        canvas.end_group()
    x, y = MARGIN, height - 18
    for fill, dash, text in legend:
        canvas.rect(x, y - 11, 22, 14, fill=fill, stroke="#333", stroke_dasharray=dash)
        canvas.text(x + 28, y, text, size=11)
        x += 40 + text_width(text, 11)
    return canvas.render()


def _rows(root: Node, fold) -> list[tuple]:
    """The drawn nodes in pre-order: (id, node, x offset, parent's row, subtask path, count folded below).

    The children of a branching node are `INDENT` right of it; an only child is `STEP` right: a chain
    reads down a gentle slope, and a branch moves clearly right."""
    rows: list[tuple] = []
    stack = [("", root, 0.0, None, ())]
    while stack:
        node_id, node, x, parent, path = stack.pop()
        folded = fold is not None and node.subtask is not None and not node.is_leaf and fold(node_id, node)
        below = sum(1 for _ in preorder(node)) - 1 if folded else 0
        rows.append((node_id, node, x, parent, path, below))
        kids = [] if folded else list(node.children())
        child_x = x + (STEP if len(kids) == 1 else INDENT)
        for i in reversed(range(len(kids))):
            stack.append((child_id(node_id, i), kids[i], child_x, len(rows) - 1, path + (kids[i].subtask,)))
    return rows


def _wrap(text: str, columns: float) -> list[str]:
    """``text`` broken at spaces into lines of at most ``columns`` characters (a longer word stands alone)."""
    lines = [""]
    for word in text.split():
        if lines[-1] and len(lines[-1]) + 1 + len(word) > columns:
            lines.append(word)
        else:
            lines[-1] = f"{lines[-1]} {word}".strip()
    return lines


def _label(node_id: str, node: Node, visits: dict[str, tuple[int, bool]], below: int) -> tuple[str, str]:
    """(the box's text, its hover title): the subtask and its visit; the title adds the node id and full text."""
    if node.subtask is None:
        return "(root)", "the root (no subtask)"
    shown = node.subtask if len(node.subtask) <= MAX_LABEL else node.subtask[:MAX_LABEL - 3] + "..."
    if node_id in visits:
        number, ok = visits[node_id]
        visit = f"visit {number}: {'ok' if ok else 'FAILED'}"
    else:
        visit = "not visited"
    folded = f" (+{below} below, folded)" if below else ""
    return f"{shown}  \u00b7 {visit}{folded}", f"[{node_id}] {node.subtask}: {visit}{folded}"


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
