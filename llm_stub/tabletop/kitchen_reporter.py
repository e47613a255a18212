"""The scripted reporter on the kitchen subtasks (DAHLIA Sec. III-D, Table V): it judges from the camera's pictures.

Its only view of the fixtures is what the request's images show
(`llm_stub.tabletop.kitchen_vision` finds the parts in them), plus the names perception
lists and the instruction; it reads no joint reading, limit or flag. So it cannot tell
which way a knob that has not moved opens (it then asks for the turn without an amount),
cannot see a square block's quarter turns (yaw is read modulo 90 degrees), and misjudges
angles by a few degrees. It answers with `reference.dahlia_report`'s schema: for the
fixture the task needs, what is missing ("turned ... a further -40.0 degrees", "slid ...
a further 0.120 m", "switched to on", "lifted", "moved to the burner"). Its tolerances are
its own (REPORT_* below), written down before any run, not the checkers'.
"""

from __future__ import annotations

import json
import math

from llm_stub.tabletop import kitchen_vision, vision
from llm_stub.tabletop.kitchen import KNOB_ON, read
from llm_stub.tabletop.reporter import read_names

REPORT_ROTATE_TOL = 12.0  # degrees
REPORT_KNOB_TOL = 8.0
REPORT_OPEN = 0.6  # a slider looks open beyond this fraction of its rail
REPORT_DOOR_OPEN = 60.0  # degrees a door has swung from its frame to look open
REPORT_DOOR_WIDE = 90.0  # where it asks a door to be swung to
REPORT_LIFT = 0.05  # m between the table and a held block's bottom
REPORT_KETTLE = 0.04
STILL = 6.0  # degrees: one pixel at the tip of a 10-pixel pointer; closer to the rear than that, it looks off


def judge(found: dict[str, str], images: tuple[str, ...] = ()) -> str:
    instruction = found.get("Task Instruction", found.get("Goal", "")).strip()
    after_text = found.get("Observation After Execution", found.get("Context", ""))
    camera = vision.read_camera(after_text)
    parsed = read(instruction)
    if camera is None or len(images) < 2 or parsed is None:
        return json.dumps({"success": False, "residuals": []})
    try:
        rgb, depth = (vision.decode_png(vision.png_from_data_url(u)) for u in images[-2:])
    except (ValueError, OSError):
        return json.dumps({"success": False, "residuals": []})
    names = read_names(after_text)
    seen = kitchen_vision.perceive(rgb, depth, camera, names)
    task, slots = parsed
    residuals = _missing(task, slots, seen, names)
    if residuals is None:  # the picture does not show what the task needs: it cannot confirm anything
        return json.dumps({"success": False, "residuals": []})
    return json.dumps({"success": not residuals, "residuals": residuals}, sort_keys=True)


def _name(names: list[str], base: str) -> str | None:
    for n in names:
        b = n.split(" with obj_id")[0]
        if b == base or (base.endswith(" block") and b.endswith(base)):
            return n
    return None


def _res(name: str, xy, action: str, target: str, z: float = 0.0) -> dict:
    return {"object": name, "location": [round(float(xy[0]), 3), round(float(xy[1]), 3), round(z, 3)],
            "action": action, "target": target}


def _wrap(a: float, period: float = 360.0) -> float:
    return (a + period / 2) % period - period / 2


def _missing(task: str, slots, seen: dict, names: list[str]) -> list[dict] | None:
    if task in ("lift_block", "rotate_block"):
        return _block(task, slots, seen, names)
    if task in ("top_burner", "bottom_burner"):
        return _knob(slots[0], seen, names)
    if task == "kettle":
        return _kettle(slots[0], seen, names)
    if task == "light":
        name = _name(names, "light switch")
        if name is None or not seen["toggles"]:
            return None
        return [] if seen["lit"] else [_res(name, seen["toggles"][0]["xy"], "switched", "on (press it)")]
    if task in ("microwave", "hinge_cabinet"):
        return _door(task, slots, seen, names)
    return _slider(task, seen, names)


