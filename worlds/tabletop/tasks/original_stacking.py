"""LoHoRavens' original stacking tasks A, B, C, D, E and J (DAHLIA Fig. 3, left column).

Each stack is scored level by level with a one-to-one assignment between blocks
and levels (a block beside the stack never counts as stacked); "only"/"exactly"
tasks also require every other block to stay where it started.
"""

from __future__ import annotations

from .. import frame
from .base import Episode, Score, Tally, Task
from .goals import by_id, in_zone, records, score_stack, score_untouched, yaw_aligned
from .matching import matched_count
from .scene import Crowded, build
from . import skills

ZONE_COLORS = frame.ZONE_COLORS
CLOTH_RATE = 0.3


def _zone(state: dict, color: str) -> dict:
    return records(state, "zone", color)[0]


def _maybe_cloth(b, blocks, rate: float = CLOTH_RATE) -> None:
    """With probability `rate`, drape a cloth over one block (DAHLIA's occlusion perturbation)."""
    if blocks and b.rng.random() < rate:
        b.cover_with_cloth(b.rng.choice(blocks))


class StackAllInZone(Task):
    """A: "Stack all blocks in the [COLOR] zone." 2-5 uniquely coloured blocks, a distractor zone."""

    name, family = "A", "original"
    template = "Stack all blocks in the {COLOR} zone."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            target, distractor = b.rng.sample(ZONE_COLORS, 2)
            b.add("zone", target, frame.ZONE_SIZE)
            b.add("zone", distractor, frame.ZONE_SIZE)
            colors = b.rng.sample(frame.BLOCK_COLORS, b.rng.randint(2, 5))
            blocks = [b.add("block", c, frame.SMALL_BLOCK, "small", reserve=0.05) for c in colors]
            _maybe_cloth(b, blocks)
            return {"COLOR": target}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        tally = Tally()
        score_stack(tally, records(final, "block"), _zone(final, params["COLOR"]), "stack in zone")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        skills.reveal(api)
        zone = skills.find(api, "zone", params["COLOR"])[0]
        skills.stack(api, skills.find(api, "block"), zone)


class StackBySize(Task):
    """B: big blocks stacked in zone COLOR1, small blocks in zone COLOR2; one distractor zone."""

    name, family = "B", "original"
    template = "Stack blocks of the same size in the {COLOR1} zone and {COLOR2} zone respectively."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            c1, c2, c3 = b.rng.sample(ZONE_COLORS, 3)
            for c in (c1, c2, c3):
                b.add("zone", c, frame.ZONE_SIZE)
            blocks = [b.add("block", b.rng.choice(frame.BLOCK_COLORS), frame.BIG_BLOCK, "big", reserve=0.05)
                      for _ in range(b.rng.randint(1, 4))]
            blocks += [b.add("block", b.rng.choice(frame.BLOCK_COLORS), frame.SMALL_BLOCK, "small", reserve=0.05)
                       for _ in range(b.rng.randint(1, 4))]
            _maybe_cloth(b, blocks)
            return {"COLOR1": c1, "COLOR2": c2}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        tally = Tally()
        score_stack(tally, records(final, "block", size_name="big"), _zone(final, params["COLOR1"]), "big stack")
        score_stack(tally, records(final, "block", size_name="small"), _zone(final, params["COLOR2"]), "small stack")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        skills.reveal(api)
        skills.stack(api, skills.find(api, "block", size="big"), skills.find(api, "zone", params["COLOR1"])[0])
        skills.stack(api, skills.find(api, "block", size="small"), skills.find(api, "zone", params["COLOR2"])[0])


# LoHoRavens' StackBlockOfSameColor: block count by number of colours; colours dealt round-robin.
C_BLOCK_COUNTS = {1: (2, 3), 2: (4, 6), 3: (6, 9)}


