"""Goal predicates on ground-truth states (`World.state()` records), shared by the checkers.

Tolerances follow LoHoRavens/DAHLIA (notes: xy match 0.05 at the originals' zone
scale, z by symbolic level, yaw within 15 degrees modulo the block's symmetry
where stacking in a zone); structure slots use half a block, see spec notes.
"""

from __future__ import annotations

import math

from .. import frame
from .base import Tally
from .matching import matched_count

YAW_TOLERANCE = math.radians(15.0)
UNTOUCHED_TOLERANCE = 0.01  # m: an object left alone stays within this of its start
AREA_SCALE = 1.2  # LoHoRavens enlarges an area by 1.2 about its centre when checking


def records(state: dict, kind: str | None = None, color: str | None = None, size_name: str | None = None) -> list[dict]:
    return [r for r in state["objects"] if (kind is None or r["kind"] == kind)
            and (color is None or r["color"] == color) and (size_name is None or r["size_name"] == size_name)]


def by_id(state: dict) -> dict[int, dict]:
    return {r["id"]: r for r in state["objects"]}


def local(rec: dict, ref: dict) -> tuple[float, float]:
    """The record's position in the frame of `ref` (centre and yaw)."""
    dx, dy = rec["pos"][0] - ref["pos"][0], rec["pos"][1] - ref["pos"][1]
    c, s = math.cos(-ref["yaw"]), math.sin(-ref["yaw"])
    return c * dx - s * dy, s * dx + c * dy


def in_zone(rec: dict, zone: dict) -> bool:
    """The object's centre lies inside the zone's square."""
    lx, ly = local(rec, zone)
    half = zone["size"] / 2.0
    return abs(lx) <= half and abs(ly) <= half


def yaw_aligned(rec: dict, yaw: float, symmetry: float = math.pi / 2.0) -> bool:
    diff = (rec["yaw"] - yaw) % symmetry
    return min(diff, symmetry - diff) <= YAW_TOLERANCE


def score_stack(tally: Tally, blocks: list[dict], zone: dict, label: str) -> None:
    """One stack of `blocks` in `zone`: one goal per level 0..n-1 (one-to-one), aligned with the zone."""
    slots = list(range(len(blocks)))
    met = matched_count(blocks, slots, lambda b, level: b["level"] == level and in_zone(b, zone)
                        and yaw_aligned(b, zone["yaw"]))
    tally.add(met, len(slots), label)


def score_untouched(tally: Tally, initial: dict, final: dict, ids: list[int], label: str) -> None:
    """Objects that must be left where they were."""
    start, end = by_id(initial), by_id(final)
    met = sum(1 for i in ids if end[i]["level"] == start[i]["level"]
              and math.dist(end[i]["pos"][:2], start[i]["pos"][:2]) <= UNTOUCHED_TOLERANCE)
    tally.add(met, len(ids), label)


def in_area(rec: dict, area: tuple[float, float, float, float], scale: float = AREA_SCALE) -> bool:
    x_min, y_min, x_max, y_max = area
    cx, cy = (x_min + x_max) / 2.0, (y_min + y_max) / 2.0
    hx, hy = (x_max - x_min) / 2.0 * scale, (y_max - y_min) / 2.0 * scale
    return abs(rec["pos"][0] - cx) <= hx and abs(rec["pos"][1] - cy) <= hy


def in_bowl(rec: dict, bowl: dict) -> bool:
    """Resting in the bowl: above its level and its centre within the bowl's radius."""
    return rec["level"] > bowl["level"] and math.dist(rec["pos"][:2], bowl["pos"][:2]) <= bowl["size"] / 2.0


def area_of(name: str) -> tuple[float, float, float, float]:
    return frame.AREAS[name]