def _block(task, slots, seen, names):
    name = _name(names, f"{slots[0]} block")
    blocks = [b for b in seen["blocks"] if b["color"] == slots[0]]
    if name is None or not blocks:
        return None
    b = blocks[0]
    if task == "lift_block":
        lifted = b["top"] - b["edge"] >= REPORT_LIFT
        return [] if lifted else [_res(name, b["xy"], "lifted", "0.1 m above the table", b["top"] - b["edge"] / 2)]
    want = int(slots[3]) + int(slots[1]) * (-1 if slots[2] == "right" else 1)  # from the yaw the instruction states
    missing = _wrap(want - b["yaw"], 90.0)  # a square looks the same a quarter turn on
    if abs(missing) <= REPORT_ROTATE_TOL:
        return []
    return [_res(name, b["xy"], "turned", f"{slots[1]} degrees to the {slots[2]}, a further {missing:+.1f} degrees",
                 b["top"] - b["edge"] / 2)]


def _knob(burner, seen, names):
    name = _name(names, f"{burner} burner knob")
    knobs = [k for k in seen["knobs"] if k["burner"] == burner]
    if name is None or not knobs:
        return None
    angle = knobs[0]["angle"]
    if abs(abs(angle) - KNOB_ON) <= REPORT_KNOB_TOL:
        return []
    if abs(angle) <= STILL:  # untouched: which way it opens does not show
        return [_res(name, knobs[0]["xy"], "turned", f"{KNOB_ON} degrees towards its limit")]
    missing = math.copysign(KNOB_ON, angle) - angle
    return [_res(name, knobs[0]["xy"], "turned", f"{KNOB_ON} degrees towards its limit, a further {missing:+.1f} degrees")]


def _kettle(burner, seen, names):
    kettle, plate = _name(names, "kettle"), _name(names, f"{burner} burner")
    rings = [r["xy"] for r in seen["rings"]]
    where = kitchen_vision.burner_names(rings)
    if kettle is None or plate is None or not seen["kettle"] or burner not in where:
        return None
    k, p = seen["kettle"][0]["xy"], rings[where[burner]]
    return [] if math.dist(k, p) <= REPORT_KETTLE else [_res(kettle, k, "moved", f"the {plate}")]


def _door(task, slots, seen, names):
    doors = sorted(seen["doors"], key=lambda d: -d["length"])
    if task == "microwave":
        name, door = _name(names, "microwave door"), doors[0] if doors else None
    else:
        cabinet = sorted(doors[1:] if len(doors) >= 3 else doors, key=lambda d: d["hinge"][1])
        name = _name(names, f"{slots[0]} hinge cabinet door")
        door = (cabinet[0] if slots[0] == "left" else cabinet[-1]) if cabinet else None
    if name is None or door is None:
        return None
    if door["swung"] >= REPORT_DOOR_OPEN:
        return []
    further = door["opens"] * (REPORT_DOOR_WIDE - door["swung"])
    return [_res(name, door["xy"], "turned", f"open, a further {further:+.1f} degrees")]


def _slider(task, seen, names):
    sliders = sorted(seen["sliders"], key=lambda s: s["length"])
    if task == "turn_on_switch":
        name, rail = _name(names, "switch"), sliders[0] if sliders else None
        if name is None or rail is None:
            return None
        return [] if rail["on"] else [_res(name, rail["xy"], "switched", "on (slide it along its rail)")]
    base = {"open_drawer": "drawer", "open_slide_door": "sliding door", "slider_cabinet": "slider cabinet"}[task]
    name = _name(names, base)
    if _name(names, "switch") is not None:
        sliders = sliders[1:]  # the lever switch is the short rail
    if name is None or not sliders:
        return None
    # drawers pull out to the front (along x), sliding doors and cabinets move sideways (along y)
    rail = max(sliders, key=lambda s: abs(s["axis"][0]) if base == "drawer" else abs(s["axis"][1]))
    if rail["fraction"] >= REPORT_OPEN:
        return []
    return [_res(name, rail["xy"], "slid", f"open, a further {rail['to_go']:+.3f} m")]
