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
    margin, left, top = 20, 56, 70  # left: room for the x axis's tick labels
    rows = [(object_id(o), o) for o in objects]
    legend_lines = [_legend_line(i, o) for i, o in rows]
    legend_w = max([text_width(line, 11) for line in legend_lines] + [200]) + 20
    height = max(top + table_h + 56, top + 24 + 16 * len(rows) + margin)
    canvas = Canvas(left + margin * 2 + table_w + legend_w, height, title)
    canvas.text(margin, 26, title, size=15, font_weight="bold")
    canvas.text(margin, 48, f"task: {caption}", size=12)
    canvas.rect(left, top, table_w, table_h, fill="#faf7f0", stroke="#555")
    _axes(canvas, left, top, table_w, table_h)
    ordered = sorted(rows, key=lambda r: (r[1].get("level", 0), r[1].get("kind") != "zone"))  # zones first
    for obj_id, o in ordered:
        px, py = _to_px(o["position"])
        px, py = px + left, py + top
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
        else:  # kitchen fixtures, the kettle, anything else: a glyph of its kind with its joint's reading
            _fixture(canvas, px, py, o)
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
        _tag(canvas, px + left + 12, py + top - 8 - 14 * (len(lines) - 1), lines)
    lx = left + margin + table_w
    fixtures = any("joint" in o for o in objects)
    heading = "legend: obj_id, name, stack level" + ("; fixtures: joint and reading" if fixtures else "")
    canvas.text(lx, top + 4, heading, size=12, font_weight="bold")
    for row, line in enumerate(legend_lines):
        canvas.text(lx, top + 24 + 16 * row, line, size=11)
    return canvas.render()


def _axes(canvas: Canvas, left: float, top: float, table_w: float, table_h: float) -> None:
    """Ticks in metres: y along the bottom edge (left to right), x along the left edge (top to bottom)."""
    for i in range(11):
        y = Y_RANGE[0] + 0.1 * i
        px = left + (y - Y_RANGE[0]) * SCALE
        canvas.line(px, top + table_h, px, top + table_h + 5, stroke="#555")
        canvas.text(px, top + table_h + 16, f"{y:.1f}", size=9, anchor="middle", fill="#555")
    for i in range(11):
        x = X_RANGE[0] + 0.05 * i
        py = top + (x - X_RANGE[0]) * SCALE
        canvas.line(left - 5, py, left, py, stroke="#555")
        canvas.text(left - 7, py + 3, f"{x:.2f}", size=9, anchor="end", fill="#555")
    canvas.text(left + table_w / 2, top + table_h + 32, "y (m), left to right", size=10, anchor="middle",
                fill="#555")
    canvas.text(left - 30, top - 8, "x (m), top to bottom", size=10, fill="#555")


# kind (or a word of it) -> (shape, fill): how each kitchen fixture is drawn, so that kinds tell apart
GLYPHS = (("microwave", ("box", "#d9d9d9")), ("hinge", ("door", "#c8a97e")), ("sliding", ("slab", "#9ecae1")),
          ("slider", ("slab", "#9ecae1")), ("drawer", ("drawer", "#c8a97e")), ("knob", ("knob", "#636363")),
          ("burner", ("burner", "#fdae6b")), ("button", ("button", "#fcbba1")), ("switch", ("switch", "#bdbdbd")),
          ("kettle", ("kettle", "#74c476")))


def _fixture(canvas: Canvas, px: float, py: float, o: dict) -> None:
    kind = o.get("kind", "")
    shape, fill = next((glyph for word, glyph in GLYPHS if word in kind), ("marker", "#dddddd"))
    if o.get("on"):
        fill = "#fdd835"  # switched on: lit
    if shape in ("box", "drawer", "slab", "switch", "marker"):
        w, h = {"box": (30, 22), "drawer": (28, 16), "slab": (36, 9), "switch": (10, 20), "marker": (18, 18)}[shape]
        canvas.rect(px - w / 2, py - h / 2, w, h, fill=fill, stroke="#333", rx=2)
        if shape == "drawer":
            canvas.line(px - 6, py, px + 6, py, stroke="#333", stroke_width=2)  # its handle
    elif shape == "door":  # a hinged door as a leaf swung open by its angle about the hinge
        angle = -float(o.get("q", 0.0))
        end = (px + 26 * math.cos(angle), py + 26 * math.sin(angle))
        canvas.line(px, py, end[0], end[1], stroke=fill, stroke_width=6)
        canvas.circle(px, py, 3, fill="#333")
    elif shape == "knob":  # a dial with a pointer at its angle
        angle = -float(o.get("q", 0.0)) - math.pi / 2
        canvas.circle(px, py, 8, fill=fill, stroke="#222")
        canvas.line(px, py, px + 8 * math.cos(angle), py + 8 * math.sin(angle), stroke="white", stroke_width=2)
    elif shape == "burner":
        canvas.circle(px, py, 11, fill="none", stroke=fill, stroke_width=3)
        canvas.circle(px, py, 5, fill="none", stroke=fill, stroke_width=2)
    else:  # button, kettle
        canvas.circle(px, py, 7 if shape == "button" else 10, fill=fill, stroke="#333")
    reading = joint_reading(o)
    if reading:
        canvas.text(px, py + 24, reading, size=9, anchor="middle", fill="#333")


def joint_reading(o: dict) -> str:
    """A fixture's joint value with its unit: metres pulled out, an angle in radians (and degrees), on or off."""
    joint = o.get("joint")
    if joint == "prismatic" and "q" in o:
        return f"{o['q']:.3f} m"
    if joint == "revolute" and "q" in o:
        return f"{o['q']:.2f} rad ({math.degrees(o['q']):.0f}\u00b0)"
    if joint == "toggle" or "on" in o:
        return "on" if o.get("on") else "off"
    return ""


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
    if o.get("joint"):
        limits = o.get("limits")
        unit = {"prismatic": " m", "revolute": " rad"}.get(o["joint"], "")
        span = f", limits {limits[0]:.3g} to {limits[1]:.3g}{unit}" if isinstance(limits, list) and len(limits) == 2 \
            else ""
        reading = joint_reading(o)
        parts.append(f"{o['joint']} joint" + (f" at {reading}{span}" if reading else span))
    return "; ".join(parts)