class StackByColour(Task):
    """C: each colour's blocks stacked in the zone of that colour (LoHoRavens StackBlockOfSameColor):
    1-3 colours with zones (at most 3 blocks each), 0-1 distractor zones, 0-2 distractor blocks."""

    name, family = "C", "original"
    template = "Stack all the blocks of the same color together in the same colored zone."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            colors = b.rng.sample(frame.BLOCK_COLORS, 6)
            n_colors = b.rng.randint(1, 3)
            zoned, spare = colors[:n_colors], colors[3:]
            for c in zoned + spare[:b.rng.randint(0, 1)]:
                b.add("zone", c, frame.ZONE_SIZE)
            n_blocks = b.rng.randint(*C_BLOCK_COUNTS[n_colors])
            blocks = [b.add("block", zoned[i % n_colors], frame.SMALL_BLOCK, "small", reserve=0.05)
                      for i in range(n_blocks)]
            blocks += [b.add("block", c, frame.SMALL_BLOCK, "small", reserve=0.05)
                       for c in spare[1:1 + b.rng.randint(0, 2)]]
            _maybe_cloth(b, blocks)
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        tally = Tally()
        for zone in records(final, "zone"):
            score_stack(tally, records(final, "block", zone["color"]), zone, f"{zone['color']} stack")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        skills.reveal(api)
        for zone in skills.find(api, "zone"):
            skills.stack(api, skills.find(api, "block", skills.parse(zone)["color"]), zone)


SIZE_WORDS = {"bigger": "big", "smaller": "small"}
COLOR_TYPES = {"warm": frame.WARM_COLORS, "cool": frame.COOL_COLORS}


class StackSelected(Task):
    """D: only the blocks of one size and colour type stacked in the zone; the others untouched."""

    name, family = "D", "original"
    template = "Stack only the {SIZE} blocks of {COLOR_TYPE} color in the {COLOR} zone."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            size_word = b.rng.choice(sorted(SIZE_WORDS))
            color_type = b.rng.choice(sorted(COLOR_TYPES))
            zone_color = b.rng.choice(ZONE_COLORS)
            b.add("zone", zone_color, frame.ZONE_SIZE)
            palette = [c for c in frame.WARM_COLORS + frame.COOL_COLORS if c in frame.BLOCK_COLORS]
            specs = [(b.rng.choice(palette), b.rng.choice(("small", "big"))) for _ in range(b.rng.randint(4, 7))]
            chosen = [s for s in specs if s[1] == SIZE_WORDS[size_word] and s[0] in COLOR_TYPES[color_type]]
            if not chosen or len(chosen) == len(specs):
                specs[0] = (b.rng.choice([c for c in palette if c in COLOR_TYPES[color_type]]), SIZE_WORDS[size_word])
                specs[-1] = (b.rng.choice([c for c in palette if c not in COLOR_TYPES[color_type]]), specs[-1][1])
            for color, size in specs:
                b.add("block", color, frame.BIG_BLOCK if size == "big" else frame.SMALL_BLOCK, size, reserve=0.05)
            return {"SIZE": size_word, "COLOR_TYPE": color_type, "COLOR": zone_color}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    @staticmethod
    def selected(rec: dict, params: dict) -> bool:
        return rec["size_name"] == SIZE_WORDS[params["SIZE"]] and rec["color"] in COLOR_TYPES[params["COLOR_TYPE"]]

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        tally = Tally()
        chosen = [r for r in records(final, "block") if self.selected(r, params)]
        score_stack(tally, chosen, _zone(final, params["COLOR"]), "selected stack")
        others = [r["id"] for r in records(initial, "block") if not self.selected(r, params)]
        score_untouched(tally, initial, final, others, "others untouched")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        blocks = [n for n in skills.find(api, "block", size=SIZE_WORDS[params["SIZE"]])
                  if skills.parse(n)["color"] in COLOR_TYPES[params["COLOR_TYPE"]]]
        skills.stack(api, blocks, skills.find(api, "zone", params["COLOR"])[0])


# REL_POS -> (axis index, sign of (block - reference) that qualifies, POS_TYPE word)
RELATIONS = {"left": (1, -1.0, "Y"), "right": (1, 1.0, "Y"), "front": (0, 1.0, "X"), "rear": (0, -1.0, "X")}
RELATIVE_THRESHOLD = 0.05
AMBIGUITY_BAND = 0.015  # generated blocks keep this far from the threshold


