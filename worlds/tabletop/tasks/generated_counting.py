"""DAHLIA's generated counting tasks (Fig. 3, right column): G6 groups, G7 odd counts, G8 majority colour."""

from __future__ import annotations

import itertools

from .. import frame
from .base import Episode, Score, Tally, Task
from .goals import in_zone, records, score_stack, score_untouched, yaw_aligned
from .matching import matched_count
from .scene import build
from . import skills

ZONE_COLORS = frame.ZONE_COLORS


def group_sizes(n: int, num: int) -> list[int]:
    """Groups of `num` and one smaller remainder group, largest first."""
    sizes = [num] * (n // num)
    if n % num:
        sizes.append(n % num)
    return sizes


class GroupsInZones(Task):
    """G6: "Divide the blocks into groups of [NUM] and stack each group (also including the group with
    block number less than [NUM]) in a different zone." Zones: exactly one per group (originals used
    random target poses instead of zones; see spec notes)."""

    name, family = "G6", "generated"
    template = ("Divide the blocks into groups of {NUM} and stack each group (also including the group with block "
                "number less than {NUM}) in a different zone.")

    def generate(self, seed: int) -> Episode:
        def draw(b):
            num = b.rng.randint(2, 3)
            n = b.rng.choice([k for k in range(num + 1, 3 * num + 1) if k % num])
            for c in b.rng.sample(ZONE_COLORS, len(group_sizes(n, num))):
                b.add("zone", c, frame.ZONE_SIZE)
            for _ in range(n):
                b.add("block", b.rng.choice(frame.BLOCK_COLORS), frame.SMALL_BLOCK, "small")
            return {"NUM": num}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        blocks, zones = records(final, "block"), records(final, "zone")
        sizes = group_sizes(len(blocks), params["NUM"])
        best = 0
        # Which zone holds which group is free: take the best assignment of group sizes to zones.
        for order in sorted(set(itertools.permutations(sizes + [0] * (len(zones) - len(sizes))))):
            slots = [(z, level) for z, size in zip(zones, order) for level in range(size)]
            met = matched_count(blocks, slots, lambda b, s: b["level"] == s[1] and in_zone(b, s[0])
                                and yaw_aligned(b, s[0]["yaw"]))
            best = max(best, met)
        tally = Tally()
        tally.add(best, len(blocks), "grouped stacks")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        blocks, zones = skills.find(api, "block"), skills.find(api, "zone")
        num = params["NUM"]
        for zone, start in zip(zones, range(0, len(blocks), num)):
            skills.stack(api, blocks[start:start + num], zone)


def odd_target(count: int) -> int:
    """The maximal odd number not above `count`."""
    return count if count % 2 else count - 1


class MaximalOdd(Task):
    """G7: "Place the maximal odd number of blocks of the same color in each correspondingly colored zone."
    Per zone colour: that many of its blocks in the zone (goals one by one) and no more (one goal)."""

    name, family = "G7", "generated"
    template = "Place the maximal odd number of blocks of the same color in each correspondingly colored zone."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            colors = b.rng.sample(frame.BLOCK_COLORS, 5)
            zoned = colors[:b.rng.randint(2, 3)]
            for c in zoned:
                b.add("zone", c, frame.ZONE_SIZE)
            for c in zoned:
                for _ in range(b.rng.randint(2, 5)):
                    b.add("block", c, frame.SMALL_BLOCK, "small")
            for c in colors[3:3 + b.rng.randint(0, 2)]:
                b.add("block", c, frame.SMALL_BLOCK, "small")
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        tally = Tally()
        for zone in records(final, "zone"):
            mine = records(final, "block", zone["color"])
            target = odd_target(len(mine))
            inside = sum(1 for r in mine if in_zone(r, zone))
            tally.add(min(inside, target), target, f"{zone['color']} blocks in zone")
            tally.add(int(inside <= target), 1, f"no more than {target} {zone['color']} blocks in zone")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        for zone in skills.find(api, "zone"):
            mine = skills.find(api, "block", skills.parse(zone)["color"])
            skills.stack(api, mine[:odd_target(len(mine))], zone)


class MajorityColour(Task):
    """G8: "Stack blocks of the same color that has the largest quantity in the zone." The others stay put."""

    name, family = "G8", "generated"
    template = "Stack blocks of the same color that has the largest quantity in the zone."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            colors = b.rng.sample(frame.BLOCK_COLORS, b.rng.randint(2, 3))
            b.add("zone", b.rng.choice(ZONE_COLORS), frame.ZONE_SIZE)
            top = b.rng.randint(3, 5)
            counts = [top] + sorted(b.rng.sample(range(1, top), len(colors) - 1), reverse=True)
            for c, k in zip(colors, counts):
                for _ in range(k):
                    b.add("block", c, frame.SMALL_BLOCK, "small")
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    @staticmethod
    def majority(colours: list[str]) -> str:
        return max(sorted(set(colours)), key=colours.count)

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        colour = self.majority([r["color"] for r in records(initial, "block")])
        tally = Tally()
        score_stack(tally, records(final, "block", colour), records(final, "zone")[0], "majority stack")
        score_untouched(tally, initial, final, [r["id"] for r in records(initial, "block") if r["color"] != colour],
                        "others untouched")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        blocks = skills.find(api, "block")
        colour = self.majority([skills.parse(n)["color"] for n in blocks])
        skills.stack(api, [n for n in blocks if skills.parse(n)["color"] == colour], skills.find(api, "zone")[0])
