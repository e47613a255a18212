"""The scripted reporter LMP (DAHLIA Sec. III-D): judges the after-observation against the instruction.

It reads the structured camera view in its request (one JSON object per visible
object; a VLM would read the PNGs attached to the same request) and answers with
the schema of `reference.dahlia_report`. It judges only what it sees: a block under
a cloth or a basket is unknown; a draped cloth (lying on something it cannot see)
is reported as a cover to move away; a basket hides its contents without a trace.
Structures (alternating stacks, grids, circles, lines, fixtures) are judged by eye
with coarse tolerances, so it can be wrong in both directions, as the paper allows.
"""

from __future__ import annotations

import json
import math

from llm_stub.tabletop_tasks import AREAS, COOL, SIZES, WARM, family_of

ZONE_MARGIN = 0.005
EVEN_ANGLE = 0.25  # rad: how far a circle's gaps may differ from 2*pi/n before it looks uneven
LINE_PITCH = 0.08


def read_view(body: str) -> list[dict]:
    objects = []
    for line in body.splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue
        if isinstance(rec, dict) and isinstance(rec.get("name"), str) and isinstance(rec.get("position"), list):
            objects.append(rec)
    return objects


def judge(text: str, found: dict[str, str]) -> str:
    instruction = found.get("Task Instruction", found.get("Goal", "")).strip()
    after = read_view(found.get("Observation After Execution", found.get("Context", "")))
    before = read_view(found.get("Observation Before Execution", "")) or after
    family = family_of(instruction)
    if family is None or not after:
        return json.dumps({"success": False, "residuals": []})
    residuals = covers(after) + JUDGES[family[0]](family[1], before, after)
    return json.dumps({"success": not residuals, "residuals": residuals}, sort_keys=True)


# ---- what the reporter can see ----------------------------------------------------------------------


def of(view, kind, colour=None, size=None):
    return [o for o in view if o.get("kind") == kind and (colour is None or o.get("color") == colour)
            and (size is None or o.get("size_name") == size)]


def xy(o):
    return o["position"][0], o["position"][1]


def residual(o, action, target) -> dict:
    return {"object": o["name"], "location": [round(float(v), 3) for v in o["position"]], "action": action,
            "target": target}


def covers(view) -> list[dict]:
    """A cloth lying on something the camera cannot see hides it: it must be moved away first."""
    return [residual(o, "moved", "a free position to uncover what lies beneath") for o in of(view, "cloth")
            if o.get("level", 0) >= 1 and not o.get("rests_on")]


def in_zone(o, zone) -> bool:
    dx, dy = o["position"][0] - zone["position"][0], o["position"][1] - zone["position"][1]
    c, s = math.cos(-zone.get("yaw", 0.0)), math.sin(-zone.get("yaw", 0.0))
    half = zone.get("size", 0.1) / 2 + ZONE_MARGIN
    return abs(c * dx - s * dy) <= half and abs(s * dx + c * dy) <= half


def stacked_in(o, zone, view) -> bool:
    """In the zone and resting on the zone's stack all the way down."""
    by_name = {v["name"]: v for v in view}
    seen = set()
    while o is not None and o["name"] not in seen:
        seen.add(o["name"])
        if not in_zone(o, zone):
            return False
        if o.get("level", 0) == 0:
            return True
        below = [by_name[n] for n in o.get("rests_on", []) if n in by_name and by_name[n]["kind"] == "block"]
        o = below[0] if below else None
    return False


def stack_residuals(blocks, zone, view, only: bool = False) -> list[dict]:
    """Blocks not yet in the zone's stack; with ``only``, also the other blocks that sit in the zone."""
    if zone is None:
        return []
    missing = [b for b in blocks if not stacked_in(b, zone, view)]
    out = [residual(b, "stacked", zone["name"]) for b in sorted(missing, key=lambda b: b["name"])]
    if only:
        names = {b["name"] for b in blocks}
        extra = sorted((b for b in of(view, "block") if b["name"] not in names and in_zone(b, zone)),
                       key=lambda b: -b.get("level", 0))
        out = [residual(b, "moved", "a free position outside the zone") for b in extra] + out
    return out


