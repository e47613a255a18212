"""Seeded kitchen scenes in the tabletop frame: a CALVIN desk and a Franka Kitchen counter (DAHLIA Table V).

CALVIN's desk: three coloured blocks, a drawer, a sliding door, a lever switch and
a button (the button is the switch's distractor). Franka Kitchen: a microwave, a
hinge cabinet with two doors, a slider cabinet, four burners with one knob each,
a light switch and a fan switch (distractors for each other), and a kettle. Poses
are jittered, opening directions, distractor states and block colours drawn, all
from `stream(seed, "kitchen-scene/<scene>")`. Targets start closed or off; the
task decides which fixture is the target, never the scene.
"""

from __future__ import annotations

import math

from .articulated import PLATE, PRISMATIC, REVOLUTE, TOGGLE, Fixture, Kettle
from .frame import BLOCK_COLORS, SMALL_BLOCK
from .objects import TableObject
from .seeding import stream

JITTER = 0.015
BURNERS = ("top left", "top right", "bottom left", "bottom right")
BURNER_XY = {"top left": (0.42, -0.12), "top right": (0.42, 0.08), "bottom left": (0.57, -0.12),
             "bottom right": (0.57, 0.08)}
KNOB_TURN = math.radians(90.0)  # a burner knob's travel; 45 degrees opens the burner (DAHLIA Sec. IV)
DOOR_TURN = math.radians(110.0)
BLOCK_REGION = (0.56, -0.2, 0.72, 0.45)
BLOCK_GAP = 0.09


def calvin_scene(seed: int, target: str | None = None) -> tuple[list[TableObject], list[Fixture], None]:
    """Blocks 1-3, drawer 4, sliding door 5, switch 6, button 7; `target` (a fixture kind) starts closed/off."""
    rng = stream(seed, "kitchen-scene/calvin")
    j = lambda: rng.uniform(-JITTER, JITTER)  # noqa: E731 - a one-line jitter draw
    colours = rng.sample(BLOCK_COLORS, 3)
    blocks, spots = [], []
    while len(spots) < 3:
        x, y = rng.uniform(BLOCK_REGION[0], BLOCK_REGION[2]), rng.uniform(BLOCK_REGION[1], BLOCK_REGION[3])
        if all(math.hypot(x - a, y - b) >= BLOCK_GAP for a, b in spots):
            spots.append((x, y))
    for i, ((x, y), colour) in enumerate(zip(spots, colours), start=1):
        blocks.append(TableObject(i, "block", colour, SMALL_BLOCK, x, y, rng.uniform(-math.pi / 4, math.pi / 4),
                                  "small"))
    door_axis = rng.choice((math.pi / 2, -math.pi / 2))  # the door slides to the right or to the left
    fixtures = [
        Fixture(4, "drawer", "", PRISMATIC, 0.52 + j(), -0.38 + j(), 0.0, 0.16, axis=0.0),
        Fixture(5, "sliding door", "", PRISMATIC, 0.30 + j(), -0.12 + j(), 0.0, 0.20, axis=door_axis),
        Fixture(6, "switch", "", PRISMATIC, 0.32 + j(), 0.32 + j(), 0.0, 0.05, axis=math.pi),
        Fixture(7, "button", "", TOGGLE, 0.33 + j(), 0.16 + j()),
    ]
    _draw_states(rng, fixtures, target)
    return blocks, fixtures, None


def franka_scene(seed: int, target: str | None = None) -> tuple[list[TableObject], list[Fixture], Kettle]:
    """Microwave 1, hinge doors 2-3, slider cabinet 4, burners 5-8, knobs 9-12, light 13, fan 14, kettle 15."""
    rng = stream(seed, "kitchen-scene/franka")
    j = lambda: rng.uniform(-JITTER, JITTER)  # noqa: E731
    hinge_left = rng.random() < 0.5  # microwave hinge side: left opens clockwise, right counter-clockwise
    mw = (Fixture(1, "microwave door", "", REVOLUTE, 0.30 + j(), -0.46 + j(), -DOOR_TURN, 0.0, axis=math.pi / 2,
                  arm=0.12) if hinge_left else
          Fixture(1, "microwave door", "", REVOLUTE, 0.30 + j(), -0.22 + j(), 0.0, DOOR_TURN, axis=-math.pi / 2,
                  arm=0.12))
    fixtures = [
        mw,
        Fixture(2, "hinge cabinet door", "left", REVOLUTE, 0.28 + j(), 0.04 + j(), -DOOR_TURN, 0.0,
                axis=math.pi / 2, arm=0.09),
        Fixture(3, "hinge cabinet door", "right", REVOLUTE, 0.28 + j(), 0.24 + j(), 0.0, DOOR_TURN,
                axis=-math.pi / 2, arm=0.09),
        Fixture(4, "slider cabinet", "", PRISMATIC, 0.36 + j(), 0.26 + j(), 0.0, 0.20, axis=math.pi / 2),
    ]
    for i, burner in enumerate(BURNERS):
        bx, by = BURNER_XY[burner]
        fixtures.append(Fixture(5 + i, "burner", burner, PLATE, bx + j(), by + j()))
    knob_sign = rng.choice((1.0, -1.0))  # the stove's knobs all turn on the same way, drawn per scene
    lower, upper = (0.0, KNOB_TURN) if knob_sign > 0 else (-KNOB_TURN, 0.0)
    slots = rng.sample([-0.18, -0.08, 0.02, 0.12], 4)  # the knobs' order on the front panel
    for i, burner in enumerate(BURNERS):
        fixtures.append(Fixture(9 + i, "knob", f"{burner} burner", REVOLUTE, 0.70 + j(), slots[i], lower, upper,
                                axis=math.pi, arm=0.015))
    fixtures += [Fixture(13, "light switch", "", TOGGLE, 0.45 + j(), -0.44 + j()),
                 Fixture(14, "fan switch", "", TOGGLE, 0.55 + j(), -0.44 + j())]
    start = rng.choice(BURNERS)
    sx, sy = BURNER_XY[start]
    _draw_states(rng, fixtures, target)
    return [], fixtures, Kettle(15, sx, sy)


def _draw_states(rng, fixtures: list[Fixture], target: str | None) -> None:
    """Distractors start anywhere in their range (or on/off); fixtures of the target's kind start near closed/off."""
    for f in fixtures:
        closed = target is not None and (f.kind == target or f.name.startswith(target))
        if f.joint in (PRISMATIC, REVOLUTE):
            span = f.upper - f.lower
            fraction = rng.uniform(0.0, 0.05) if closed or rng.random() < 0.5 else rng.uniform(0.0, 0.9)
            f.q = f.lower + fraction * span if f.upper > 0 else f.upper - fraction * span
            if f.kind == "switch" and not closed:
                f.q = rng.choice((0.0, f.upper))
        elif f.joint == TOGGLE:
            f.on = False if closed else rng.random() < 0.5
