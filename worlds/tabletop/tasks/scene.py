"""Seeded scene generation: objects placed apart from each other on the table.

Every draw comes from `stream(seed, "scene/<task>/<attempt>")`; a crowded draw is
retried with the next attempt number, so a seed always yields the same scene.
"""

from __future__ import annotations

import math
import random

from .. import frame
from ..objects import TableObject
from ..seeding import stream

MAX_ATTEMPTS = 100
PLACEMENT_TRIES = 400
DEFAULT_GAP = 0.015


class Crowded(Exception):
    """No room for the next object in this draw; the generator retries."""


class SceneBuilder:
    """Adds objects in id order (the canonical insertion order) at non-overlapping poses."""

    def __init__(self, rng: random.Random):
        self.rng = rng
        self.objects: list[TableObject] = []
        self._circles: list[tuple[float, float, float]] = []  # spacing circles (x, y, radius)

    def add(self, kind: str, color: str, size: float, size_name: str = "", region=None,
            yaw: float | None = None, reserve: float = 0.0, gap: float = DEFAULT_GAP,
            at: tuple[float, float] | None = None, spacing: float | None = None) -> TableObject:
        """Place a new object in `region` ([x_min, y_min, x_max, y_max], default the table)."""
        yaw = self.rng.uniform(0.0, 2.0 * math.pi) if yaw is None else yaw
        obj = TableObject(oid=len(self.objects) + 1, kind=kind, color=color, size=size,
                          x=0.0, y=0.0, yaw=frame.wrap_angle(yaw), size_name=size_name)
        x_min, y_min, x_max, y_max = region or (frame.X_MIN, frame.Y_MIN, frame.X_MAX, frame.Y_MAX)
        for _ in range(1 if at else PLACEMENT_TRIES):
            x, y = at if at else (self.rng.uniform(x_min, x_max), self.rng.uniform(y_min, y_max))
            obj.x, obj.y = x, y
            cx, cy, radius = spacing_circle(obj)
            radius = spacing if spacing is not None else max(radius, reserve)
            if not (frame.X_MIN + radius <= cx <= frame.X_MAX - radius and frame.Y_MIN + radius <= cy <= frame.Y_MAX - radius):
                continue
            if all(math.hypot(cx - ox, cy - oy) >= radius + orad + gap for ox, oy, orad in self._circles):
                self._circles.append((cx, cy, radius))
                self.objects.append(obj)
                return obj
        raise Crowded(kind)

    def keep_clear(self, x: float, y: float, radius: float) -> bool:
        """Reserve a disc no later object may overlap; False if it already overlaps one."""
        if any(math.hypot(x - ox, y - oy) < radius + orad for ox, oy, orad in self._circles):
            return False
        self._circles.append((x, y, radius))
        return True

    def cover_with_cloth(self, block: TableObject) -> TableObject:
        """DAHLIA's occlusion: a cloth draped over `block` hides it from the camera."""
        cloth = TableObject(oid=len(self.objects) + 1, kind="cloth", color="gray", size=frame.CLOTH_SIZE,
                            x=block.x, y=block.y, yaw=block.yaw, level=block.level + 1, supports=(block.oid,))
        block.covered_by = cloth.oid
        self.objects.append(cloth)
        return cloth

    def add_basket_over(self, items: list[tuple[str, str, float, str]], region=None) -> list[TableObject]:
        """An upturned basket holding up to two blocks (kind, colour, size, size name) beneath it."""
        basket = self.add("basket", "brown", frame.BASKET_SIZE, region=region, yaw=0.0)
        offsets = [(0.0, -0.03), (0.0, 0.03)] if len(items) == 2 else [(0.0, 0.0)]
        hidden = []
        for (kind, color, size, size_name), (dx, dy) in zip(items, offsets):
            obj = TableObject(oid=len(self.objects) + 1, kind=kind, color=color, size=size,
                              x=basket.x + dx, y=basket.y + dy, yaw=0.0, size_name=size_name,
                              covered_by=basket.oid)
            self.objects.append(obj)
            hidden.append(obj)
        return hidden


def spacing_circle(obj: TableObject) -> tuple[float, float, float]:
    """A circle around the object's whole footprint (an L fixture's is centred on its L)."""
    if obj.kind == "fixture":
        c, s = math.cos(obj.yaw), math.sin(obj.yaw)
        a = obj.size
        cx, cy = obj.x + c * a / 2 - s * a / 2, obj.y + s * a / 2 + c * a / 2
        return cx, cy, math.sqrt(2.0) * (a + 0.01)
    return obj.x, obj.y, obj.extent


def build(seed: int, task: str, draw) -> tuple[list[TableObject], dict]:
    """Run `draw(builder) -> params` until a draw fits on the table."""
    for attempt in range(MAX_ATTEMPTS):
        builder = SceneBuilder(stream(seed, f"scene/{task}/{attempt}"))
        try:
            params = draw(builder)
        except Crowded:
            continue
        return builder.objects, params
    raise RuntimeError(f"task {task}: no scene fits after {MAX_ATTEMPTS} attempts (seed {seed})")