def zone_of(view, colour):
    zones = of(view, "zone", colour)
    return zones[0] if zones else None


def in_area(o, name) -> bool:
    x0, y0, x1, y1 = AREAS[name]
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) * 0.6, (y1 - y0) * 0.6
    return abs(o["position"][0] - cx) <= hx and abs(o["position"][1] - cy) <= hy


def strictly_in_area(o, name) -> bool:
    x0, y0, x1, y1 = AREAS[name]
    return x0 <= o["position"][0] < x1 and y0 <= o["position"][1] < y1


# ---- judgements per family --------------------------------------------------------------------------


def _stack_all(slots, before, after):
    return stack_residuals(of(after, "block"), zone_of(after, slots[0]), after)


def _stack_by_size(slots, before, after):
    return (stack_residuals(of(after, "block", size="big"), zone_of(after, slots[0]), after)
            + stack_residuals(of(after, "block", size="small"), zone_of(after, slots[1]), after))


def _stack_by_colour(slots, before, after):
    return [r for z in of(after, "zone") for r in stack_residuals(of(after, "block", z["color"]), z, after)]


def _stack_selected(slots, before, after):
    size, palette = SIZES.get(slots[0], "small"), WARM if slots[1] == "warm" else COOL
    chosen = [b for b in of(after, "block", size=size) if b["color"] in palette]
    return stack_residuals(chosen, zone_of(after, slots[2]), after, only=True)


def _stack_relative(slots, before, after):
    rel, ref_colour, _, threshold, zone_colour = slots
    axis, sign = {"left": (1, -1), "right": (1, 1), "front": (0, 1), "rear": (0, -1)}.get(rel, (1, 1))
    refs = of(before, "block", ref_colour)
    if not refs:
        return []
    ref = refs[0]
    names = {b["name"] for b in of(before, "block") if b["name"] != ref["name"]
             and sign * (b["position"][axis] - ref["position"][axis]) > float(threshold)}
    return stack_residuals([b for b in of(after, "block") if b["name"] in names], zone_of(after, zone_colour), after,
                           only=True)


def _move(slots, before, after, size=None):
    pos1, pos2 = slots[-2], slots[-1]
    if pos1 not in AREAS or pos2 not in AREAS:
        return []
    started = {b["name"] for view in (before, after) for b in of(view, "block", size=size) if strictly_in_area(b, pos1)}
    return [residual(b, "moved", f"the {pos2} area") for b in of(after, "block") if b["name"] in started
            and not in_area(b, pos2)]


def _move_size(slots, before, after):
    return _move(slots, before, after, SIZES.get(slots[0], "small"))


def in_bowl(b, bowl) -> bool:
    return b.get("level", 0) > bowl.get("level", 0) and math.dist(xy(b), xy(bowl)) <= bowl.get("size", 0.12) / 2


def _bowls_matching(slots, before, after):
    out = []
    for b in of(after, "block"):
        bowls = of(after, "bowl", b["color"])
        if bowls and not any(in_bowl(b, w) for w in bowls):
            out.append(residual(b, "put", bowls[0]["name"]))
    return out


def _bowls_mismatching(slots, before, after):
    bowls = of(after, "bowl")
    taken, waiting = set(), []
    for b in of(after, "block"):
        home = [w for w in bowls if w["color"] != b["color"] and in_bowl(b, w) and w["name"] not in taken]
        if home:
            taken.add(home[0]["name"])
        else:
            waiting.append(b)
    out = []
    for b in waiting:
        free = [w for w in bowls if w["color"] != b["color"] and w["name"] not in taken]
        if free:
            taken.add(free[-1]["name"])
            out.append(residual(b, "put", free[-1]["name"]))
    return out


def _alternating(slots, before, after):
    zone = zone_of(after, slots[0])
    if zone is None:
        return []
    blocks = of(after, "block")
    stack = sorted((b for b in blocks if stacked_in(b, zone, after)), key=lambda b: b.get("level", 0))
    good = len(stack) == len(blocks) and all((b["color"] == slots[1]) == (i % 2 == 0) for i, b in enumerate(stack))
    return [] if good else [residual(b, "stacked", zone["name"]) for b in blocks]


