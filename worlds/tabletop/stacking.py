"""Where a placed object comes to rest: the landing and stability rules.

The pick-and-place of LoHoRavens drops an object at a pose; in this 2D world the
third dimension is a symbolic stack level. An object lands on the highest
objects beneath its footprint. It stays there when those are flat supports
(blocks) whose contact polygon contains its centre with a margin, or a bowl whose
inner circle contains its centre (it is then kept inside the rim); otherwise it
topples to the table beside the highest object beneath it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from . import frame
from .geometry import clip, convex_hull, disc, inside_depth, overlap_area, square
from .objects import BOWL_INNER_RADIUS, SUPPORTS, TableObject, footprints

MIN_OVERLAP = 4e-6  # m^2: footprints sharing less than 2 mm x 2 mm do not touch
STABILITY_MARGIN = 0.002  # m: the centre must lie this far inside the support polygon
SUPPORT_TOLERANCE = 0.002  # m: tops this close count as one resting surface
TOPPLE_GAP = 0.001  # m between a toppled object and what it fell from


@dataclass(frozen=True)
class Rest:
    """The object rests at (x, y) on `supports` (empty: the table) at `level`."""

    level: int
    supports: tuple[int, ...]
    x: float
    y: float


@dataclass(frozen=True)
class Topple:
    """The object cannot rest here; it falls beside `beside`."""

    beside: int


def footprint_at(obj: TableObject, x: float, y: float, yaw: float):
    if obj.kind in ("bowl", "ball"):
        return disc(x, y, obj.size / 2.0)
    return square(x, y, obj.size, yaw)


def base_height(obj: TableObject, objects: dict[int, TableObject]) -> float:
    """Height of the surface the object rests on (0 for the table)."""
    if not obj.supports:
        return 0.0
    return max(surface_height(objects[s], objects) for s in obj.supports)


def surface_height(support: TableObject, objects: dict[int, TableObject]) -> float:
    """Height at which things resting on `support` stand (a bowl's floor, a block's top)."""
    base = base_height(support, objects)
    if support.kind == "bowl":
        return base + frame.BOWL_FLOOR
    return base + support.height


def top_height(obj: TableObject, objects: dict[int, TableObject]) -> float:
    return base_height(obj, objects) + obj.height


def centre_z(obj: TableObject, objects: dict[int, TableObject]) -> float:
    return base_height(obj, objects) + obj.height / 2.0


def landing(obj: TableObject, x: float, y: float, yaw: float, objects: dict[int, TableObject],
            exclude: set[int]) -> Rest | Topple:
    """Where `obj` dropped at (x, y, yaw) comes to rest, ignoring the objects in `exclude`."""
    fp = footprint_at(obj, x, y, yaw)
    beneath = [b for oid, b in sorted(objects.items())
               if oid not in exclude and b.kind not in ("zone", "fixture")
               and any(overlap_area(fp, piece) > MIN_OVERLAP for piece in footprints(b))]
    if not beneath:
        return Rest(0, (), x, y)
    # The highest object beneath; ties by level, then by the smaller id.
    highest = max(beneath, key=lambda b: (round(top_height(b, objects), 6), b.level, -b.oid))
    if highest.kind not in SUPPORTS:
        return Topple(highest.oid)
    if highest.kind == "bowl":
        return _into_bowl(obj, x, y, highest)
    top = top_height(highest, objects)
    supports = [b for b in beneath if b.kind == "block" and b.level == highest.level
                and abs(top_height(b, objects) - top) <= SUPPORT_TOLERANCE]
    if not is_stable(fp, (x, y), supports):
        return Topple(highest.oid)
    return Rest(highest.level + 1, tuple(b.oid for b in supports), x, y)


def _into_bowl(obj: TableObject, x: float, y: float, bowl: TableObject) -> Rest | Topple:
    dx, dy = x - bowl.x, y - bowl.y
    dist = math.hypot(dx, dy)
    room = BOWL_INNER_RADIUS - obj.extent
    if dist > BOWL_INNER_RADIUS or room < 0.0:
        return Topple(bowl.oid)
    if dist > room:  # the rim guides it inside
        x, y = bowl.x + dx / dist * room, bowl.y + dy / dist * room
    return Rest(bowl.level + 1, (bowl.oid,), x, y)


def is_stable(fp, centre: tuple[float, float], supports: list[TableObject]) -> bool:
    """The stability rule: the centre lies STABILITY_MARGIN inside the hull of the contact patches."""
    points = []
    for support in supports:
        for piece in footprints(support):
            points.extend(clip(fp, piece))
    hull = convex_hull(points)
    return inside_depth(hull, centre) >= STABILITY_MARGIN


def still_supported(obj: TableObject, objects: dict[int, TableObject]) -> tuple[int, ...] | None:
    """Recheck a resting object after physics moved things: its supports, or None if it must fall."""
    fp = footprint_at(obj, obj.x, obj.y, obj.yaw)
    below = [b for oid, b in sorted(objects.items())
             if oid != obj.oid and b.kind in SUPPORTS and b.level == obj.level - 1
             and overlap_area(fp, footprints(b)[0]) > MIN_OVERLAP]
    bowls = [b for b in below if b.kind == "bowl"]
    if bowls:
        bowl = bowls[0]
        if math.hypot(obj.x - bowl.x, obj.y - bowl.y) <= BOWL_INNER_RADIUS:
            return (bowl.oid,)
        return None
    if not below or not is_stable(fp, (obj.x, obj.y), below):
        return None
    return tuple(b.oid for b in below)


def beside(obj: TableObject, fallen_from: TableObject, x: float, y: float, yaw: float,
           fallback_angle: float) -> tuple[float, float]:
    """The nearest spot on the table beside `fallen_from`, pushing `obj` straight away from its centre.

    A block that only clips a neighbour's edge therefore lands right next to it, while one
    dropped near the middle of something unstable ends just clear of it.
    """
    dx, dy = x - fallen_from.x, y - fallen_from.y
    norm = math.hypot(dx, dy)
    if norm < 1e-9:
        dx, dy, norm = math.cos(fallback_angle), math.sin(fallback_angle), 1.0
    ux, uy = dx / norm, dy / norm
    pieces = footprints(fallen_from)

    def clear(t: float) -> bool:
        fp = footprint_at(obj, x + ux * t, y + uy * t, yaw)
        return all(overlap_area(fp, piece) <= MIN_OVERLAP for piece in pieces)

    lo, hi = 0.0, fallen_from.extent + obj.extent + TOPPLE_GAP
    if not clear(lo):
        for _ in range(16):  # bisection to 1 mm / 2^16 * reach
            mid = (lo + hi) / 2.0
            lo, hi = (lo, mid) if clear(mid) else (mid, hi)
        lo = hi + TOPPLE_GAP
    return clamp_to_table(obj, x + ux * lo, y + uy * lo)


CLEAR_SPOT_STEP = 0.01  # m between the rings searched for a clear spot
CLEAR_SPOT_RINGS = 40
CLEAR_SPOT_ANGLES = 16


def clear_spot(obj: TableObject, x: float, y: float, yaw: float, objects: dict[int, TableObject],
               exclude: set[int]) -> tuple[float, float]:
    """The nearest table spot to (x, y) whose footprint touches nothing (rings outward, angles in order).

    The last resort of a fall: an object that keeps toppling comes to rest on bare table,
    so the physics never has to resolve a deep overlap.
    """
    obstacles = [piece for oid, b in sorted(objects.items()) if oid not in exclude and b.kind != "zone"
                 for piece in footprints(b)]
    for ring in range(CLEAR_SPOT_RINGS):
        for k in range(CLEAR_SPOT_ANGLES if ring else 1):
            angle = 2.0 * math.pi * k / CLEAR_SPOT_ANGLES
            cx, cy = clamp_to_table(obj, x + ring * CLEAR_SPOT_STEP * math.cos(angle),
                                    y + ring * CLEAR_SPOT_STEP * math.sin(angle))
            fp = footprint_at(obj, cx, cy, yaw)
            if all(overlap_area(fp, piece) <= MIN_OVERLAP for piece in obstacles):
                return cx, cy
    return clamp_to_table(obj, x, y)  # a table with no room at all: the physics pushes things apart


def clamp_to_table(obj: TableObject, x: float, y: float) -> tuple[float, float]:
    """Keep the object's whole footprint on the table (the originals' workspace bounds)."""
    half = min(obj.extent, 0.5 * (frame.X_MAX - frame.X_MIN))
    return (min(max(x, frame.X_MIN + half), frame.X_MAX - half),
            min(max(y, frame.Y_MIN + half), frame.Y_MAX - half))
