"""DAHLIA's generated circle tasks (Fig. 3, right column): G3, G4 (alternating rings), G5 (concentric rings).

A ring is scored without fixing its phase or radius: each ring block in turn
proposes (phase, radius) from its own position, the n slots evenly spaced on that
circle get alternating colours, and the best one-to-one match over proposals is
the goals met. Radii must keep neighbouring blocks apart (the "suitable radius").
"""

from __future__ import annotations

import math

from .. import frame
from .base import Episode, Score, Tally, Task
from .goals import in_zone, records
from .matching import matched_count
from .scene import build
from . import skills

RING_TOLERANCE = 0.015
ZONE_COLORS = frame.ZONE_COLORS


def min_radius(n: int, edge: float = frame.SMALL_BLOCK) -> float:
    """Smallest radius at which n evenly spaced blocks do not touch."""
    return edge / (2.0 * math.sin(math.pi / n)) if n > 1 else 0.0


def ring_slots(cx: float, cy: float, radius: float, phase: float, n: int) -> list[tuple[float, float, int]]:
    return [(cx + radius * math.cos(phase + 2 * math.pi * k / n), cy + radius * math.sin(phase + 2 * math.pi * k / n), k)
            for k in range(n)]


def best_ring(blocks: list[dict], centre: tuple[float, float], n: int, colour_of_slot) -> tuple[int, float]:
    """Max goals met over the rings proposed by the blocks; returns (met, radius of the best ring)."""
    best, best_radius = 0, 0.0
    for b in blocks:
        dx, dy = b["pos"][0] - centre[0], b["pos"][1] - centre[1]
        radius = math.hypot(dx, dy)
        if radius < min_radius(n) - RING_TOLERANCE:
            continue
        phase = math.atan2(dy, dx)
        for flip in (0, 1):
            slots = ring_slots(centre[0], centre[1], radius, phase, n)
            met = matched_count(blocks, slots, lambda blk, s: blk["level"] == 0 and blk["color"] == colour_of_slot(s[2] + flip)
                                and math.dist(blk["pos"][:2], s[:2]) <= RING_TOLERANCE)
            if met > best:
                best, best_radius = met, radius
    return best, best_radius