def _by_eye(slots, before, after, family):
    """Structures: a coarse look at the shape; any doubt means every block of it is a residual."""
    blocks = of(after, "block")
    ok = LOOKS[family](slots, after, blocks)
    target = "its slot in the structure"
    return [] if ok else [residual(b, "placed", target) for b in blocks]


def _majority_blocks(blocks):
    counts = {}
    for b in blocks:
        counts[b["color"]] = counts.get(b["color"], 0) + 1
    colour = sorted(counts, key=lambda c: (-counts[c], c))[0] if counts else None
    return [b for b in blocks if b["color"] == colour]


PITCH = 0.042
GRIDS = {"pyramid": [(i * PITCH, j * PITCH, 0) for i in (-1, 0, 1) for j in (-1, 0, 1)]
         + [(i * PITCH / 2, j * PITCH / 2, 1) for i in (-1, 1) for j in (-1, 1)] + [(0.0, 0.0, 2)],
         "cube": [(i * PITCH / 2, j * PITCH / 2, k) for k in (0, 1) for i in (-1, 1) for j in (-1, 1)]}


def aligned(o, yaw) -> bool:
    diff = (o.get("yaw", 0.0) - yaw) % (math.pi / 2)
    return min(diff, math.pi / 2 - diff) <= math.radians(15)


def _look_grid(name):
    """Level by level: as many blocks as the layout has, at the layout's distances from the zone centre,
    turned with the zone (a VLM sees gaps and skewed blocks)."""
    def look(slots, after, blocks):
        zones = of(after, "zone")
        mine = _majority_blocks(blocks)
        if not zones:
            return False
        zone, layout = zones[0], GRIDS[name]
        for level in sorted({s[2] for s in layout}):
            want = sorted(math.hypot(x, y) for x, y, k in layout if k == level)
            have = sorted(math.dist(xy(b), xy(zone)) for b in mine if b.get("level") == level)
            if len(have) != len(want) or any(abs(a - b) > 0.012 for a, b in zip(want, have)):
                return False
        return all(aligned(b, zone.get("yaw", 0.0)) for b in mine)
    return look


def _ring_ok(blocks, centre, colours) -> bool:
    if len(blocks) < 3 or any(b.get("level", 0) != 0 for b in blocks):
        return False
    radii = [math.dist(xy(b), centre) for b in blocks]
    if max(radii) - min(radii) > 0.02 or min(radii) < 0.03:
        return False
    ring = sorted(blocks, key=lambda b: math.atan2(b["position"][1] - centre[1], b["position"][0] - centre[0]))
    angles = [math.atan2(b["position"][1] - centre[1], b["position"][0] - centre[0]) for b in ring]
    gaps = [(angles[(i + 1) % len(ring)] - angles[i]) % (2 * math.pi) for i in range(len(ring))]
    if max(abs(g - 2 * math.pi / len(ring)) for g in gaps) > EVEN_ANGLE:
        return False
    return colours is None or all(ring[i]["color"] != ring[(i + 1) % len(ring)]["color"] for i in range(len(ring)))


def _look_circle(centre_kind):
    def look(slots, after, blocks):
        centres = of(after, centre_kind)
        mine = [b for b in blocks if b["color"] in slots[:2]]
        return bool(centres) and _ring_ok(mine, xy(centres[0]), slots[:2])
    return look


def _look_concentric(slots, after, blocks):
    zones = of(after, "zone")
    if not zones:
        return False
    inner, outer = of(after, "block", slots[1]), of(after, "block", slots[3])
    c = xy(zones[0])
    if not (_ring_ok(inner, c, None) and _ring_ok(outer, c, None)):
        return False
    return min(math.dist(xy(b), c) for b in outer) - max(math.dist(xy(b), c) for b in inner) >= 0.04


