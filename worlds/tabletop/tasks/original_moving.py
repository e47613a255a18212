"""LoHoRavens' original moving tasks F, G (areas) and H, I (bowls) (DAHLIA Fig. 3, left column)."""

from __future__ import annotations

import itertools

from .. import frame
from .base import Episode, Score, Tally, Task
from .goals import area_of, by_id, in_area, in_bowl, records
from .matching import matched_count
from .scene import Crowded, build
from . import skills

AREA_NAMES = tuple(sorted(frame.AREAS))
BASKET_RATE = 0.3


def _area_of_point(x: float, y: float) -> str | None:
    for name in AREA_NAMES:
        x0, y0, x1, y1 = frame.AREAS[name]
        if x0 <= x < x1 and y0 <= y < y1:
            return name
    return None


def _inner(area: tuple[float, float, float, float], margin: float = 0.01) -> list[float]:
    return [area[0] + margin, area[1] + margin, area[2] - margin, area[3] - margin]


class MoveArea(Task):
    """F: "Move all the blocks in the [POS1] area to [POS2] area." Blocks spread over the quadrants.

    Scored per block that started in POS1 (hidden ones included): its centre must end in
    POS2 enlarged 1.2x about its centre, as LoHoRavens checks.
    """

    name, family = "F", "original"
    template = "Move all the blocks in the {POS1} area to {POS2} area."
    sizes = ("small",)

    def generate(self, seed: int) -> Episode:
        def draw(b):
            pos1, pos2 = b.rng.sample(AREA_NAMES, 2)
            n = b.rng.randint(4, 8)
            chosen_size = b.rng.choice(self.sizes)
            placed = []
            if b.rng.random() < BASKET_RATE:
                hidden = [("block", b.rng.choice(frame.BLOCK_COLORS), frame.SMALL_BLOCK, "small")
                          for _ in range(b.rng.randint(1, 2))]
                placed += b.add_basket_over(hidden, region=_inner(frame.AREAS[b.rng.choice(AREA_NAMES)], 0.07))
            for i in range(n):
                size = chosen_size if i == 0 else b.rng.choice(self.sizes)
                area = pos1 if i == 0 else b.rng.choice(AREA_NAMES)
                edge = frame.BIG_BLOCK if size == "big" else frame.SMALL_BLOCK
                placed.append(b.add("block", b.rng.choice(frame.BLOCK_COLORS), edge, size,
                                    region=_inner(frame.AREAS[area], 0.03)))
            if any(_area_of_point(o.x, o.y) is None for o in placed):
                raise Crowded("on an area border")
            params = {"POS1": pos1, "POS2": pos2}
            if len(self.sizes) > 1:
                params["SIZE"] = chosen_size
            return params
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template.format(**params), params, tuple(objects))

    def _movers(self, state: dict, params: dict) -> list[dict]:
        return [r for r in records(state, "block", size_name=params.get("SIZE"))
                if _area_of_point(*r["pos"][:2]) == params["POS1"]]

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        end = by_id(final)
        movers = [end[r["id"]] for r in self._movers(initial, params)]
        tally = Tally()
        tally.add(sum(1 for r in movers if in_area(r, area_of(params["POS2"]))), len(movers), "moved into POS2")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        skills.reveal(api)
        target = _inner(frame.AREAS[params["POS2"]], 0.02)
        for block in skills.find(api, "block", size=params.get("SIZE")):
            if _area_of_point(*skills.xy(api, block)) == params["POS1"]:
                skills.move_into_area(api, block, target)


class MoveSizeArea(MoveArea):
    """G: "Move all the [SIZE] blocks in the [POS1] area to [POS2] area." As F, two sizes."""

    name = "G"
    template = "Move all the {SIZE} blocks in the {POS1} area to {POS2} area."
    sizes = ("small", "big")


class BowlsMatching(Task):
    """H: "Put the blocks in the bowls with matching colors." 2-3 bowls, a block per bowl colour, distractors."""

    name, family = "H", "original"
    template = "Put the blocks in the bowls with matching colors."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            colors = b.rng.sample(frame.BLOCK_COLORS, 6)
            matched = colors[:b.rng.randint(2, 3)]
            for c in matched + colors[3:3 + b.rng.randint(0, 1)]:
                b.add("bowl", c, frame.BOWL_SIZE)
            blocks = [b.add("block", c, frame.SMALL_BLOCK, "small") for c in matched]
            for c in colors[4:4 + b.rng.randint(0, 2)]:
                blocks.append(b.add("block", c, frame.SMALL_BLOCK, "small"))
            if b.rng.random() < BASKET_RATE:
                b.add_basket_over([("block", colors[0], frame.SMALL_BLOCK, "small")])
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        bowls = records(final, "bowl")
        colours = {b["color"] for b in bowls}
        tally = Tally()
        for block in records(final, "block"):
            if block["color"] in colours:
                ok = any(in_bowl(block, bowl) for bowl in bowls if bowl["color"] == block["color"])
                tally.add(int(ok), 1, f"{block['name']} in its bowl")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        skills.reveal(api)
        for block in skills.find(api, "block"):
            bowls = skills.find(api, "bowl", skills.parse(block)["color"])
            if bowls:
                skills.place(api, block, bowls[0], lambda b=bowls[0]: skills.xy(api, b))


class BowlsMismatching(Task):
    """I: "Put the blocks in the bowls with mismatching colors." Blocks, their colours' bowls, distractor bowls.

    One-to-one: each bowl counts at most one block, so every block needs a bowl of its own.
    """

    name, family = "I", "original"
    template = "Put the blocks in the bowls with mismatching colors."

    def generate(self, seed: int) -> Episode:
        def draw(b):
            colors = b.rng.sample(frame.BLOCK_COLORS, 5)
            used = colors[:b.rng.randint(2, 3)]
            for c in used + colors[3:3 + b.rng.randint(1, 2)]:
                b.add("bowl", c, frame.BOWL_SIZE)
            for c in used:
                b.add("block", c, frame.SMALL_BLOCK, "small")
            return {}
        objects, params = build(seed, self.name, draw)
        return Episode(self.name, seed, self.template, params, tuple(objects))

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        blocks, bowls = records(final, "block"), records(final, "bowl")
        met = matched_count(blocks, bowls, lambda k, w: k["color"] != w["color"] and in_bowl(k, w))
        tally = Tally()
        tally.add(met, len(blocks), "blocks in mismatching bowls")
        return tally.score()

    def oracle(self, api, params: dict) -> None:
        blocks, bowls = skills.find(api, "block"), skills.find(api, "bowl")
        colour = {n: skills.parse(n)["color"] for n in blocks + bowls}
        # The first injective assignment (in name order) that gives no block its own colour.
        for chosen in itertools.permutations(bowls, len(blocks)):
            if all(colour[k] != colour[w] for k, w in zip(blocks, chosen)):
                break
        else:
            return
        for block, bowl in zip(blocks, chosen):
            skills.place(api, block, bowl, lambda w=bowl: skills.xy(api, w))
