"""A few SVG primitives on the standard library: enough for labelled trees, charts and scene legends.

Text widths are estimated (about 0.6 em per character in a sans-serif face), which is all the
layouts here need: every label is placed with room to spare, never measured to the pixel.
"""

from __future__ import annotations

from xml.sax.saxutils import escape

FONT = "DejaVu Sans, Helvetica, Arial, sans-serif"
PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")


def text_width(text: str, size: float = 12) -> float:
    return 0.6 * size * len(text)


def _attrs(attributes: dict) -> str:
    return "".join(f' {k.rstrip("_").replace("_", "-")}="{escape(str(v), {chr(34): "&quot;"})}"'
                   for k, v in attributes.items() if v is not None)


class Canvas:
    """An SVG document built element by element; `render()` gives its text."""

    def __init__(self, width: float, height: float, title: str) -> None:
        self.width, self.height, self.title = width, height, title
        self.parts: list[str] = [f'<rect x="0" y="0" width="{width:g}" height="{height:g}" fill="white"/>']

    def rect(self, x, y, w, h, **attributes) -> None:
        self.parts.append(f'<rect x="{x:.1f}" y="{y:.1f}" width="{w:.1f}" height="{h:.1f}"{_attrs(attributes)}/>')

    def line(self, x1, y1, x2, y2, stroke="black", **attributes) -> None:
        self.parts.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="{stroke}"'
                          f'{_attrs(attributes)}/>')

    def polyline(self, points, stroke, **attributes) -> None:
        coords = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
        self.parts.append(f'<polyline points="{coords}" fill="none" stroke="{stroke}"{_attrs(attributes)}/>')

    def circle(self, x, y, r, **attributes) -> None:
        self.parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r:.1f}"{_attrs(attributes)}/>')

    def text(self, x, y, content: str, size: float = 12, anchor: str = "start", **attributes) -> None:
        self.parts.append(f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size:g}" font-family="{FONT}" '
                          f'text-anchor="{anchor}"{_attrs(attributes)}>{escape(content)}</text>')

    def begin_group(self, tooltip: str) -> None:
        """Start a group whose ``<title>`` a viewer shows on hover; `end_group` closes it."""
        self.parts.append(f"<g><title>{escape(tooltip)}</title>")

    def end_group(self) -> None:
        self.parts.append("</g>")

    def render(self) -> str:
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width:g}" height="{self.height:g}" '
                f'viewBox="0 0 {self.width:g} {self.height:g}">\n<title>{escape(self.title)}</title>\n'
                + "\n".join(self.parts) + "\n</svg>\n")