def _look_line(slots, after, blocks):
    zones = of(after, "zone")[:2]
    if len(zones) < 2 or not blocks:
        return False
    (x1, y1), (x2, y2) = xy(zones[0]), xy(zones[1])
    if any(abs(math.dist(xy(b), (x1, y1)) - math.dist(xy(b), (x2, y2))) > 0.02 for b in blocks):
        return False
    mx, my = (x1 + x2) / 2, (y1 + y2) / 2
    offsets = sorted(math.dist(xy(b), (mx, my)) * (1 if (xy(b)[0] - mx) * (y2 - y1) <= (xy(b)[1] - my) * (x2 - x1) else -1)
                     for b in blocks)
    return all(abs((b - a) - LINE_PITCH) < 0.015 for a, b in zip(offsets, offsets[1:])) and abs(sum(offsets)) < 0.02 * len(offsets)


def _look_fixtures(slots, after, blocks):
    """Every slot (0,0), (a,0), (0,a) in the fixture's frame holds a block; three colours per fixture."""
    a = 0.04
    for fx in of(after, "fixture"):
        c, s = math.cos(fx.get("yaw", 0.0)), math.sin(fx.get("yaw", 0.0))
        ox, oy = xy(fx)
        colours = set()
        for lx, ly in ((0.0, 0.0), (a, 0.0), (0.0, a)):
            spot = (ox + c * lx - s * ly, oy + s * lx + c * ly)
            near = [b for b in blocks if math.dist(xy(b), spot) <= 0.015 and b.get("level", 0) == 0]
            if not near:
                return False
            colours.add(near[0]["color"])
        if len(colours) < 3:
            return False
    return True


def _groups(slots, before, after):
    num = int(slots[0])
    zones = of(after, "zone")
    counts = {z["name"]: sum(1 for b in of(after, "block") if stacked_in(b, z, after)) for z in zones}
    out, loose = [], []
    for z in zones:  # an over-full stack: its top blocks belong to another group
        mine = sorted((b for b in of(after, "block") if stacked_in(b, z, after)), key=lambda b: -b.get("level", 0))
        loose += mine[:max(0, len(mine) - num)]
        counts[z["name"]] = min(counts[z["name"]], num)
    for b in loose + of(after, "block"):
        if b not in loose and any(stacked_in(b, z, after) for z in zones):
            continue
        open_zones = sorted((z for z in zones if counts[z["name"]] < num), key=lambda z: (-counts[z["name"]], z["name"]))
        if open_zones:
            counts[open_zones[0]["name"]] += 1
            out.append(residual(b, "stacked", open_zones[0]["name"]))
    return out


def _odd_counts(slots, before, after):
    out = []
    for zone in of(after, "zone"):
        mine = of(after, "block", zone["color"])
        target = len(mine) if len(mine) % 2 else len(mine) - 1
        inside = [b for b in mine if in_zone(b, zone)]
        outside = [b for b in mine if not in_zone(b, zone)]
        out += [residual(b, "stacked", zone["name"]) for b in outside[:max(0, target - len(inside))]]
        top = sorted(inside, key=lambda b: -b.get("level", 0))
        out += [residual(b, "moved", "a free position outside the zone") for b in top[:max(0, len(inside) - target)]]
    return out


def _majority(slots, before, after):
    zones = of(after, "zone")
    return stack_residuals(_majority_blocks(of(after, "block")), zones[0] if zones else None, after, only=True)


LOOKS = {"pyramid": _look_grid("pyramid"), "cube": _look_grid("cube"),
         "circle_zone": _look_circle("zone"), "circle_ball": _look_circle("ball"), "concentric": _look_concentric,
         "bisector": _look_line, "fixtures": _look_fixtures}
JUDGES = {"stack_all": _stack_all, "stack_by_size": _stack_by_size, "stack_by_colour": _stack_by_colour,
          "stack_selected": _stack_selected, "stack_relative": _stack_relative, "move_area": _move,
          "move_size_area": _move_size, "bowls_matching": _bowls_matching, "bowls_mismatching": _bowls_mismatching,
          "alternating": _alternating, "groups": _groups, "odd_counts": _odd_counts, "majority": _majority}
JUDGES.update({f: (lambda s, b, a, f=f: _by_eye(s, b, a, f)) for f in LOOKS})
