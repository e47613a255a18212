"""Articulated fixtures of the kitchen scenes (DAHLIA Table V: CALVIN and Franka Kitchen) in pymunk.

Three joint types, each one fixture record with a joint position `q`:
- "prismatic" (drawer, sliding door, slider cabinet, CALVIN's lever switch): a
  body on a pymunk GrooveJoint whose groove is the travel [lower, upper] along
  the fixture's axis, so the groove's ends are the limits;
- "revolute" (microwave door, hinge cabinet doors, burner knobs): a body on a
  PivotJoint with a RotaryLimitJoint [lower, upper] radians;
- "toggle" (button, light switch, fan switch): a state flag a press flips;
- "plate" (a burner): no joint, only a place the kettle can stand on.
Closed is q = 0; a fixture opens towards its non-zero limit, so the limits say
which way it turns. A gripper is a kinematic body pinned to the handle with a
bounded force; it is driven towards the commanded joint position for a fixed
number of fixed steps (a fresh space per actuation, so nothing else can leak in),
and the joint's reading is projected onto its limits (pymunk's constraints are
soft by a hair; the limits are exact in every reported state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

MM = 1000.0  # pymunk works in millimetres here too (its slop is tuned for units near 1)
DT = 1.0 / 120.0
DRIVE_STEPS = 90
ITERATIONS = 30
GRIP_FORCE = 5e6  # strong enough to drag any fixture; the limits, not the grip, stop it
SWITCH_ON = 0.6  # a lever switch is on at >= 60 % of its travel (CALVIN's switch: a lever pushed up)

PRISMATIC, REVOLUTE, TOGGLE, PLATE = "prismatic", "revolute", "toggle", "plate"


@dataclass
class Fixture:
    """One articulated fixture: identity, where its handle is when closed, its joint and state.

    `axis` is the direction (radians in the table plane) a prismatic fixture opens along;
    for a revolute one, `x, y` is the pivot and `arm` the handle's distance from it."""

    oid: int
    kind: str  # "drawer", "sliding door", "slider cabinet", "switch", "microwave door", "hinge cabinet door", "knob", ...
    label: str  # words before the kind in its name: "", "left", "top left burner", "light", ...
    joint: str  # PRISMATIC | REVOLUTE | TOGGLE | PLATE
    x: float
    y: float
    lower: float = 0.0
    upper: float = 0.0
    q: float = 0.0
    axis: float = 0.0
    arm: float = 0.05
    on: bool = False  # toggles: the flag; lever switches: derived from q

    @property
    def name(self) -> str:
        prefix = f"{self.label} " if self.label else ""
        return f"{prefix}{self.kind} with obj_id {self.oid}"

    def handle(self) -> tuple[float, float]:
        """Where the gripper holds the fixture now (metres)."""
        if self.joint == PRISMATIC:
            return self.x + self.q * math.cos(self.axis), self.y + self.q * math.sin(self.axis)
        if self.joint == REVOLUTE:
            return self.x + self.arm * math.cos(self.axis + self.q), self.y + self.arm * math.sin(self.axis + self.q)
        return self.x, self.y

    def is_on(self) -> bool:
        if self.joint == TOGGLE:
            return self.on
        if self.kind == "switch":
            return self.q >= SWITCH_ON * self.upper
        return False

    def clamp(self, q: float) -> float:
        return min(self.upper, max(self.lower, q))


@dataclass
class Kettle:
    """Franka Kitchen's kettle: a movable object that stands on a burner or the table."""

    oid: int
    x: float
    y: float
    kind: str = "kettle"
    size: float = 0.08

    @property
    def name(self) -> str:
        return f"kettle with obj_id {self.oid}"


def drive(fixture: Fixture, target: float) -> float:
    """Drag the fixture's handle towards joint position `target` in pymunk; return the reached position.

    The joint's limits stop the body; the result is projected onto [lower, upper]."""
    if fixture.joint == PRISMATIC:
        reached = _drive_prismatic(fixture, target)
    elif fixture.joint == REVOLUTE:
        reached = _drive_revolute(fixture, target)
    else:
        raise ValueError(f"a {fixture.joint} fixture has no joint to drive")
    return fixture.clamp(reached)


def _space() -> pymunk.Space:
    space = pymunk.Space()
    space.gravity = (0.0, 0.0)
    space.iterations = ITERATIONS
    space.damping = 0.05
    return space


def _drive_prismatic(f: Fixture, target: float) -> float:
    space = _space()
    ux, uy = math.cos(f.axis), math.sin(f.axis)
    base = (f.x * MM, f.y * MM)
    body = pymunk.Body(1.0, float("inf"))  # no rotation: a slider only translates
    body.position = (base[0] + f.q * MM * ux, base[1] + f.q * MM * uy)
    shape = pymunk.Circle(body, 5.0)
    shape.mass = 1.0
    groove = pymunk.GrooveJoint(space.static_body, body, (base[0] + f.lower * MM * ux, base[1] + f.lower * MM * uy),
                                (base[0] + f.upper * MM * ux, base[1] + f.upper * MM * uy), (0.0, 0.0))
    hand = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    hand.position = body.position
    grip = pymunk.PivotJoint(hand, body, (0.0, 0.0), (0.0, 0.0))
    grip.max_force = GRIP_FORCE
    space.add(body, shape, groove, hand, grip)
    goal = (base[0] + target * MM * ux, base[1] + target * MM * uy)
    for step in range(DRIVE_STEPS):
        remaining = DRIVE_STEPS - step
        if step < DRIVE_STEPS - 10:
            # the hand travels the rest of the way in equal parts; the last steps let the body settle
            hx, hy = hand.position
            hand.velocity = ((goal[0] - hx) / (remaining - 10) / DT, (goal[1] - hy) / (remaining - 10) / DT)
        else:
            hand.velocity = (0.0, 0.0)
        space.step(DT)
    px, py = body.position
    return ((px - base[0]) * ux + (py - base[1]) * uy) / MM


def _drive_revolute(f: Fixture, target: float) -> float:
    space = _space()
    pivot = (f.x * MM, f.y * MM)
    arm = f.arm * MM
    body = pymunk.Body(1.0, 1.0)
    body.position = pivot
    body.angle = f.q
    shape = pymunk.Segment(body, (0.0, 0.0), (arm * math.cos(f.axis), arm * math.sin(f.axis)), 2.0)
    shape.mass = 1.0
    hinge = pymunk.PivotJoint(space.static_body, body, pivot)
    limit = pymunk.RotaryLimitJoint(space.static_body, body, f.lower, f.upper)
    motor = pymunk.SimpleMotor(space.static_body, body, 0.0)
    motor.max_force = GRIP_FORCE
    space.add(body, shape, hinge, limit, motor)
    for step in range(DRIVE_STEPS):
        remaining = DRIVE_STEPS - step
        # SimpleMotor keeps a relative rate: static.angle - body.angle = rate; positive rate turns the body clockwise
        motor.rate = -(target - body.angle) / max(1, remaining - 10) / DT if step < DRIVE_STEPS - 10 else 0.0
        space.step(DT)
    return body.angle
