"""The scripted reporter on the kitchen subtasks (DAHLIA Sec. III-D, Table V).

It reads the instruction and the camera's records of the fixtures (joint reading
and limits, on/off) and blocks (position, yaw, held) after the plan (a relative
turn is judged from the start yaw the instruction states, not the episode's start),
and answers with `reference.dahlia_report`'s schema: for the fixture the task
needs, what is missing ("turned ... a further -40.0 degrees", "slid ... a further
0.120 m", "switched to on", "lifted", "moved to the burner"). By eye, so its
tolerances are its own (REPORT_* below), not the checkers'.
"""

from __future__ import annotations

import json
import math

from llm_stub.tabletop_kitchen import KNOB_ON, TARGETS, _base, read
from llm_stub.tabletop_reporter import json_records


def read_view(body: str) -> list[dict]:
    """The structured camera records of a kitchen observation (one JSON object per line)."""
    return [rec for rec in json_records(body) if isinstance(rec.get("position"), list)]

REPORT_ROTATE_TOL = 12.0  # degrees
REPORT_KNOB_TOL = 8.0
REPORT_OPEN = 0.6  # a door or a slider looks open beyond this fraction of its travel
REPORT_LIFT = 0.05  # m between the table and a held block's bottom
REPORT_KETTLE = 0.04


def judge(found: dict[str, str]) -> str:
    instruction = found.get("Task Instruction", found.get("Goal", "")).strip()
    after = read_view(found.get("Observation After Execution", found.get("Context", "")))
    task, slots = read(instruction)
    wanted = TARGETS[task][0].format(*slots)
    residuals = _missing(task, slots, wanted, after)
    return json.dumps({"success": not residuals, "residuals": residuals}, sort_keys=True)


def _rec(view: list[dict], base: str) -> dict | None:
    for r in view:
        if _base(r["name"]) == base or (base.endswith(" block") and _base(r["name"]).endswith(base)):
            return r
    return None


def _res(rec: dict, action: str, target: str) -> dict:
    return {"object": rec["name"], "location": [round(float(v), 3) for v in rec["position"]], "action": action,
            "target": target}


def _wrap(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


def _missing(task: str, slots, wanted: str, after: list[dict]) -> list[dict]:
    if task == "kettle":
        kettle, plate = _rec(after, "kettle"), _rec(after, f"{slots[0]} burner")
        if kettle is None or plate is None:
            return []
        far = math.hypot(kettle["position"][0] - plate["position"][0], kettle["position"][1] - plate["position"][1])
        return [] if far <= REPORT_KETTLE else [_res(kettle, "moved", f"the {plate['name']}")]
    rec = _rec(after, wanted)
    if rec is None:
        return []
    if task == "lift_block":
        lifted = rec.get("held") and rec["position"][2] - rec.get("size", 0.04) / 2 >= REPORT_LIFT
        return [] if lifted else [_res(rec, "lifted", "0.1 m above the table")]
    if task == "rotate_block":
        turned = _wrap(math.degrees(rec["yaw"]) - int(slots[3]))  # from the yaw the instruction states
        want = int(slots[1]) * (-1 if slots[2] == "right" else 1)
        missing = _wrap(want - turned)
        return [] if abs(missing) <= REPORT_ROTATE_TOL else [
            _res(rec, "turned", f"{slots[1]} degrees to the {slots[2]}, a further {missing:+.1f} degrees")]
    if task in ("turn_on_switch", "light"):
        how = "press it" if task == "light" else "slide it along its rail"
        return [] if rec.get("on") else [_res(rec, "switched", f"on ({how})")]
    lower, upper = rec["limits"]
    full = upper if upper > 0 else lower
    if task in ("top_burner", "bottom_burner"):
        want = math.copysign(KNOB_ON, full)
        missing = want - math.degrees(rec["q"])
        return [] if abs(missing) <= REPORT_KNOB_TOL else [
            _res(rec, "turned", f"{KNOB_ON} degrees towards its limit, a further {missing:+.1f} degrees")]
    if abs(rec["q"]) >= REPORT_OPEN * abs(full):
        return []
    if rec["joint"] == "revolute":
        return [_res(rec, "turned", f"open, a further {math.degrees(full - rec['q']):+.1f} degrees")]
    return [_res(rec, "slid", f"open, a further {full - rec['q']:+.3f} m")]
