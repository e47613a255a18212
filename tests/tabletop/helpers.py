"""Shared helpers for the tabletop tests: small hand-built worlds and state records."""

from __future__ import annotations

import math

from worlds.tabletop.api import TabletopAPI
from worlds.tabletop.objects import TableObject
from worlds.tabletop.world import World


def small_world(seed: int = 0):
    """A zone, three small blocks, a big block, a bowl and a ball, well apart."""
    objects = [
        TableObject(1, "zone", "green", 0.1, 0.5, 0.2, 0.3),
        TableObject(2, "block", "red", 0.04, 0.3, -0.3, 0.1, "small"),
        TableObject(3, "block", "blue", 0.04, 0.4, -0.3, 0.0, "small"),
        TableObject(4, "block", "yellow", 0.04, 0.6, -0.3, 0.0, "small"),
        TableObject(5, "bowl", "blue", 0.12, 0.6, 0.0, 0.0),
        TableObject(6, "ball", "white", 0.04, 0.35, 0.35),
        TableObject(7, "block", "purple", 0.06, 0.65, 0.35, 0.0, "big"),
    ]
    world = World(objects, seed)
    return world, TabletopAPI(world)


def covered_world(seed: int = 0):
    """A block under a cloth and two blocks under a basket, plus one visible block."""
    objects = [
        TableObject(1, "block", "red", 0.04, 0.4, -0.2, 0.0, "small", covered_by=2),
        TableObject(2, "cloth", "gray", 0.07, 0.4, -0.2, 0.0, level=1, supports=(1,)),
        TableObject(3, "basket", "brown", 0.13, 0.6, 0.2, 0.0),
        TableObject(4, "block", "blue", 0.04, 0.6, 0.17, 0.0, "small", covered_by=3),
        TableObject(5, "block", "green", 0.04, 0.6, 0.23, 0.0, "small", covered_by=3),
        TableObject(6, "block", "yellow", 0.04, 0.3, 0.3, 0.0, "small"),
    ]
    world = World(objects, seed)
    return world, TabletopAPI(world)


def name(kind: str, color: str, oid: int, size: str = "") -> str:
    label = "L-shaped fixture" if kind == "fixture" else kind
    return f"{size + ' ' if size else ''}{color} {label} with obj_id {oid}"


def rec(oid: int, kind: str, color: str, x: float, y: float, level: int = 0, yaw: float = 0.0,
        size: float | None = None, size_name: str = "", supports=(), z: float | None = None) -> dict:
    """A hand-built ground-truth record in the format of World.state()."""
    if size is None:
        size = {"block": 0.06 if size_name == "big" else 0.04, "zone": 0.1, "bowl": 0.12, "ball": 0.04,
                "fixture": 0.04}[kind]
    if kind == "block" and not size_name:
        size_name = "big" if size == 0.06 else "small"
    if z is None:
        z = size / 2 + size * level if kind == "block" else 0.0
    return {"id": oid, "name": name(kind, color, oid, size_name), "kind": kind, "color": color, "size": size,
            "size_name": size_name, "pos": [x, y, z], "yaw": yaw, "level": level, "supports": list(supports),
            "covered_by": None}


def state(*records: dict) -> dict:
    return {"objects": sorted(records, key=lambda r: r["id"])}


def stack_at(start_id: int, colors, x: float, y: float, yaw: float = 0.0, size_name: str = "small") -> list[dict]:
    """Records of a stack (bottom first) of blocks with the given colours at (x, y)."""
    out = []
    for level, color in enumerate(colors):
        oid = start_id + level
        out.append(rec(oid, "block", color, x, y, level, yaw, size_name=size_name,
                       supports=(oid - 1,) if level else ()))
    return out


def ring(start_id: int, colors, cx: float, cy: float, radius: float, phase: float = 0.0) -> list[dict]:
    n = len(colors)
    return [rec(start_id + k, "block", c, cx + radius * math.cos(phase + 2 * math.pi * k / n),
                cy + radius * math.sin(phase + 2 * math.pi * k / n)) for k, c in enumerate(colors)]
