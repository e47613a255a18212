"""The twelve subtasks of DAHLIA Table V on the kitchen scenes: instruction, seeded scene, checker, oracle.

CALVIN: lift_block, rotate_block, turn_on_switch, open_slide_door, open_drawer.
Franka Kitchen: microwave, kettle, light, top_burner, bottom_burner, slider_cabinet,
hinge_cabinet. Checkers read the final ground truth (`KitchenWorld.state()`): joint
positions and angles within the tolerances below, state flags, the kettle's place.
As in Franka Kitchen, only the target element is scored; distractors may be left
in any state. Oracles use the public `KitchenAPI` only and check their own work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .articulated import Fixture, Kettle
from .frame import quat_to_yaw, wrap_angle
from .kitchen_scenes import BURNERS, calvin_scene, franka_scene
from .objects import TableObject
from .seeding import stream
from .tasks.base import Score

# Tolerances (docs/spec-notes.md, "Articulated fixtures"): CALVIN lifts count from 5 cm; knobs 45 degrees +- 10 (DAHLIA Sec. IV
# "rotate it by 45 degrees"); doors and sliders count as open past the fraction of travel listed per task.
LIFT_MIN = 0.05
ROTATE_TOL = math.radians(15.0)  # the yaw tolerance of LoHoRavens' matches
KNOB_ON = math.radians(45.0)
KNOB_TOL = math.radians(10.0)
KETTLE_TOL = 0.05  # DAHLIA's xy match distance
ORACLE_TRIES = 4

CALVIN = ("lift_block", "rotate_block", "turn_on_switch", "open_slide_door", "open_drawer")
FRANKA = ("microwave", "kettle", "light", "top_burner", "bottom_burner", "slider_cabinet", "hinge_cabinet")
KITCHEN_TASK_NAMES = CALVIN + FRANKA


@dataclass(frozen=True)
class KitchenEpisode:
    task: str
    seed: int
    instruction: str
    params: dict
    objects: tuple[TableObject, ...]
    fixtures: tuple[Fixture, ...]
    kettle: Kettle | None


# ---- the subtasks as data: scene, target, instruction, goal on the target's final record ------------------------
OPEN_AT = {"sliding door": 0.12, "drawer": 0.10, "slider cabinet": 0.15,  # metres pulled out
           "microwave door": math.radians(45.0), "hinge cabinet door": math.radians(60.0)}  # radians swung


def generate(task: str, seed: int) -> KitchenEpisode:
    rng = stream(seed, f"kitchen-task/{task}")
    params: dict = {}
    if task in ("lift_block", "rotate_block"):
        blocks, fixtures, kettle = calvin_scene(seed)
        block = rng.choice(blocks)
        params["color"] = block.color
        if task == "lift_block":
            text = f"Lift the {params['color']} block."
        else:
            params["direction"] = rng.choice(("left", "right"))
            params["degrees"] = rng.choice((45, 60, 90))
            # the start yaw makes the goal checkable in any later episode (docs/spec-notes.md, "Articulated fixtures")
            params["start"] = round(math.degrees(block.yaw))
            text = (f"Rotate the {params['color']} block {params['degrees']} degrees to the {params['direction']}, "
                    f"starting from its yaw of {params['start']} degrees.")
    elif task in CALVIN:
        kind = {"turn_on_switch": "switch", "open_slide_door": "sliding door", "open_drawer": "drawer"}[task]
        blocks, fixtures, kettle = calvin_scene(seed, kind)
        text = {"switch": "Turn on the switch.", "sliding door": "Open the sliding door.",
                "drawer": "Open the drawer."}[kind]
    else:
        if task in ("top_burner", "bottom_burner"):
            params["burner"] = f"{task.split('_')[0]} {rng.choice(('left', 'right'))}"
            target = f"{params['burner']} burner"
            text = f"Turn on the {params['burner']} burner by turning its knob 45 degrees."
        elif task == "hinge_cabinet":
            params["side"] = rng.choice(("left", "right"))
            target = f"{params['side']} hinge cabinet door"
            text = f"Open the {params['side']} door of the hinge cabinet."
        else:
            target = {"microwave": "microwave door", "light": "light switch", "slider_cabinet": "slider cabinet",
                      "kettle": None}[task]
            text = {"microwave": "Open the microwave door.", "light": "Switch on the light.",
                    "slider_cabinet": "Slide the slider cabinet open.", "kettle": ""}[task]
        blocks, fixtures, kettle = franka_scene(seed, target)
        if task == "kettle":
            here = min(BURNERS, key=lambda b: _burner_distance(fixtures, b, kettle.x, kettle.y))
            params["burner"] = rng.choice([b for b in BURNERS if b != here])
            text = f"Move the kettle to the {params['burner']} burner."
    return KitchenEpisode(task, seed, text, params, tuple(blocks), tuple(fixtures), kettle)


def _burner_distance(fixtures, burner: str, x: float, y: float) -> float:
    plate = next(f for f in fixtures if f.kind == "burner" and f.label == burner)
    return math.hypot(plate.x - x, plate.y - y)


# ---- checkers ---------------------------------------------------------------------------------------------------
def _fixture(state: dict, prefix: str) -> dict:
    return next(f for f in state["fixtures"] if f["name"].startswith(prefix + " with") or f["name"] == prefix)


def _block(state: dict, colour: str) -> dict:
    return next(o for o in state["objects"] if o["kind"] == "block" and o["color"] == colour)


def _opening(rec: dict) -> float:
    """How far a fixture is open, in its opening direction (metres or radians, >= 0)."""
    lower, upper = rec["limits"]
    return rec["q"] if upper > 0 else -rec["q"]


def check(task: str, initial: dict, final: dict, params: dict) -> Score:
    """One goal per subtask, scored on the final state (the initial one gives the block's starting yaw)."""
    ok, label = _goal(task, initial, final, params)
    return Score(int(ok), 1, () if ok else (f"{task}: {label}",))


def _goal(task: str, initial: dict, final: dict, params: dict) -> tuple[bool, str]:
    if task == "lift_block":
        block = _block(final, params["color"])
        bottom = block["pos"][2] - block["size"] / 2
        return final.get("held") == block["id"] and bottom >= LIFT_MIN - 1e-9, "block not held 5 cm up"
    if task == "rotate_block":
        turned = wrap_angle(_block(final, params["color"])["yaw"] - _block(initial, params["color"])["yaw"])
        want = math.radians(params["degrees"]) * (-1 if params["direction"] == "right" else 1)
        return abs(wrap_angle(turned - want)) <= ROTATE_TOL, f"turned {math.degrees(turned):.0f} degrees"
    if task in ("turn_on_switch", "light"):
        return bool(_fixture(final, "switch" if task == "turn_on_switch" else "light switch")["on"]), "still off"
    if task == "kettle":
        plate = _fixture(final, f"{params['burner']} burner")
        kx, ky = final["kettle"]["pos"]
        return math.hypot(kx - plate["anchor"][0], ky - plate["anchor"][1]) <= KETTLE_TOL, "kettle not on the burner"
    if task in ("top_burner", "bottom_burner"):
        opening = _opening(_fixture(final, f"{params['burner']} burner knob"))
        return abs(opening - KNOB_ON) <= KNOB_TOL, f"knob at {math.degrees(opening):.0f} degrees"
    kind = {"open_slide_door": "sliding door", "open_drawer": "drawer", "microwave": "microwave door",
            "slider_cabinet": "slider cabinet", "hinge_cabinet": "hinge cabinet door"}[task]
    name = f"{params['side']} {kind}" if task == "hinge_cabinet" else kind
    return _opening(_fixture(final, name)) >= OPEN_AT[kind] - 1e-9, "not open far enough"


# ---- oracles: the public API only -------------------------------------------------------------------------------
def _named(api, ending: str) -> str:
    return next(n for n in api.get_obj_names() if n.split(" with obj_id")[0] == ending)


def _open_direction(api, name: str) -> float:
    lower, upper = api.get_joint_limits(name)
    return 1.0 if upper > 0 else -1.0


def oracle(task: str, api, params: dict) -> None:
    params = dict(params)
    if task == "rotate_block":  # the goal is relative to the yaw the block starts with
        params["start_yaw"] = quat_to_yaw(api.get_obj_rot(_block_name(api, params["color"]))[0])
    for _ in range(ORACLE_TRIES):  # every actuation can slip: look, and try again
        if _oracle_step(task, api, params):
            return


def _block_name(api, colour: str) -> str:
    return next(n for n in api.get_obj_names() if f" {colour} block " in f" {n} ")


def _oracle_step(task: str, api, params: dict) -> bool:
    """One attempt; True when the API shows the goal reached."""
    if task == "lift_block":
        name = _block_name(api, params["color"])
        api.lift_obj(name, 0.1)
        return api.get_obj_pos(name)[0][2] > 0.1
    if task == "rotate_block":
        name = _block_name(api, params["color"])
        want = params["start_yaw"] + math.radians(params["degrees"]) * (-1 if params["direction"] == "right" else 1)
        error = wrap_angle(want - quat_to_yaw(api.get_obj_rot(name)[0]))
        if abs(error) <= math.radians(3.0):
            return True
        api.rotate_obj(name, error)
        return abs(wrap_angle(want - quat_to_yaw(api.get_obj_rot(name)[0]))) <= math.radians(3.0)
    if task in ("turn_on_switch", "light"):
        name = _named(api, "switch" if task == "turn_on_switch" else "light switch")
        if api.is_obj_on(name):
            return True
        if task == "turn_on_switch":
            api.slide_obj(name, api.get_joint_limits(name)[1] - api.get_joint_state(name))
        else:
            api.press_obj(name)
        return api.is_obj_on(name)
    if task == "kettle":
        api.put_first_on_second(_named(api, "kettle"), _named(api, f"{params['burner']} burner"))
        kettle = api.get_obj_pos(_named(api, "kettle"))[0]
        plate = api.get_obj_pos(_named(api, f"{params['burner']} burner"))[0]
        return math.hypot(kettle[0] - plate[0], kettle[1] - plate[1]) <= KETTLE_TOL / 2
    if task in ("top_burner", "bottom_burner"):
        name = _named(api, f"{params['burner']} burner knob")
        want = _open_direction(api, name) * KNOB_ON
        api.rotate_obj(name, want - api.get_joint_state(name))
        return abs(api.get_joint_state(name) - want) <= KNOB_TOL / 2
    kind = {"open_slide_door": "sliding door", "open_drawer": "drawer", "microwave": "microwave door",
            "slider_cabinet": "slider cabinet", "hinge_cabinet": "hinge cabinet door"}[task]
    name = _named(api, f"{params['side']} {kind}" if task == "hinge_cabinet" else kind)
    lower, upper = api.get_joint_limits(name)
    full = upper if upper > 0 else lower
    (api.slide_obj if kind in ("sliding door", "drawer", "slider cabinet") else api.rotate_obj)(
        name, full - api.get_joint_state(name))
    return abs(api.get_joint_state(name)) >= OPEN_AT[kind]
