"""The objects on the table (LoHoRavens' blocks, bowls and zones, plus a ball,
L-shaped fixtures and two occluders) and their footprints and heights.

Each object is a mutable record owned by the world; the API never hands one out.
Names follow DAHLIA's prompt examples ("yellow block with obj_id 1"), with the
size word first for blocks ("small yellow block with obj_id 1").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import frame
from .geometry import Polygon, disc, square

KINDS = ("block", "bowl", "zone", "ball", "fixture", "cloth", "basket")
MOVABLE = frozenset({"block", "bowl", "ball", "cloth", "basket"})
COLLIDERS = frozenset({"block", "bowl", "ball"})  # dynamic bodies in the physics space
SUPPORTS = frozenset({"block", "bowl"})  # flat tops (blocks) or containers (bowls)
OCCLUDERS = frozenset({"cloth", "basket"})

# The inner radius of a bowl: what lies in it keeps its centre within this.
BOWL_INNER_RADIUS = frame.BOWL_SIZE / 2.0 - 0.005


@dataclass
class TableObject:
    """One object: identity, appearance, planar pose and its symbolic stack level.

    `level` 0 is on the table; an object at level L > 0 rests on `supports`, all
    at level L - 1 (LoHoRavens: z = s/2 + s*L for a stack of size-s blocks).
    `covered_by` names the occluder hiding it from the camera, if any.
    """

    oid: int
    kind: str
    color: str
    size: float
    x: float
    y: float
    yaw: float = 0.0
    size_name: str = ""
    level: int = 0
    supports: tuple[int, ...] = ()
    covered_by: int | None = None

    @property
    def name(self) -> str:
        prefix = f"{self.size_name} " if self.size_name else ""
        label = "L-shaped fixture" if self.kind == "fixture" else self.kind
        return f"{prefix}{self.color} {label} with obj_id {self.oid}"

    @property
    def height(self) -> float:
        return {
            "block": self.size, "ball": self.size, "bowl": frame.BOWL_HEIGHT,
            "cloth": frame.CLOTH_THICKNESS, "basket": frame.BASKET_HEIGHT,
            "fixture": frame.FIXTURE_HEIGHT, "zone": 0.0,
        }[self.kind]

    @property
    def extent(self) -> float:
        """Radius of the smallest circle around the centre that holds the footprint."""
        if self.kind in ("bowl", "ball"):
            return self.size / 2.0
        if self.kind == "fixture":
            return math.hypot(1.5 * self.size, 1.5 * self.size) + 0.01
        return self.size / 2.0 * math.sqrt(2.0)


def footprints(obj: TableObject) -> list[Polygon]:
    """Convex pieces of the object's outline seen from above (an L fixture has three)."""
    if obj.kind in ("bowl", "ball"):
        return [disc(obj.x, obj.y, obj.size / 2.0)]
    if obj.kind == "fixture":
        return [square(cx, cy, obj.size, obj.yaw) for cx, cy in fixture_slots(obj)]
    return [square(obj.x, obj.y, obj.size, obj.yaw)]


def fixture_slots(obj: TableObject) -> list[tuple[float, float]]:
    """DAHLIA Fig. 3 G10: the slots (0,0), (a,0), (0,a) of a fixture in world coordinates."""
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    a = obj.size
    return [(obj.x + c * lx - s * ly, obj.y + s * lx + c * ly) for lx, ly in ((0.0, 0.0), (a, 0.0), (0.0, a))]


FIXTURE_CLEARANCE = 0.004


def fixture_outline(obj: TableObject, offset: float = 0.0) -> list[tuple[float, float]]:
    """The L-shaped line `FIXTURE_CLEARANCE + offset` outside the three slots (the wall's inner face at offset 0)."""
    a = obj.size
    h = a / 2.0 + FIXTURE_CLEARANCE + offset
    local = [(-h, -h), (a + h, -h), (a + h, h), (h, h), (h, a + h), (-h, a + h)]
    c, s = math.cos(obj.yaw), math.sin(obj.yaw)
    return [(obj.x + c * lx - s * ly, obj.y + s * lx + c * ly) for lx, ly in local]
