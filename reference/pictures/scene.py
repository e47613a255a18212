"""A labelled top-down picture of a tabletop or kitchen scene (SVG, standard library only).

It sits beside the PNG the reporter sees: the PNG stays unlabelled (it is what a vision model is
shown), this one is for people. Each object is drawn to scale at its position and tagged with its
obj_id; a block resting on something carries its stack level (L1 = one block up). A legend lists
every id with the object's full name, its level and what it rests on; the caption is the task.
"""

from __future__ import annotations

import math
import re

from reference.pictures.svg import Canvas, text_width

X_RANGE, Y_RANGE = (0.25, 0.75), (-0.5, 0.5)  # the LoHoRavens workspace, metres (docs/tabletop.md)
SCALE = 560  # pixels per metre
COLOURS = {"red": "#d62728", "green": "#2ca02c", "blue": "#1f77b4", "yellow": "#e5c400", "orange": "#ff7f0e",
           "purple": "#9467bd", "pink": "#e377c2", "brown": "#8c564b", "gray": "#7f7f7f", "grey": "#7f7f7f",
           "cyan": "#17becf", "white": "#f4f4f4", "black": "#222222"}


def object_id(record: dict) -> str:
    if "id" in record:
        return str(record["id"])
    found = re.search(r"obj_id (\d+)", record.get("name", ""))
    return found.group(1) if found else "?"


def _to_px(position) -> tuple[float, float]:
    """Workspace (x forward, y sideways) to picture coordinates: y runs left to right, x top to bottom."""
    x, y = position[0], position[1]
    return (y - Y_RANGE[0]) * SCALE, (x - X_RANGE[0]) * SCALE


def render_scene_svg(objects: list[dict], caption: str, title: str) -> str:
    table_w, table_h = (Y_RANGE[1] - Y_RANGE[0]) * SCALE, (X_RANGE[1] - X_RANGE[0]) * SCALE
    margin, top = 20, 70
    rows = [(object_id(o), o) for o in objects]
    legend_lines = [_legend_line(i, o) for i, o in rows]
    legend_w = max([text_width(line, 11) for line in legend_lines] + [200]) + 20
    height = max(top + table_h + margin + 20, top + 24 + 16 * len(rows) + margin)
    canvas = Canvas(margin * 3 + table_w + legend_w, height, title)
    canvas.text(margin, 26, title, size=15, font_weight="bold")
    canvas.text(margin, 48, f"task: {caption}", size=12)
    canvas.rect(margin, top, table_w, table_h, fill="#faf7f0", stroke="#555")
    canvas.text(margin + table_w / 2, top + table_h + 16, "top-down view; y (m) left to right, x (m) top to bottom",
                size=10, anchor="middle", fill="#555")
    ordered = sorted(rows, key=lambda r: (r[1].get("level", 0), r[1].get("kind") != "zone"))  # zones first
    for obj_id, o in ordered:
        px, py = _to_px(o["position"])
        px, py = px + margin, py + top
        colour = COLOURS.get(o.get("color", ""), "#999999")
        size = float(o.get("size", 0.03)) * SCALE
        kind = o.get("kind", "")
        if kind == "zone":
            canvas.rect(px - size / 2, py - size / 2, size, size, fill=colour, fill_opacity=0.25, stroke=colour,
                        transform=f"rotate({-math.degrees(o.get('yaw', 0.0)):.1f} {px:.1f} {py:.1f})")
        elif kind == "block":
            canvas.rect(px - size / 2, py - size / 2, size, size, fill=colour, stroke="#222",
                        transform=f"rotate({-math.degrees(o.get('yaw', 0.0)):.1f} {px:.1f} {py:.1f})")
        elif "bowl" in kind:
            canvas.circle(px, py, size / 2, fill="none", stroke=colour, stroke_width=4)
        else:  # kitchen fixtures and anything else: a marker at its position
            canvas.rect(px - 9, py - 9, 18, 18, fill="#dddddd", stroke="#333", rx=3)
        if kind == "zone":
            _tag(canvas, px - size / 2, py - size / 2 - 2, [obj_id])
    for group in _stacks([(i, o) for i, o in rows if o.get("kind") != "zone"]):
        px, py = _to_px(group[0][1]["position"])
        if len(group) == 1:
            lines = [group[0][0]]
        elif all("level" in o for _, o in group):  # a stack: one line per level, the top first
            lines = [f"L{o['level']}: {i}" for i, o in sorted(group, key=lambda r: -r[1]["level"])]
        else:  # things at one place with no levels (a kettle on a burner)
            lines = [", ".join(i for i, _ in group)]
        _tag(canvas, px + margin + 12, py + top - 8 - 14 * (len(lines) - 1), lines)
    lx = margin * 2 + table_w
    canvas.text(lx, top + 4, "legend: obj_id, name, stack level", size=12, font_weight="bold")
    for row, line in enumerate(legend_lines):
        canvas.text(lx, top + 24 + 16 * row, line, size=11)
    return canvas.render()


def _stacks(rows: list[tuple[str, dict]], near: float = 0.03) -> list[list[tuple[str, dict]]]:
    """Objects grouped by place: a stack (or a pile) is one group, drawn with one tag listing its levels."""
    groups: list[list[tuple[str, dict]]] = []
    for row in sorted(rows, key=lambda r: r[1].get("level", 0)):
        x, y = row[1]["position"][:2]
        for group in groups:
            gx, gy = group[0][1]["position"][:2]
            if math.hypot(x - gx, y - gy) < near:
                group.append(row)
                break
        else:
            groups.append([row])
    return groups


def _tag(canvas: Canvas, x: float, y: float, lines: list[str]) -> None:
    """A white label box at (x, y) (its top-left corner) holding ``lines``, top to bottom."""
    width = max(text_width(line, 11) for line in lines) + 8
    canvas.rect(x, y - 12, width, 14 * len(lines) + 2, fill="white", stroke="#333", rx=3, fill_opacity=0.9)
    for row, line in enumerate(lines):
        canvas.text(x + 4, y + 14 * row, line, size=11)


def _legend_line(obj_id: str, o: dict) -> str:
    level = o.get("level")
    parts = [f"{obj_id:>2}  {o.get('name', '')}"]
    if level is not None:
        parts.append(f"level {level}")
    if o.get("rests_on"):
        parts.append("on " + ", ".join(str(r) for r in o["rests_on"]))
    if "q" in o:
        parts.append(f"joint {o.get('joint', '')} q={o['q']:.2f}")
    return "; ".join(parts)
