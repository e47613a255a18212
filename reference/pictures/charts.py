"""Benchmark charts as SVG (standard library only): bars for Fig. 3, lines for the scaling study.

Every chart has a title, labelled axes with ticks and units, the method names and a legend. A
chart whose values are all zero still draws its axes and says so in the plot area, so an empty
picture is never mistaken for a broken one; a value that is undefined (None) is named as such.
A bar of value 0 is drawn as a thin bar on the axis, so that it reads as zero, not as missing
data. Series named ``X (ours)`` and ``X (paper)`` share X's colour, the paper's a lighter tint of
it. A chart widens until every category label fits at its normal size.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape

from reference.pictures.svg import PALETTE, Canvas, text_width

WIDTH, HEIGHT = 660, 400
LEFT, RIGHT, TOP, BOTTOM = 70, 190, 50, 60  # the legend sits in the right margin


def nice_ticks(top: float, count: int = 5) -> list[float]:
    """Round tick values from 0 to at least ``top`` (1, 2, 2.5 or 5 times a power of ten apart)."""
    if top <= 0:
        return [0.0, 1.0]
    raw = top / count
    power = 10 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 2.5, 5, 10) if m * power >= raw)
    return [i * step for i in range(int(math.ceil(top / step - 1e-9)) + 1)]


def _tick_label(value: float) -> str:
    return f"{value:g}" if abs(value) < 1e5 else f"{value:.2g}"


def _frame(title: str, x_label: str, y_label: str, top: float,
           width: float = WIDTH) -> tuple[Canvas, callable, list[float]]:
    canvas = Canvas(width, HEIGHT, title)
    canvas.text(LEFT, 28, title, size=15, font_weight="bold")
    ticks = nice_ticks(top)
    plot_h = HEIGHT - TOP - BOTTOM

    def y_of(value: float) -> float:
        return HEIGHT - BOTTOM - plot_h * value / ticks[-1]

    for tick in ticks:
        canvas.line(LEFT - 5, y_of(tick), width - RIGHT, y_of(tick), stroke="#ddd" if tick else "black")
        canvas.text(LEFT - 8, y_of(tick) + 4, _tick_label(tick), size=11, anchor="end")
    canvas.line(LEFT, TOP, LEFT, HEIGHT - BOTTOM)
    canvas.line(LEFT, HEIGHT - BOTTOM, width - RIGHT, HEIGHT - BOTTOM)
    canvas.text((LEFT + width - RIGHT) / 2, HEIGHT - 18, x_label, size=12, anchor="middle")
    canvas.parts.append(f'<text x="18" y="{(TOP + HEIGHT - BOTTOM) / 2:.1f}" font-size="12" text-anchor="middle" '
                        f'font-family="DejaVu Sans, Helvetica, Arial, sans-serif" '
                        f'transform="rotate(-90 18 {(TOP + HEIGHT - BOTTOM) / 2:.1f})">{escape(y_label)}</text>')
    return canvas, y_of, ticks


ZERO_BAR = 2.0  # pixels: the height of a bar whose value is 0


def series_colours(names: list[str]) -> list[str]:
    """One colour per series: a hue per base name (the text before `` (``), in order of first appearance;
    a name ending in ``(paper)`` takes a light tint of its base's hue, so a method's two bars pair up."""
    bases: dict[str, int] = {}
    colours = []
    for name in names:
        base = name.split(" (")[0]
        hue = PALETTE[bases.setdefault(base, len(bases)) % len(PALETTE)]
        colours.append(_tint(hue) if name.endswith("(paper)") else hue)
    return colours


def _tint(colour: str, share: float = 0.55) -> str:
    """``colour`` mixed with white (``share`` of white)."""
    rgb = [int(colour[i:i + 2], 16) for i in (1, 3, 5)]
    return "#" + "".join(f"{round(c + (255 - c) * share):02x}" for c in rgb)


def _bar(canvas: Canvas, x: float, width: float, value: float, y_of, fill: str) -> None:
    """A bar from the axis up to ``value``; a 0 is a thin bar on the axis, never nothing."""
    height = max(y_of(0) - y_of(value), ZERO_BAR)
    canvas.rect(x, y_of(0) - height, width, height, fill=fill)


def _legend(canvas: Canvas, names: list[str], notes: dict[str, str] | None = None) -> None:
    x, y = canvas.width - RIGHT + 16, TOP + 8
    canvas.text(x, y, "legend", size=11, font_weight="bold")
    for name, colour in zip(names, series_colours(names)):
        y += 20
        canvas.rect(x, y - 10, 14, 12, fill=colour)
        canvas.text(x + 20, y, name + (f" ({notes[name]})" if notes and name in notes else ""), size=11)


def _all_zero_note(canvas: Canvas, values: list[float]) -> None:
    if all(v == 0 for v in values):
        canvas.text((LEFT + canvas.width - RIGHT) / 2, (TOP + HEIGHT - BOTTOM) / 2, "every value is 0", size=14,
                    anchor="middle", fill="#a00")


def bar_chart(values: list[tuple[str, float | None]], title: str, y_label: str, x_label: str = "method") -> str:
    """One bar per (name, value); None is drawn as no bar and labelled 'undefined'."""
    defined = [v for _, v in values if v is not None]
    per_bar = max([text_width(name, 11) + 12 for name, _ in values] + [40.0])
    width = max(WIDTH, LEFT + RIGHT + per_bar * len(values))  # every label fits at its normal size
    canvas, y_of, _ = _frame(title, x_label, y_label, max([abs(v) for v in defined] + [0.0]), width)
    slot = (width - RIGHT - LEFT) / max(len(values), 1)
    colours = series_colours([n for n, _ in values])
    for i, (name, value) in enumerate(values):
        x = LEFT + i * slot
        if value is not None:
            _bar(canvas, x + slot * 0.15, slot * 0.7, abs(value), y_of, colours[i])
        canvas.text(x + slot / 2, y_of(abs(value or 0)) - 5 - (ZERO_BAR if not value else 0),
                    "undefined" if value is None else f"{value:g}", size=11, anchor="middle")
        canvas.text(x + slot / 2, HEIGHT - BOTTOM + 16, name, size=11, anchor="middle")
    _all_zero_note(canvas, defined)
    _legend(canvas, [n for n, _ in values], {n: "undefined" for n, v in values if v is None})
    return canvas.render()


def line_chart(series: list[tuple[str, list[float]]], xs: list[float], title: str, y_label: str,
               x_label: str, x_labels: list[str] | None = None) -> str:
    """One polyline with markers per (name, ys) over the x values ``xs`` (ticks labelled ``x_labels`` if given:
    pass log values as ``xs`` and the plain values as labels for a log-scale axis)."""
    values = [y for _, ys in series for y in ys]
    canvas, y_of, _ = _frame(title, x_label, y_label, max(values + [0.0]))
    lo, hi = min(xs), max(xs)

    def x_of(x: float) -> float:
        return LEFT + 20 + (WIDTH - RIGHT - LEFT - 40) * ((x - lo) / (hi - lo) if hi > lo else 0.5)

    for x, label in zip(xs, x_labels or [_tick_label(x) for x in xs]):
        canvas.line(x_of(x), HEIGHT - BOTTOM, x_of(x), HEIGHT - BOTTOM + 5)
        canvas.text(x_of(x), HEIGHT - BOTTOM + 18, label, size=11, anchor="middle")
    for (_, ys), colour in zip(series, series_colours([n for n, _ in series])):
        points = [(x_of(x), y_of(y)) for x, y in zip(xs, ys)]
        canvas.polyline(points, colour, stroke_width=2)
        for px, py in points:
            canvas.circle(px, py, 3, fill=colour)
    _all_zero_note(canvas, values)
    _legend(canvas, [n for n, _ in series])
    return canvas.render()


def grouped_bar_chart(groups: list[str], series: list[tuple[str, list[float | None]]], title: str, y_label: str,
                      x_label: str) -> str:
    """Bars grouped by x category (a task, a split), one colour per series (a method), legend on the right;
    a value that is None is left out (no bar)."""
    per_group = max(14 * max(len(series), 1), max([text_width(g, 11) for g in groups] + [0.0]) + 10)
    width = max(WIDTH, LEFT + RIGHT + per_group * len(groups))  # room for every bar and every label
    values = [v for _, vs in series for v in vs if v is not None]
    canvas, y_of, _ = _frame(title, x_label, y_label, max(values + [0.0]), width)
    slot = (width - RIGHT - LEFT) / max(len(groups), 1)
    bar = slot * 0.8 / max(len(series), 1)
    colours = series_colours([n for n, _ in series])
    for g, group in enumerate(groups):
        for s, (_, vs) in enumerate(series):
            if vs[g] is not None:
                _bar(canvas, LEFT + g * slot + slot * 0.1 + s * bar, bar * 0.9, vs[g], y_of, colours[s])
        canvas.text(LEFT + (g + 0.5) * slot, HEIGHT - BOTTOM + 16, group, size=11, anchor="middle")
    _all_zero_note(canvas, values)
    _legend(canvas, [n for n, _ in series])
    return canvas.render()
