"""The scripted reporter LMP (DAHLIA Sec. III-D): judges the outcome from the camera's pictures.

Its only view of where things are is what the camera gives in the request: per
snapshot an RGB image and a depth image (`llm_stub.tabletop.vision` finds the
objects in them), plus the names perception lists and the execution result. So it
cannot see a block under a cloth or under another block (it infers a stack's
hidden members from its height), it confuses colours the render makes alike, and
it misjudges positions by a pixel. A cloth standing on something is reported as a
cover to move away. Its tolerances are its own, in units of the block edge it
measures (`TOLERANCE`, calibrated once on the seen tasks A-J); it knows none of the
checkers' constants. Structures are judged by eye from the records or, for the
pyramid and the cube, from the height map.
"""

from __future__ import annotations

import json
import math

import numpy as np

from llm_stub.tabletop import vision
from llm_stub.tabletop.tasks import AREAS, COOL, SIZES, WARM, family_of

# The one calibrated parameter (`lhref bench dahlia-reporter-calibrate`, A-J only): how far, in block edges,
# a position may be from where it should be and still look right.
TOLERANCE = 0.25  # grid 0.25-1.5: 98.0% at 0.25-1.0, 97.5% at 1.5 (ties: the strictest)
DEFAULT_EDGE = vision.PRIOR_EDGE  # when the picture shows no single block


def json_records(body: str) -> list[dict]:
    """The JSON objects with a "name" among an observation's lines (other lines are skipped)."""
    records = []
    for line in body.splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue
        if isinstance(rec, dict) and isinstance(rec.get("name"), str):
            records.append(rec)
    return records


def read_names(body: str) -> list[str]:
    return [rec["name"] for rec in json_records(body)]


def snapshots(found: dict[str, str], images: tuple[str, ...]):
    """(before, after) perceived from the request's four image parts, or None when they are missing."""
    before_text = found.get("Observation Before Execution", "")
    after_text = found.get("Observation After Execution", found.get("Context", ""))
    camera = vision.read_camera(after_text) or vision.read_camera(before_text)
    if camera is None or len(images) < 4:
        return None
    try:
        pictures = [vision.decode_png(vision.png_from_data_url(u)) for u in images[-4:]]
    except (ValueError, OSError, IndexError):
        return None
    before = vision.perceive(pictures[0], pictures[1], camera, read_names(before_text))
    after = vision.perceive(pictures[2], pictures[3], camera, read_names(after_text), before)
    return before, after


def judge(text: str, found: dict[str, str], images: tuple[str, ...] = (), tolerance: float | None = None) -> str:
    instruction = found.get("Task Instruction", found.get("Goal", "")).strip()
    family = family_of(instruction)
    seen = snapshots(found, images)
    if family is None or seen is None:
        return json.dumps({"success": False, "residuals": []})
    before, after = seen
    seen_zones = {r["name"] for r in after.records if r["kind"] == "zone"}
    after.records += [r for r in before.records if r["kind"] == "zone" and r["name"] not in seen_zones]  # fixed paint
    global _TOL
    _TOL = (TOLERANCE if tolerance is None else tolerance) * (after.edge or before.edge or DEFAULT_EDGE)
    _SNAP["after"] = after
    residuals = covers(after.records) + JUDGES[family[0]](family[1], before.records, after.records)
    return json.dumps({"success": not residuals, "residuals": residuals}, sort_keys=True)


_TOL = TOLERANCE * DEFAULT_EDGE  # the current judgement's tolerance in metres
_SNAP: dict = {}  # the current judgement's after-snapshot (height map for the grid judges)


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
    """A cloth standing on something the camera cannot see hides it: it must be moved away first."""
    return [residual(o, "moved", "a free position to uncover what lies beneath") for o in of(view, "cloth")
            if o.get("level", 0) >= 1]


def in_zone(o, zone) -> bool:
    dx, dy = o["position"][0] - zone["position"][0], o["position"][1] - zone["position"][1]
    c, s = math.cos(-zone.get("yaw", 0.0)), math.sin(-zone.get("yaw", 0.0))
    half = zone.get("size", 0.1) / 2 + _TOL / 4
    return abs(c * dx - s * dy) <= half and abs(s * dx + c * dy) <= half


def stacked_in(o, zone, view) -> bool:
    """In the zone and resting on the zone's stack all the way down (hidden members inferred from the height)."""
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
    """Inside the area's box, give or take the tolerance."""
    x0, y0, x1, y1 = AREAS[name]
    return x0 - _TOL <= o["position"][0] <= x1 + _TOL and y0 - _TOL <= o["position"][1] <= y1 + _TOL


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
    return math.dist(xy(b), xy(bowl)) <= bowl.get("diameter", bowl.get("size", 0.1)) / 2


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
    good = len(stack) == len(blocks) and all((b["color"] == slots[1]) == (i % 2 == 0) for i, b in enumerate(stack)
                                             if not b.get("inferred"))  # a hidden block's colour is unknown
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


