"""DAHLIA's generated structure tasks (Fig. 3, right column): G1 pyramid, G2 cube, G9 line, G10 fixtures.

Slots are defined in the frame of what they refer to (the zone, the pair of zones,
each fixture); a block fills a slot when it is at the slot's level within
SLOT_TOLERANCE of its centre, and blocks and slots are matched one-to-one.
"""

from __future__ import annotations

import itertools
import math

from .. import frame
from ..objects import TableObject, fixture_slots
from .base import Episode, Score, Tally, Task
from .goals import local, records, yaw_aligned
from .matching import matched_count
from .scene import Crowded, build
from . import skills

SLOT_TOLERANCE = 0.015  # m: about a third of a small block; slots are 0.042-0.08 apart
PITCH = frame.SMALL_BLOCK + 0.002  # neighbouring blocks of a structure leave a 2 mm gap
ZONE_COLORS = frame.ZONE_COLORS


def pyramid_slots() -> list[tuple[float, float, int]]:
    """G1's 9-4-1 pyramid in the zone frame: (x, y, level)."""
    base = [(i * PITCH, j * PITCH, 0) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    middle = [(i * PITCH / 2, j * PITCH / 2, 1) for i in (-1, 1) for j in (-1, 1)]
    return base + middle + [(0.0, 0.0, 2)]


def cube_slots() -> list[tuple[float, float, int]]:
    """G2's 2x2x2 cube in the zone frame."""
    return [(i * PITCH / 2, j * PITCH / 2, level) for level in (0, 1) for i in (-1, 1) for j in (-1, 1)]


def score_structure(tally: Tally, blocks: list[dict], zone: dict, slots, label: str) -> None:
    def fits(block, slot):
        lx, ly = local(block, zone)
        return (block["level"] == slot[2] and math.hypot(lx - slot[0], ly - slot[1]) <= SLOT_TOLERANCE
                and yaw_aligned(block, zone["yaw"]))
    tally.add(matched_count(blocks, slots, fits), len(slots), label)


class ZoneStructure(Task):
    """A structure of same-colour blocks built in the zone, level by level."""

    family = "generated"
    slots = staticmethod(pyramid_slots)

    def generate(self, seed: int) -> Episode:
        def draw(b):
            color, *others = b.rng.sample(frame.BLOCK_COLORS, 3)
            b.add("zone", b.rng.choice(ZONE_COLORS), frame.ZONE_SIZE, spacing=0.11)
            for _ in range(len(self.slots())):
                b.add("block", color, frame.SMALL_BLOCK, "small", gap=0.01)
            for c in others[:b.rng.randint(0, 2)]:
                b.add("block", c, frame.SMALL_BLOCK, "small", gap=0.01)
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    @staticmethod
    def _majority(blocks_by_color: dict) -> str:
        return max(sorted(blocks_by_color), key=lambda c: len(blocks_by_color[c]))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        blocks = records(final, "block")
        counts = {}
        for r in blocks:
            counts.setdefault(r["color"], []).append(r)
        color = self._majority(counts)
        tally = Tally()
        score_structure(tally, counts[color], records(final, "zone")[0], self.slots(), self.name)
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        by_color = {}
        for n in skills.find(api, "block"):
            by_color.setdefault(skills.parse(n)["color"], []).append(n)
        blocks = by_color[self._majority(by_color)]
        zone = skills.find(api, "zone")[0]
        for block, (lx, ly, level) in zip(blocks, self.slots()):
            pose = skills.pose_in_frame(zone, api, lx, ly)
            skills.place(api, block, pose, pose[0][:2], frame.SMALL_BLOCK * (level + 0.5))


class Pyramid(ZoneStructure):
    """G1: "Construct a 9-4-1 rectangular pyramid structure in the zone using 14 blocks of the same color." """

    name = "G1"
    template = "Construct a 9-4-1 rectangular pyramid structure in the zone using 14 blocks of the same color."
    slots = staticmethod(pyramid_slots)


class Cube(ZoneStructure):
    """G2: "Construct a 2*2*2 cube structure in the zone using 8 blocks of the same color." """

    name = "G2"
    template = "Construct a 2*2*2 cube structure in the zone using 8 blocks of the same color."
    slots = staticmethod(cube_slots)


LINE_PITCH = 2.0 * frame.SMALL_BLOCK  # edge gap = one block size


def line_slots(z1: dict, z2: dict, n: int) -> list[tuple[float, float]]:
    """G9: n slots on the perpendicular bisector of the zone centres, centred on their midpoint."""
    (x1, y1), (x2, y2) = z1["pos"][:2], z2["pos"][:2]
    mx, my = (x1 + x2) / 2.0, (y1 + y2) / 2.0
    d = math.hypot(x2 - x1, y2 - y1)
    ux, uy = -(y2 - y1) / d, (x2 - x1) / d
    return [(mx + (k - (n - 1) / 2.0) * LINE_PITCH * ux, my + (k - (n - 1) / 2.0) * LINE_PITCH * uy) for k in range(n)]


class BisectorLine(Task):
    """G9: all blocks evenly on the bisector between two symmetric zones, edge gaps of one block size,
    the row centred on the line joining the zone centres."""

    name, family = "G9", "generated"
    template = ("Arrange all blocks on the zone bisector line between two symmetrically placed zones evenly on the "
                "tabletop, and the gap between two adjacent blocks' edges should be near the block size, and the "
                "line connecting the center of the zones also bisects these blocks.")

    def generate(self, seed: int) -> Episode:
        def draw(b):
            n = b.rng.randint(3, 5)
            half_row = (n - 1) / 2.0 * LINE_PITCH + 0.03
            mx, my = b.rng.uniform(0.42, 0.58), b.rng.uniform(-0.25, 0.25)
            angle = b.rng.uniform(0.0, math.pi)
            d = b.rng.uniform(0.12, 0.17)
            ux, uy = math.cos(angle), math.sin(angle)  # zone axis; the row runs perpendicular to it
            ends = [(mx + s * half_row * -uy, my + s * half_row * ux) for s in (-1, 1)]
            if not all(frame.on_table(x, y, margin=0.02) for x, y in ends):
                raise Crowded("row off the table")
            colors = b.rng.sample(ZONE_COLORS, 2)
            yaw = b.rng.uniform(0.0, math.pi / 2)
            for s, c in zip((-1, 1), colors):
                b.add("zone", c, frame.ZONE_SIZE, yaw=yaw, at=(mx + s * d * ux, my + s * d * uy))
            for k in range(-2, 3):  # keep the row clear
                if not b.keep_clear(mx - uy * k * half_row / 2, my + ux * k * half_row / 2, 0.045):
                    raise Crowded("row blocked")
            color = b.rng.choice(frame.BLOCK_COLORS)
            for _ in range(n):
                b.add("block", color, frame.SMALL_BLOCK, "small")
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        z1, z2 = records(final, "zone")[:2]
        blocks = records(final, "block")
        slots = line_slots(z1, z2, len(blocks))
        tally = Tally()
        tally.add(matched_count(blocks, slots, lambda b, s: b["level"] == 0 and math.dist(b["pos"][:2], s) <= SLOT_TOLERANCE),
                  len(slots), "blocks on the bisector")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        zones = [{"pos": api.get_obj_pos(z)[0]} for z in skills.find(api, "zone")[:2]]
        blocks = skills.find(api, "block")
        for block, slot in zip(blocks, line_slots(zones[0], zones[1], len(blocks))):
            skills.place(api, block, [slot[0], slot[1], 0.02], slot, frame.SMALL_BLOCK / 2)


class FillFixtures(Task):
    """G10: fill every L-shaped fixture's slots (0,0), (a,0), (0,a) with three blocks of different colours."""

    name, family = "G10", "generated"
    template = ("Each L-shaped fixture can hold three blocks, suppose the block size is (a,a,a), then in fixture's "
                "local coordinate system, the three places that can hold blocks are [(0,0,0),(a,0,0),(0,a,0)]. "
                "Fill in all the fixtures which have random position and rotation with blocks, and make sure in the "
                "end in every fixture there are three blocks with different colors.")

    def generate(self, seed: int) -> Episode:
        def draw(b):
            m = b.rng.randint(1, 3)
            for _ in range(m):
                b.add("fixture", "brown", frame.SMALL_BLOCK)
            colors = [c for _ in range(m) for c in b.rng.sample(frame.BLOCK_COLORS[:5], 3)]
            b.rng.shuffle(colors)
            for c in colors:
                b.add("block", c, frame.SMALL_BLOCK, "small")
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        blocks = records(final, "block")
        tally = Tally()
        for fx in records(final, "fixture"):
            slots = _slots_of(fx)
            near = [[b for b in blocks if b["level"] == 0 and math.dist(b["pos"][:2], s) <= SLOT_TOLERANCE] for s in slots]
            filled, distinct = 0, False
            for choice in itertools.product(*[options + [None] for options in near]):
                used = [c for c in choice if c is not None]
                if len({c["id"] for c in used}) < len(used):
                    continue
                filled = max(filled, len(used))
                distinct = distinct or (len(used) == 3 and len({c["color"] for c in used}) == 3)
            tally.add(filled, 3, f"{fx['name']} slots filled")
            tally.add(int(distinct), 1, f"{fx['name']} colours distinct")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        remaining: dict[str, list[str]] = {}
        for n in skills.find(api, "block"):
            remaining.setdefault(skills.parse(n)["color"], []).append(n)
        for fixture in skills.find(api, "fixture"):
            # Take the three colours with the most blocks left (ties by name): always feasible.
            colours = sorted(remaining, key=lambda c: (-len(remaining[c]), c))[:3]
            a = skills.edge(remaining[colours[0]][0])  # the block size (a, a, a)
            for colour, (lx, ly) in zip(colours, ((0.0, 0.0), (a, 0.0), (0.0, a))):
                block = remaining[colour].pop(0)
                pose = skills.pose_in_frame(fixture, api, lx, ly)
                skills.place(api, block, pose, pose[0][:2], frame.SMALL_BLOCK / 2)
            remaining = {c: v for c, v in remaining.items() if v}


def _slots_of(fx: dict) -> list[tuple[float, float]]:
    obj = TableObject(oid=fx["id"], kind="fixture", color=fx["color"], size=fx["size"],
                      x=fx["pos"][0], y=fx["pos"][1], yaw=fx["yaw"])
    return fixture_slots(obj)