def qualifies(block_pos, ref_pos, rel: str) -> bool:
    axis, sign, _ = RELATIONS[rel]
    return sign * (block_pos[axis] - ref_pos[axis]) > RELATIVE_THRESHOLD


class StackRelative(Task):
    """E: the blocks on one side of a reference block (farther than 0.05 along that axis) stacked in a zone."""

    name, family = "E", "original"
    template = ("Stack all the blocks, which are to the {REL_POS} of the {COLOR1} block with {POS_TYPE} "
                "distance larger than 0.05 unit, in the {COLOR2} zone.")

    def generate(self, seed: int) -> Episode:
        def draw(b):
            rel = b.rng.choice(sorted(RELATIONS))
            axis, sign, _ = RELATIONS[rel]
            colors = b.rng.sample(frame.BLOCK_COLORS, 6)
            zone_color = b.rng.choice(ZONE_COLORS)
            b.add("zone", zone_color, frame.ZONE_SIZE)
            ref = b.add("block", colors[0], frame.SMALL_BLOCK, "small", region=(0.4, -0.25, 0.6, 0.25))
            others = [b.add("block", c, frame.SMALL_BLOCK, "small") for c in colors[1:b.rng.randint(4, 6)]]
            gaps = [sign * ((o.x, o.y)[axis] - (ref.x, ref.y)[axis]) for o in others]
            if not any(g > RELATIVE_THRESHOLD for g in gaps) or any(abs(g - RELATIVE_THRESHOLD) < AMBIGUITY_BAND for g in gaps):
                raise Crowded("ambiguous")
            return {"REL_POS": rel, "COLOR1": ref.color, "POS_TYPE": RELATIONS[rel][2], "COLOR2": zone_color}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        ref = records(initial, "block", params["COLOR1"])[0]
        start = by_id(initial)
        chosen_ids = [r["id"] for r in records(initial, "block") if r["id"] != ref["id"]
                      and qualifies(r["pos"], ref["pos"], params["REL_POS"])]
        tally = Tally()
        score_stack(tally, [r for r in records(final, "block") if r["id"] in chosen_ids],
                    _zone(final, params["COLOR2"]), "qualifying stack")
        score_untouched(tally, initial, final, [i for i in start if start[i]["kind"] == "block" and i not in chosen_ids],
                        "others untouched")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        ref = skills.find(api, "block", params["COLOR1"])[0]
        ref_pos = api.get_obj_pos(ref)[0]
        blocks = [n for n in skills.find(api, "block") if n != ref
                  and qualifies(api.get_obj_pos(n)[0], ref_pos, params["REL_POS"])]
        skills.stack(api, blocks, skills.find(api, "zone", params["COLOR2"])[0])


class StackAlternating(Task):
    """J: one stack in zone COLOR1 alternating two colours, COLOR2 at the bottom (even levels).
    LoHoRavens StackBlocksWithAlternateColor: five blocks, three of COLOR2 and two of the other."""

    name, family = "J", "original"
    template = "Stack blocks with alternate colors on the {COLOR1} zone, starting with the {COLOR2} color."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            zone_color = b.rng.choice(ZONE_COLORS)
            start, other = b.rng.sample(frame.BLOCK_COLORS, 2)
            b.add("zone", zone_color, frame.ZONE_SIZE)
            for c in [start, other, start, other, start]:
                b.add("block", c, frame.SMALL_BLOCK, "small")
            return {"COLOR1": zone_color, "COLOR2": start}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        zone = _zone(final, params["COLOR1"])
        blocks = records(final, "block")
        levels = list(range(len(blocks)))

        def fits(b, level):
            colour_ok = (b["color"] == params["COLOR2"]) == (level % 2 == 0)
            return colour_ok and b["level"] == level and in_zone(b, zone) and yaw_aligned(b, zone["yaw"])
        tally = Tally()
        tally.add(matched_count(blocks, levels, fits), len(levels), "alternating stack")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        first = skills.find(api, "block", params["COLOR2"])
        second = [n for n in skills.find(api, "block") if n not in first]
        order = [n for pair in zip(first, second) for n in pair] + first[len(second):] + second[len(first):]
        skills.stack(api, order, skills.find(api, "zone", params["COLOR1"])[0])