def _edge() -> float:
    snap = _SNAP.get("after")
    return (snap.edge if snap is not None and snap.edge else DEFAULT_EDGE)


def _look_grid(name):
    """From the height map: the footprint at each level should be a square of that many blocks a side
    (pyramid 3, 2, 1; cube 2, 2), centred on the zone (a VLM sees a lopsided or missing level)."""
    sides = {"pyramid": (3, 2, 1), "cube": (2, 2)}[name]

    def look(slots, after, blocks):
        zones = of(after, "zone")
        snap = _SNAP.get("after")
        if not zones or snap is None:
            return False
        edge, zone = _edge(), zones[0]
        heights, cam = snap.heights, snap.camera
        for level, side in enumerate(sides):
            region = np.argwhere(heights >= (level + 0.5) * edge * 1000.0)
            if not len(region):
                return False
            near = region[np.hypot(*(np.array(cam.to_table(region[:, 0], region[:, 1])) -
                                     np.array(xy(zone))[:, None])) <= (side * edge + _TOL)]
            if abs(len(near) ** 0.5 / cam.px_per_m - side * edge) > _TOL:  # each side within the tolerance
                return False
            cx, cy = cam.to_table(near[:, 0].mean(), near[:, 1].mean())
            if math.dist((cx, cy), xy(zone)) > _TOL:
                return False
        return not np.any(heights >= (len(sides) + 0.5) * edge * 1000.0)
    return look


def _ring_ok(blocks, centre, colours) -> bool:
    edge = _edge()
    if len(blocks) < 3 or any(b.get("level", 0) != 0 for b in blocks):
        return False
    radii = [math.dist(xy(b), centre) for b in blocks]
    # n blocks on a ring do not overlap only from a radius of edge / (2 sin(pi / n)); two estimates, each off by
    # up to the tolerance, differ by up to twice it
    if max(radii) - min(radii) > 2 * _TOL or min(radii) < edge / (2 * math.sin(math.pi / len(blocks))) - _TOL:
        return False
    ring = sorted(blocks, key=lambda b: math.atan2(b["position"][1] - centre[1], b["position"][0] - centre[0]))
    angles = [math.atan2(b["position"][1] - centre[1], b["position"][0] - centre[0]) for b in ring]
    gaps = [(angles[(i + 1) % len(ring)] - angles[i]) % (2 * math.pi) for i in range(len(ring))]
    step = 2 * math.pi / len(ring)
    if max(abs(g - step) for g in gaps) * sum(radii) / len(radii) > 2 * _TOL:  # an arc off by more than that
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
    return min(math.dist(xy(b), c) for b in outer) - max(math.dist(xy(b), c) for b in inner) >= _edge()


def _look_line(slots, after, blocks):
    """On the bisector of the two zones, evenly spaced with an edge's gap (the instruction's "near the block
    size"), centred between the zones."""
    zones = of(after, "zone")[:2]
    if len(zones) < 2 or not blocks:
        return False
    edge = _edge()
    (x1, y1), (x2, y2) = xy(zones[0]), xy(zones[1])
    if any(abs(math.dist(xy(b), (x1, y1)) - math.dist(xy(b), (x2, y2))) > 2 * _TOL for b in blocks):
        return False
    mx, my = (x1 + x2) / 2, (y1 + y2) / 2
    offsets = sorted(math.dist(xy(b), (mx, my)) * (1 if (xy(b)[0] - mx) * (y2 - y1) <= (xy(b)[1] - my) * (x2 - x1) else -1)
                     for b in blocks)
    spacing_ok = all(abs((b - a) - 2 * edge) <= _TOL for a, b in zip(offsets, offsets[1:]))
    return spacing_ok and abs(sum(offsets)) / len(offsets) <= _TOL


def _look_fixtures(slots, after, blocks):
    """Every fixture holds three blocks of three colours inside its L (the slots in its frame, a = the edge)."""
    for fx in of(after, "fixture"):
        ox, oy = xy(fx)
        reach = fx.get("extent", 0.0) + _TOL  # inside the wall's own outline, as the picture shows it
        held = [b for b in blocks if b.get("level", 0) == 0 and math.dist(xy(b), (ox, oy)) <= reach]
        if len(held) < 3 or len({b["color"] for b in held[:3]}) < 3:
            return False
    return bool(of(after, "fixture"))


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