class AlternatingCircle(Task):
    """G3: "Construct a circle with suitable radius with alternating [COLOR1] and [COLOR2] blocks in the zone."
    Originals: 10 blocks, r = 0.1; the zone here is 0.26 wide so the circle fits inside it."""

    name, family = "G3", "generated"
    template = "Construct a circle with suitable radius with alternating {COLOR1} and {COLOR2} blocks in the zone."
    count = 10
    radius = 0.1
    zone_size = 0.26

    def generate(self, seed: int) -> Episode:
        def draw(b):
            c1, c2, *others = b.rng.sample(frame.BLOCK_COLORS, 4)
            self._centre_object(b)
            for c in [c1, c2] * (self.count // 2):
                b.add("block", c, frame.SMALL_BLOCK, "small", gap=0.01)
            for c in others[:b.rng.randint(0, 2)]:
                b.add("block", c, frame.SMALL_BLOCK, "small", gap=0.01)
            return {"COLOR1": c1, "COLOR2": c2}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def _centre_object(self, b) -> None:
        b.add("zone", b.rng.choice(ZONE_COLORS), self.zone_size, region=(0.45, -0.3, 0.55, 0.3),
              spacing=self.radius + 0.04)

    def _centre(self, state: dict) -> tuple[tuple[float, float], dict | None]:
        zone = records(state, "zone")[0]
        return tuple(zone["pos"][:2]), zone

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        centre, zone = self._centre(final)
        colours = (params["COLOR1"], params["COLOR2"])
        blocks = [r for r in records(final, "block") if r["color"] in colours]
        met, _ = best_ring(blocks, centre, len(blocks), lambda k: colours[k % 2])
        tally = Tally()
        tally.add(met, len(blocks), "alternating circle")
        if zone is not None:
            tally.add(sum(1 for r in blocks if in_zone(r, zone)), len(blocks), "inside the zone")
        return tally.score()

    def _centre_name(self, api) -> str:
        return skills.find(api, "zone")[0]

    def oracle(self, api, params: dict) -> None:
        cx, cy, _ = api.get_obj_pos(self._centre_name(api))[0]
        first = skills.find(api, "block", params["COLOR1"])
        second = skills.find(api, "block", params["COLOR2"])
        order = [n for pair in zip(first, second) for n in pair]
        for block, (x, y, _) in zip(order, ring_slots(cx, cy, self.radius, 0.0, len(order))):
            skills.place(api, block, [x, y, 0.02], (x, y), frame.SMALL_BLOCK / 2)


class CircleAroundBall(AlternatingCircle):
    """G4: the alternating circle centred on the ball (originals: 8 blocks, r = 0.15)."""

    name = "G4"
    template = "Construct a circle with suitable radius with alternating {COLOR1} and {COLOR2} blocks around the ball."
    count = 8
    radius = 0.15

    def _centre_object(self, b) -> None:
        b.add("ball", "white", frame.BALL_SIZE, region=(0.5, -0.3, 0.5, 0.3), spacing=self.radius + 0.04)

    def _centre(self, state: dict):
        return tuple(records(state, "ball")[0]["pos"][:2]), None

    def _centre_name(self, api) -> str:
        return skills.find(api, "ball")[0]


INNER_RADIUS, OUTER_RADIUS = 0.07, 0.15


class ConcentricCircles(Task):
    """G5: "Construct two concentric circles in the zone using [NUM] [COLOR1] and [NUM + 4] [COLOR2] blocks."
    Inner ring COLOR1, outer ring COLOR2, both centred on the zone (originals r = 0.1 and 0.2; here
    0.07 and 0.15 fit the table), the outer ring at least a block wider than the inner."""

    name, family = "G5", "generated"
    template = "Construct two concentric circles in the zone using {NUM} {COLOR1} and {NUM_PLUS_4} {COLOR2} blocks."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            num = b.rng.randint(3, 4)
            c1, c2 = b.rng.sample(frame.BLOCK_COLORS, 2)
            b.add("zone", b.rng.choice(ZONE_COLORS), 0.34, yaw=0.0, region=(0.5, -0.25, 0.5, 0.25),
                  spacing=OUTER_RADIUS + 0.04)
            for c in [c1] * num + [c2] * (num + 4):
                b.add("block", c, frame.SMALL_BLOCK, "small", gap=0.01)
            return {"NUM": num, "COLOR1": c1, "NUM_PLUS_4": num + 4, "COLOR2": c2}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        zone = records(final, "zone")[0]
        centre = tuple(zone["pos"][:2])
        inner = records(final, "block", params["COLOR1"])
        outer = records(final, "block", params["COLOR2"])
        met_in, r_in = best_ring(inner, centre, len(inner), lambda k: params["COLOR1"])
        met_out, r_out = best_ring(outer, centre, len(outer), lambda k: params["COLOR2"])
        tally = Tally()
        tally.add(met_in, len(inner), "inner circle")
        tally.add(met_out, len(outer), "outer circle")
        tally.add(int(r_out - r_in >= frame.SMALL_BLOCK), 1, "outer ring outside the inner")
        blocks = inner + outer
        tally.add(sum(1 for r in blocks if in_zone(r, zone)), len(blocks), "inside the zone")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        cx, cy, _ = api.get_obj_pos(skills.find(api, "zone")[0])[0]
        for colour, radius in ((params["COLOR1"], INNER_RADIUS), (params["COLOR2"], OUTER_RADIUS)):
            blocks = skills.find(api, "block", colour)
            for block, (x, y, _) in zip(blocks, ring_slots(cx, cy, radius, 0.0, len(blocks))):
                skills.place(api, block, [x, y, 0.02], (x, y), frame.SMALL_BLOCK / 2)
