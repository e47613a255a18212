"""A top-down picture of the table as PNG (what the camera sees, as DAHLIA's reporter gets it).

The image's top edge is the rear of the table (x = 0.25) and its left edge is y = -0.5,
matching the area names ("top left" = small x, negative y). Colours are LoHoRavens';
a stacked object shows its level as a digit, a cloth and a basket are hatched.
"""

from __future__ import annotations

import math

from . import frame
from .geometry import disc
from .objects import fixture_outline, footprints
from .png import encode_png
from .world import World

PX_PER_M = 800
TABLE = (222, 214, 196)
OUTLINE = (40, 40, 40)

# 3x5 bitmaps for the level digits.
DIGITS = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001001001001",
    "8": "111101111101111", "9": "111101111001111",
}


class Canvas:
    def __init__(self, width: int, height: int, color: tuple[int, int, int], px_per_m: float = PX_PER_M):
        self.width, self.height, self.px_per_m = width, height, px_per_m
        self.pixels = bytearray(bytes(color) * (width * height))

    def to_px(self, x: float, y: float) -> tuple[float, float]:
        """Table (x, y) -> image (column, row)."""
        return (y - frame.Y_MIN) * self.px_per_m, (x - frame.X_MIN) * self.px_per_m

    def set(self, col: int, row: int, color) -> None:
        if 0 <= col < self.width and 0 <= row < self.height:
            i = (row * self.width + col) * 3
            self.pixels[i:i + 3] = bytes(color)

    def fill(self, poly_xy, color, pattern=None) -> None:
        """Scanline fill of a convex polygon given in table coordinates."""
        pts = [self.to_px(x, y) for x, y in poly_xy]
        rows = [p[1] for p in pts]
        for row in range(max(0, int(min(rows))), min(self.height, int(math.ceil(max(rows))))):
            yc = row + 0.5
            xs = []
            for (c0, r0), (c1, r1) in zip(pts, pts[1:] + pts[:1]):
                if (r0 <= yc < r1) or (r1 <= yc < r0):
                    xs.append(c0 + (yc - r0) * (c1 - c0) / (r1 - r0))
            if len(xs) < 2:
                continue
            for col in range(max(0, int(round(min(xs)))), min(self.width, int(round(max(xs))))):
                if pattern is None or pattern(col, row):
                    self.set(col, row, color)

    def line(self, a, b, color, width: int = 1) -> None:
        (c0, r0), (c1, r1) = self.to_px(*a), self.to_px(*b)
        steps = int(max(abs(c1 - c0), abs(r1 - r0))) + 1
        for k in range(steps + 1):
            t = k / steps
            c, r = c0 + t * (c1 - c0), r0 + t * (r1 - r0)
            for dc in range(-(width // 2), width // 2 + 1):
                for dr in range(-(width // 2), width // 2 + 1):
                    self.set(int(c) + dc, int(r) + dr, color)

    def outline(self, poly_xy, color, width: int = 1) -> None:
        for a, b in zip(poly_xy, poly_xy[1:] + poly_xy[:1]):
            self.line(a, b, color, width)

    def digit_text(self, text: str, x: float, y: float, color, scale: int = 2) -> None:
        col0, row0 = self.to_px(x, y)
        col0 -= len(text) * 4 * scale / 2
        row0 -= 5 * scale / 2
        for k, ch in enumerate(text):
            bits = DIGITS[ch]
            for i, bit in enumerate(bits):
                if bit == "1":
                    for dc in range(scale):
                        for dr in range(scale):
                            self.set(int(col0 + (k * 4 + i % 3) * scale + dc), int(row0 + (i // 3) * scale + dr), color)


def _shade(color, factor: float):
    return tuple(max(0, min(255, int(c * factor))) for c in color)


def image_size(px_per_m: float) -> tuple[int, int]:
    return int(round((frame.Y_MAX - frame.Y_MIN) * px_per_m)), int(round((frame.X_MAX - frame.X_MIN) * px_per_m))


def render_png(world: World, px_per_m: float = PX_PER_M, labels: bool = True) -> bytes:
    """PNG bytes of the current scene as the camera sees it (hidden objects are not drawn).
    ``labels`` writes each stacked object's level as a digit (for people; a camera shows none)."""
    width, height = image_size(px_per_m)
    canvas = Canvas(width, height, TABLE, px_per_m)
    canvas.line((0.5, frame.Y_MIN), (0.5, frame.Y_MAX), _shade(TABLE, 0.9))
    canvas.line((frame.X_MIN, 0.0), (frame.X_MAX, 0.0), _shade(TABLE, 0.9))
    visible = world.visible_objects()
    order = {"zone": 0, "fixture": 1, "basket": 3}
    for obj in sorted(visible, key=lambda o: (order.get(o.kind, 2), world.z(o), o.oid)):
        rgb = frame.COLORS.get(obj.color, (128, 128, 128))
        if obj.kind == "zone":
            canvas.fill(footprints(obj)[0], _shade(rgb, 1.0), pattern=lambda c, r: (c + r) % 4 != 0)
            canvas.outline(footprints(obj)[0], _shade(rgb, 0.6), 2)
        elif obj.kind == "fixture":
            canvas.outline(fixture_outline(obj), _shade(rgb, 0.5), 3)
        elif obj.kind == "bowl":
            canvas.fill(footprints(obj)[0], _shade(rgb, 0.75))
            canvas.fill(disc(obj.x, obj.y, obj.size / 2.0 - 0.008), rgb)
        elif obj.kind in ("cloth", "basket"):
            canvas.fill(footprints(obj)[0], rgb, pattern=lambda c, r: (c // 3 + r // 3) % 2 == 0)
            canvas.outline(footprints(obj)[0], OUTLINE, 1)
        else:
            canvas.fill(footprints(obj)[0], _shade(rgb, 1.0 - 0.12 * min(obj.level, 5)))
            canvas.outline(footprints(obj)[0], OUTLINE, 1)
        if labels and obj.level > 0 and obj.kind in ("block", "ball", "bowl"):
            canvas.digit_text(str(obj.level), obj.x, obj.y, OUTLINE)
    return encode_png(width, height, canvas.pixels)
