"""Scripted oracle skills: plans written only against the public DAHLIA API.

They read the scene through `get_obj_names` / `get_obj_pos`, act through
`put_first_on_second`, and confirm each placement by querying again (a grasp
may fail or a block may topple), retrying a few times. They never touch the
world behind the API; the oracle is the proof that each task is solvable here.
"""

from __future__ import annotations

import math
import re

NAME = re.compile(r"^(?:(small|big) )?(\w+) (block|bowl|zone|ball|L-shaped fixture|cloth|basket) with obj_id (\d+)$")
RETRIES = 6
PLACE_TOLERANCE = 0.012


def parse(name: str) -> dict:
    """'small red block with obj_id 3' -> {'size': 'small', 'color': 'red', 'kind': 'block', 'id': 3}."""
    m = NAME.match(name)
    if not m:
        raise ValueError(f"unparsable object name {name!r}")
    kind = "fixture" if m.group(3) == "L-shaped fixture" else m.group(3)
    return {"size": m.group(1) or "", "color": m.group(2), "kind": kind, "id": int(m.group(4)), "name": name}


def find(api, kind: str | None = None, color: str | None = None, size: str | None = None) -> list[str]:
    out = []
    for name in api.get_obj_names():
        p = parse(name)
        if (kind is None or p["kind"] == kind) and (color is None or p["color"] == color) and (
                size is None or p["size"] == size):
            out.append(name)
    return out


def xy(api, name: str) -> tuple[float, float]:
    p = api.get_obj_pos(name)[0]
    return p[0], p[1]


def edge(name: str) -> float:
    return 0.06 if parse(name)["size"] == "big" else 0.04


def place(api, obj: str, target, expect_xy, expect_z: float | None = None) -> bool:
    """Put obj on target until it sits within PLACE_TOLERANCE of expect_xy (and at expect_z)."""
    for _ in range(RETRIES):
        aim = expect_xy() if callable(expect_xy) else expect_xy
        api.put_first_on_second(obj, target() if callable(target) else target)
        pos = api.get_obj_pos(obj)[0]
        if math.dist(pos[:2], aim) <= PLACE_TOLERANCE and (expect_z is None or abs(pos[2] - expect_z) < 0.005):
            return True
    return False


def reveal(api) -> None:
    """Move every cloth and basket to a free spot so what they hide becomes visible."""
    for cover in find(api, "cloth") + find(api, "basket"):
        for _ in range(RETRIES):
            before = xy(api, cover)
            api.put_first_on_second(cover, api.get_random_free_pos(targ=None))
            if math.dist(xy(api, cover), before) > 0.02:
                break


def stack(api, blocks: list[str], base: str) -> None:
    """Stack `blocks` in order on `base` (a zone or a block), confirming each level."""
    below = base
    for block in blocks:
        target_z = _stand_height(api, below) + edge(block) / 2.0
        place(api, block, below, lambda b=below: xy(api, b), target_z)
        below = block


def _stand_height(api, name: str) -> float:
    p = parse(name)
    if p["kind"] == "zone":
        return 0.0
    return api.get_obj_pos(name)[0][2] + edge(name) / 2.0


def move_into_area(api, block: str, area: list[float]) -> None:
    """Put `block` at a free position inside `area` ([x_min, y_min, x_max, y_max])."""
    for _ in range(RETRIES):
        pose = api.get_random_free_pos(targ=None, search_area=area)
        api.put_first_on_second(block, pose)
        x, y = xy(api, block)
        if math.dist((x, y), pose[0][:2]) <= PLACE_TOLERANCE:
            return


def pose_in_frame(origin_name: str, api, lx: float, ly: float) -> list:
    """A pose at (lx, ly) in the frame of an object (its centre and rotation), aligned with it."""
    ox, oy, _ = api.get_obj_pos(origin_name)[0]
    q = api.get_obj_rot(origin_name)[0]
    yaw = math.atan2(2.0 * (q[3] * q[2] + q[0] * q[1]), 1.0 - 2.0 * (q[1] ** 2 + q[2] ** 2))
    c, s = math.cos(yaw), math.sin(yaw)
    return [[ox + c * lx - s * ly, oy + s * lx + c * ly, 0.0], q]
